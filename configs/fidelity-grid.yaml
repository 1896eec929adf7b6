# The surrogate's grid of configs/fidelity.yaml: the FORGE base scene (0.42 mm,
# ~150 spheres, Weibull strengths, 35 MPa) over four strengths x two seeds,
# bracketing the proppants that fidelity.yaml compares (60 / 90 / 130 MPa:
# between the nodes, so the surrogate is tested away from its own points).
# Run alone: propcond grid configs/fidelity-grid.yaml -o fid-grid.h5 -j 2
kind: grid
base: forge-grid-base.yaml
axes:
  breakage.sigma0: [45 MPa, 75 MPa, 110 MPa, 160 MPa]
  seed: [1, 2]
summary:
  stresses: [10 MPa, 20 MPa, 35 MPa]
