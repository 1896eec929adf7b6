# The base scene file does not exist.
kind: grid
base: no-such-base.yaml
axes:
  seed: [1, 2]
