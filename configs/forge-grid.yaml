# The DEM grid the Utah FORGE study needs (docs/grid.md, FORGE.md): it spans
# every default candidate of configs/forge-rank.yaml, so the surrogate fitted
# to it answers for all of them without extrapolating:
#  - sizes: 100 mesh 0.15 mm (ceramic mesh bound; sand measures 0.18 mm),
#    40/70 sand 0.31 mm, 20/40 sand 0.51 mm, 20/40 lightweight ceramic
#    0.73 mm (measured medians, not mesh labels);
#  - strengths sigma0 at d_ref = 0.5 mm: 15 MPa (white sand after stress
#    corrosion to its floor, 0.4 x 40 MPa), 40 MPa (white sand), 80 MPa (LWC),
#    160 MPa (sintered bauxite);
#  - Weibull modulus 3.5 (sand) and 8 (bauxite); the ceramics lie between;
#  - 3 seeds, for the seed-to-seed scatter the surrogate's error is set against.
# 4 x 4 x 2 x 3 = 96 points.
# The cell and the comminution limit scale with the particle (a linked axis):
# D = 8 d, H = 3 d, limit 0.6 d, so every point starts with about 150 spheres
# and runs the same number of steps. Trimmed from the reference scene
# (D = 14 d, 455 spheres): see forge-grid-base.yaml.
# Run: propcond grid configs/forge-grid.yaml -o forge.h5 -j 2   (about 8 s of CPU per point)
#      mpirun -n 97 propcond grid configs/forge-grid.yaml -o forge.h5
kind: grid
base: forge-grid-base.yaml
axes:
  proppant:
    - {particles.diameter: 0.15 mm, cell.diameter: 1.2 mm, cell.height: 0.45 mm, breakage.min_diameter: 0.09 mm}
    - {particles.diameter: 0.31 mm, cell.diameter: 2.48 mm, cell.height: 0.93 mm, breakage.min_diameter: 0.186 mm}
    - {particles.diameter: 0.51 mm, cell.diameter: 4.08 mm, cell.height: 1.53 mm, breakage.min_diameter: 0.306 mm}
    - {particles.diameter: 0.73 mm, cell.diameter: 5.84 mm, cell.height: 2.19 mm, breakage.min_diameter: 0.438 mm}
  breakage.sigma0: [15 MPa, 40 MPa, 80 MPa, 160 MPa]
  breakage.weibull_m: [3.5, 8]
  seed: [1, 2, 3]
summary:
  stresses: [10 MPa, 20 MPa, 35 MPa]
