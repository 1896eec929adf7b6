# A tiny DEM scene for tests and a first try: about 60 spheres in a 3.3 mm cell,
# loaded to 3 MPa in a second or two.   propcond dem configs/tiny-dem.yaml -o t.h5
kind: dem
seed: 7                          # (-)
cell:
  diameter: 3.3 mm               # small cell (test scene)
  height: 1.6 mm                 # pack height at e0
particles:
  diameter: 0.6 mm               # (test scene)
  density: 1200 kg/m^3           # as the reference proppant
  void_ratio: 1.05               # loose enough for this narrow cell (D/d = 5.5; test scene)
contact:
  youngs_modulus: 11 GPa         # as the reference
  poisson_ratio: 0.2
  friction: 0.5
wall:
  stiffness: 1 GPa
  friction: 0
damping:
  local: 0.7
pack:
  growth_steps: 4000             # (-)
  max_steps: 10000               # settle cap
loading:
  velocity: 0.1 m/s
  target_stress: 3 MPa
records:
  strain_increment: 0.002
  snapshot_stresses: [3 MPa]
