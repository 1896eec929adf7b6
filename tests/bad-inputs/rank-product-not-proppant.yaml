# candidates.products names a config of another kind (MANIFEST: rank-product-not-proppant)
kind: rank
candidates:
  products: [rank-product-missing.yaml]
