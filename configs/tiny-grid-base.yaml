# Base scene of configs/tiny-grid.yaml: about 60 breakable spheres in a 3.3 mm
# cell (as configs/tiny-dem.yaml) loaded to 20 MPa with a low strength, so that
# a few particles break and each grid point runs in about a second. A complete
# `kind: dem` scene: `propcond check` and `propcond dem` accept it alone.
kind: dem
seed: 1
cell:
  diameter: 3.3 mm
  height: 1.6 mm
particles:
  diameter: 0.6 mm
  density: 1200 kg/m^3
  void_ratio: 1.05               # loose enough for this narrow cell (D/d = 5.5)
contact:
  youngs_modulus: 11 GPa
  poisson_ratio: 0.2
  friction: 0.5
pack:
  growth_steps: 4000
  max_steps: 10000
loading:
  velocity: 0.1 m/s
  target_stress: 20 MPa
records:
  strain_increment: 0.002
  snapshot_stresses: [20 MPa]
breakage:
  enabled: true
  sigma0: 40 MPa
  d_ref: 0.7 mm
  weibull_m: 3
  min_diameter: 0.2 mm
