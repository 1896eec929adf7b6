# A grid axis on a key that the DEM scene does not have (misspelt).
kind: grid
base: ../../configs/tiny-grid-base.yaml
axes:
  particles.diamter: [0.55 mm, 0.6 mm]
  seed: [1, 2]
