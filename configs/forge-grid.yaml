# The DEM grid the Utah FORGE study needs (docs/grid.md, FORGE.md): measured
# proppant medians (40/70 sand 0.31 mm, 30/50 0.42 mm, 20/40 0.59 mm, 20/40
# lightweight ceramic 0.73 mm) x characteristic strengths from weak sand to
# sintered bauxite (sigma0 at d_ref = 0.5 mm: sand 20-50 MPa, ceramics two to
# four times that) x 3 seeds = 48 points, on a trimmed pack (forge-grid-base.yaml).
# Run: propcond grid configs/forge-grid.yaml -o forge.h5 -j 2
#      mpirun -n 17 propcond grid configs/forge-grid.yaml -o forge.h5
kind: grid
base: forge-grid-base.yaml
axes:
  particles.diameter: [0.31 mm, 0.42 mm, 0.59 mm, 0.73 mm]
  breakage.sigma0: [30 MPa, 60 MPa, 90 MPa, 150 MPa]
  seed: [1, 2, 3]
summary:
  stresses: [10 MPa, 20 MPa, 35 MPa]
