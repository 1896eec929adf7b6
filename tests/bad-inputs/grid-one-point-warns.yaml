# One point whose preparation warns (the breakable tiny pack does not settle
# within pack.max_steps, capped at 200 steps: a settle takes at least 2,000
# unless its kinetic energy is already under pack.ke_tol): a grid shows that
# warning, naming the point, also under -q.
kind: grid
base: ../../configs/tiny-grid-base.yaml
axes:
  seed: [1]
  pack.max_steps: [200]
