# Latin hypercube sampling needs [lo, hi] boxes, not value lists.
kind: grid
base: ../../configs/tiny-grid-base.yaml
sampling: lhs
samples: 4
axes:
  particles.diameter: [0.5 mm, 0.55 mm, 0.6 mm]
