# A product with its size and grain density but no bulk density: a ranking
# candidate cannot take its e0 from it (tests/bad-inputs/MANIFEST,
# rank-product-no-bulk-density).
kind: proppant
name: "test product without a bulk density"
type: lwc
mesh: "20/40"
source: "made up for the test"
size:
  d50: 730 um
  source: "made up for the test"
density:
  apparent_specific_gravity: 2.71
  source: "made up for the test"
