# Base scene of configs/tiny-grid.yaml: a small breakable pack (about 60
# spheres in a 3 mm cell) loaded to 20 MPa, so that each grid point runs in a
# second or two. A complete `kind: dem` scene: `propcond check` accepts it alone.
kind: dem
seed: 1
cell:
  diameter: 3 mm
  height: 1.5 mm
particles:
  diameter: 0.55 mm
  density: 2700 kg/m^3
  void_ratio: 0.9
contact:
  youngs_modulus: 11 GPa
  poisson_ratio: 0.2
  friction: 0.5
loading:
  velocity: 0.1 m/s
  target_stress: 20 MPa
records:
  strain_increment: 0.002
  snapshot_stresses: [20 MPa]
breakage:
  enabled: true
  sigma0: 90 MPa
  d_ref: 0.7 mm
  weibull_m: 3
  min_diameter: 0.2 mm
