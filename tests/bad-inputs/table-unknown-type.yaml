# A conductivity table for a proppant type that does not exist.
kind: table
site:
  temperature: 225 degC
rock:
  youngs_modulus: 58.5 GPa
  poisson_ratio: 0.28
table:
  stresses: [2000 psi, 4000 psi]
  times: [50 h]
  temperature: 225 degC
  concentration: 2 lb/ft^2
candidates:
  types: [unobtainium]
  meshes: ["20/40"]
