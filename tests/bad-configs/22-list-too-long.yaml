# expect: key 'records.snapshot_stresses': the list has 65 items (allowed: at most 64)
kind: dem
seed: 7
cell:
  diameter: 10 mm
  height: 2 mm
particles:
  diameter: 0.7 mm
  count: 455
  density: 1200 kg/m^3
  void_ratio: 0.9
contact:
  youngs_modulus: 11 GPa
  poisson_ratio: 0.2
  friction: 0.5
wall:
  stiffness: 1 GPa
  shear_stiffness: 1 GPa
  friction: 0
damping:
  local: 0.7
gravity: 9.81 m/s^2
loading:
  velocity: 0.1 m/s
  target_stress: 35 MPa
records:
  snapshot_stresses: [1 MPa, 2 MPa, 3 MPa, 4 MPa, 5 MPa, 6 MPa, 7 MPa, 8 MPa, 9 MPa, 10 MPa, 11 MPa, 12 MPa, 13 MPa, 14 MPa, 15 MPa, 16 MPa, 17 MPa, 18 MPa, 19 MPa, 20 MPa, 21 MPa, 22 MPa, 23 MPa, 24 MPa, 25 MPa, 26 MPa, 27 MPa, 28 MPa, 29 MPa, 30 MPa, 31 MPa, 32 MPa, 33 MPa, 34 MPa, 35 MPa, 36 MPa, 37 MPa, 38 MPa, 39 MPa, 40 MPa, 41 MPa, 42 MPa, 43 MPa, 44 MPa, 45 MPa, 46 MPa, 47 MPa, 48 MPa, 49 MPa, 50 MPa, 51 MPa, 52 MPa, 53 MPa, 54 MPa, 55 MPa, 56 MPa, 57 MPa, 58 MPa, 59 MPa, 60 MPa, 61 MPa, 62 MPa, 63 MPa, 64 MPa, 65 MPa]
breakage:
  enabled: true
  strength: weibull
  sigma0: 90 MPa
  d_ref: 0.7 mm
  weibull_m: 3
  scheme: two_equal
