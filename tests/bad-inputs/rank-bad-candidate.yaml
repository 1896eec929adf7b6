# A rank config with several problems in one candidate and one in the site:
# all are reported together.
kind: rank
life: 30 d
site:
  shmin: 42.5 MPa
  pore_pressure: 24 MPa
  temperature: 225 kg
rock:
  youngs_modulus: 58.5 GPa
  poisson_ratio: 0.28
  biot: 0.47
  thermal_expansion: 1.5e-6 1/K
fracture:
  concentration: 1 lb/ft^2
  viscosity: 0.14 mPa*s
  flow_length: 90 m
  flow_height: 100 m
  rate: 26.5 L/s
  threshold: 100 md*ft
schedule:
  - {name: production, duration: 30 d, pressure: 24 MPa, temperature: 225 degC}
candidates:
  list:
    - {name: fine, type: white_sand, mesh: 20/40, diameter: -0.56 mm, sigma0: 40 MPa, weibull_m: 3}
