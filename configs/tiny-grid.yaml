# A 4-point grid that finishes in seconds: two particle sizes x two seeds on a
# small breakable pack (tiny-grid-base.yaml). Used by the tests of `propcond grid`.
# Run: propcond grid configs/tiny-grid.yaml -o tiny.h5 -j 2
kind: grid
base: tiny-grid-base.yaml      # relative to this file
axes:
  particles.diameter: [0.55 mm, 0.6 mm]
  seed: [1, 2]
summary:
  stresses: [5 MPa, 10 MPa, 20 MPa]
