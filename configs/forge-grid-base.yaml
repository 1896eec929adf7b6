# Base scene of configs/forge-grid.yaml (Utah FORGE proppant study, docs/grid.md).
# Trimmed from the reference scene (DESIGN.md section 1: D = 10 mm, 455 spheres)
# so that 48 points run in well under 15 minutes on 2 cores: a 4.5 mm cell with a
# pack about 5 particle diameters high (roughly 100-200 spheres, depending on the
# size axis), loaded at 0.2 m/s to 35 MPa (the upper end of FORGE's effective
# closure stress with drawdown, FORGE.md). Particle size scales the cell: see
# docs/grid.md for what that trim costs.
kind: dem
seed: 1
cell:
  diameter: 4.5 mm
  height: 2.2 mm
particles:
  diameter: 0.42 mm
  density: 2650 kg/m^3       # quartz sand / ceramic (SG 2.65-3.6): density scales inertia only
  void_ratio: 0.9
contact:
  youngs_modulus: 56 GPa     # ceramic grains (DESIGN.md single-particle data)
  poisson_ratio: 0.2
  friction: 0.5
loading:
  velocity: 0.2 m/s
  target_stress: 35 MPa
records:
  strain_increment: 0.002
  snapshot_stresses: [20 MPa, 35 MPa]
breakage:
  enabled: true
  strength: weibull
  sigma0: 90 MPa
  d_ref: 0.5 mm
  weibull_m: 4
  min_diameter: 0.12 mm
