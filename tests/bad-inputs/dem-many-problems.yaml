# Three independent problems in one DEM scene: all three are reported at once.
kind: dem
cell:
  diameter: 3.3 mm
  height: 1.6 mm
particles:
  diameter: 0.6 mm
  void_ratio: 1.05
contact:
  youngs_modulus: 11 GPa
  poisson_ratio: 0.7
loading:
  velocity: 5 kg
  target_stress: 3 MPa
damping:
  local: 1.5
