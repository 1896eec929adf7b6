# a config key (one value for every candidate) cannot be drawn per candidate
kind: rank
candidates:
  types: [bauxite]
  meshes: ["20/40", "30/50"]
uncertainty:
  samples: 8
  inputs:
    - {key: site.shmin, dist: uniform, low: 39 MPa, high: 46 MPa, per_candidate: true}
