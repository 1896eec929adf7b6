# candidates.products names a product without a bulk density, so no e0
# (MANIFEST: rank-product-no-bulk-density)
kind: rank
candidates:
  types: [lwc]
  meshes: ["20/40"]
  products:
    - product-no-bulk-density.yaml
