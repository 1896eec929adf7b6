# A single-particle batch with a zero count and a bare number for a length.
kind: single_particle
seed: 1
particle:
  diameter: 0.6
  density: 2700 kg/m^3
  youngs_modulus: 56 GPa
  poisson_ratio: 0.2
platen:
  youngs_modulus: 0 Pa
  speed: 0.01 m/s
batch:
  count: 0
breakage:
  strength: weibull
  sigma0: 170 MPa
  d_ref: 0.6 mm
  weibull_m: 4.2
