# expect: the top level is a list
- kind: dem
- particles:
    diameter: 0.7 mm
