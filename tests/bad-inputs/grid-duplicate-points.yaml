# Two axis values that give the same point.
kind: grid
base: ../../configs/tiny-grid-base.yaml
axes:
  seed: [1, 1]
