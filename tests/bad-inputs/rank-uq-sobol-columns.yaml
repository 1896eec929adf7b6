# the Sobol' sequence has at most 40 dimensions: 20 candidates x 2 inputs drawn
# per candidate, A and B side by side, need 80
kind: rank
candidates:
  types: [white_sand, resin_coated_sand, lwc, intermediate_ceramic, bauxite]
  meshes: ["20/40", "30/50", "40/70", "100"]
uncertainty:
  samples: 8
  method: sobol
  inputs:
    - {key: response.z_error, dist: normal, mean: 0, sd: 1, per_candidate: true}
    - {key: candidates.sigma0, dist: lognormal, median: 1, sdlog: 0.1, per_candidate: true}
