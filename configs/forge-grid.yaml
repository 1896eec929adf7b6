# The DEM grid the Utah FORGE study needs (docs/grid.md, FORGE.md): 4 measured
# proppant medians x 4 characteristic strengths x 3 seeds = 48 points.
#  - sizes: 40/70 sand d50 0.31 mm, 30/50 0.42 mm, 20/40 0.59 mm, 20/40
#    lightweight ceramic 0.73 mm (measured medians, not mesh labels);
#  - strengths: sigma0 at d_ref = 0.5 mm from weak sand (30 MPa) through strong
#    sand / LWC (60, 90 MPa) to sintered bauxite (150 MPa), Weibull m = 4;
#  - the cell scales with the particle (a linked axis): D = 8 d, H = 3 d, so
#    every point starts with about 150 spheres and takes about as many steps;
#    the comminution limit scales too (0.6 d: two generations of fragments).
# Trimmed from the reference scene (D = 14 d, 455 spheres): see forge-grid-base.yaml.
# Run: propcond grid configs/forge-grid.yaml -o forge.h5 -j 2
#      mpirun -n 17 propcond grid configs/forge-grid.yaml -o forge.h5
kind: grid
base: forge-grid-base.yaml
axes:
  proppant:
    - {particles.diameter: 0.31 mm, cell.diameter: 2.48 mm, cell.height: 0.93 mm, breakage.min_diameter: 0.19 mm}
    - {particles.diameter: 0.42 mm, cell.diameter: 3.36 mm, cell.height: 1.26 mm, breakage.min_diameter: 0.25 mm}
    - {particles.diameter: 0.59 mm, cell.diameter: 4.72 mm, cell.height: 1.77 mm, breakage.min_diameter: 0.35 mm}
    - {particles.diameter: 0.73 mm, cell.diameter: 5.84 mm, cell.height: 2.19 mm, breakage.min_diameter: 0.44 mm}
  breakage.sigma0: [30 MPa, 60 MPa, 90 MPa, 150 MPa]
  seed: [1, 2, 3]
summary:
  stresses: [10 MPa, 20 MPa, 35 MPa]
