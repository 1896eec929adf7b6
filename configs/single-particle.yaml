# Single-particle crushing tests (DESIGN.md sections 1-2): diametral
# compression of one ceramic particle between two rigid platens, repeated for
# a batch of particles with Weibull strengths; the tool fits m and sigma0 back
# (maximum likelihood, profile-likelihood 95 % intervals).
# Run: propcond single-particle configs/single-particle.yaml -o sp.h5
kind: single_particle
seed: 1
particle:
  diameter: 0.6 mm
  density: 2700 kg/m^3
  youngs_modulus: 56 GPa
  poisson_ratio: 0.2
platen:
  youngs_modulus: 0 Pa      # rigid
  speed: 0.01 m/s
damping_local: 0.7
safety_factor: 0.2
batch:
  count: 50
fit:
  level: 0.95
breakage:
  strength: weibull
  sigma0: 170 MPa           # F_peak / d0^2 at 37 % survival
  d_ref: 0.6 mm
  weibull_m: 4.2
  check_every: 10
