# Reference oedometer scene with breakage (DESIGN.md sections 1 and 2): the same pack as
# reference-unbreakable.yaml, particles break by fragment replacement when
# F_max/d^2 exceeds sigma_s(d) = sigma0 (d/d_ref)^(-3/m).
# The engine calls dem_frm_check (dem/frm.c, docs/breakage.md) every breakage.check_every steps.
#   propcond dem configs/reference-breakable.yaml -o b.h5
kind: dem
seed: 1                          # pack generation seed (-)
cell:
  diameter: 10 mm                # rigid cylinder D (PFC3D study)
  height: 2 mm                   # pack height H at e0 (study)
particles:
  diameter: 0.7 mm               # d0 (study)
  count: 0                       # from D, H, d0, e0 (= 460)
  density: 1200 kg/m^3           # solid density (study)
  void_ratio: 0.9                # e0 (study)
contact:
  youngs_modulus: 11 GPa         # Hertz-Mindlin E (study)
  poisson_ratio: 0.2             # nu (study)
  friction: 0.5                  # particle-particle mu (study)
wall:
  stiffness: 1 GPa               # k_n = pi r E_w (docs/dem.md)
  shear_stiffness: 1 GPa         # k_s = pi r E_ws
  friction: 0                    # (study)
damping:
  local: 0.7                     # PFC local damping alpha (study)
gravity: 9.81 m/s^2
time:
  safety_factor: 0.15            # dt = 0.15 x critical step, re-derived when fragments are smaller
  step: 0 s
pack:
  friction: 0                    # friction during radius growth (docs/dem.md)
  growth_steps: 10000
  ke_tol: 1e-6
  ubf_tol: 0.02
  max_steps: 20000
loading:
  velocity: 0.1 m/s              # (study)
  target_stress: 35 MPa          # (study)
  max_strain: 0.5
  density_scaling: 1
records:
  strain_increment: 0.0005
  snapshot_stresses: [5 MPa, 10 MPa, 20 MPa, 35 MPa]
breakage:
  enabled: true
  strength: weibull              # per-particle Weibull draws (McDowell-de Bono), the reading of the study's m = 3
                                 # (issue 14; deterministic: sigma_s(d) for every grain; docs/breakage.md
                                 # "The two strength readings")
  sigma0: 90 MPa                 # characteristic strength at d_ref (study)
  d_ref: 0.7 mm                  # (study)
  weibull_m: 3                   # Weibull modulus (study)
  scheme: two_equal              # two equal children along the splitting direction (DESIGN section 2)
  check_every: 100               # steps between criterion checks
  min_diameter: 0.1 mm           # comminution limit
  fines: keep                    # keep particles below the limit
  ubf_tol: 0.01                  # re-equilibration tolerance
  max_cycles: 20000              # cap on equilibration cycles per event
