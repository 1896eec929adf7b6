# Reference oedometer scene (docs: DESIGN.md section 1, docs/dem.md): a resin-coated
# low-density ceramic proppant loaded oedometrically to 35 MPa, after the published
# PFC3D study. Breakage off: the unbreakable pack of the reference comparison.
#   propcond dem configs/reference-unbreakable.yaml -o u.h5
kind: dem
seed: 1                          # pack generation seed (-)
cell:
  diameter: 10 mm                # rigid cylinder D (PFC3D study)
  height: 2 mm                   # pack height H at e0 (study: H ~ 2 mm after settlement)
particles:
  diameter: 0.7 mm               # d0 (study)
  count: 0                       # 0 = from D, H, d0, e0: round(pi R^2 H/(1+e0)/(pi d0^3/6)) = 460
  density: 1200 kg/m^3           # solid density (study)
  void_ratio: 0.9                # target initial void ratio e0 (study)
contact:
  youngs_modulus: 11 GPa         # Hertz-Mindlin E (study)
  poisson_ratio: 0.2             # nu (study)
  friction: 0.5                  # particle-particle mu (study)
wall:
  stiffness: 1 GPa               # "1 GPa" normal stiffness of the study, read as k_n = pi r E_w (docs/dem.md)
  shear_stiffness: 1 GPa         # same reading for shear (study)
  friction: 0                    # wall friction (study)
damping:
  local: 0.7                     # PFC local damping alpha (study)
gravity: 9.81 m/s^2              # settle under gravity (study)
time:
  safety_factor: 0.15            # dt = 0.15 x Rayleigh critical step (docs/dem.md)
  step: 0 s                      # 0 = automatic
pack:
  friction: 0                    # friction during radius growth (docs/dem.md: frictionless growth reaches e0 = 0.9 unjammed)
  growth_steps: 10000            # fewest steps of radius growth (-)
  ke_tol: 1e-6                   # settle: kinetic energy / max(elastic energy, N m g d0) (-)
  ubf_tol: 0.02                  # settle: unbalanced-force ratio (-)
  max_steps: 20000               # settle cap (reaching it is recorded, not an error)
loading:
  velocity: 0.1 m/s              # platen speed (study)
  target_stress: 35 MPa          # study; 70 MPa also works (--set loading.target_stress=70MPa)
  max_strain: 0.5                # strain limit (-)
  density_scaling: 1             # off (1); any other value is recorded and raises the inertial number
records:
  strain_increment: 0.0005       # one record row per 0.05 % strain
  snapshot_stresses: [5 MPa, 10 MPa, 20 MPa, 35 MPa]   # snapshot + particle size distribution
breakage:
  enabled: false                 # unbreakable
