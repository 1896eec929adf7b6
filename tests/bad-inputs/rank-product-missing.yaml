# candidates.products names a file that is not there (MANIFEST: rank-product-missing)
kind: rank
candidates:
  products: [no-such-product.yaml]
