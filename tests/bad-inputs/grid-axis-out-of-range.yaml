# One axis value makes an impossible point (particle larger than the 3.3 mm cell)
# and another is out of its key's range: both reported, with their points.
kind: grid
base: ../../configs/tiny-grid-base.yaml
axes:
  particles.diameter: [0.6 mm, 4 mm]
  breakage.sigma0: [40 MPa, -5 MPa]
