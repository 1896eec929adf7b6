# Utah FORGE proppant ranking (DESIGN.md section 5, docs/coupling.md).
# Every candidate (proppant type x mesh) is integrated over the operating life
# with CVODE and ranked by the conductivity it keeps. Values and their sources
# are from /work/shared/docs/FORGE.md unless marked "assumed".
# Run: propcond rank configs/forge-rank.yaml -o rank.h5 [--surrogate surr.h5]
# (the whole chain, DEM grid -> surrogate -> this ranking: propcond study, configs/forge.yaml)
kind: rank
life: 20 yr
site:
  shmin: 42.5 MPa          # 39-46 MPa at 2,609 m TVD (GDR 1146; FORGE 2439 stress study), middle
  pore_pressure: 24 MPa    # 22-26 MPa, near hydrostatic (FALCON/GEOS models), middle
  temperature: 225 degC    # 219 degC (2021 survey) - 230 degC (bottom-hole)
rock:                      # granodiorite (FALCON forge_native.i, GEOS inputs)
  youngs_modulus: 58.5 GPa # 55-62 GPa
  poisson_ratio: 0.28      # 0.26-0.30
  biot: 0.47
  thermal_expansion: 1.5e-6 1/K  # models 1-2e-6; lab granite 6-9e-6: rerun with --set rock.thermal_expansion="7.5e-6 1/K"
fracture:
  concentration: 1 lb/ft^2 # assumed field loading (API tests: 2 lb/ft^2)
  viscosity: 0.14 mPa*s    # water at ~190 degC (IAPWS)
  flow_length: 90 m        # producer 16B(78)-32 ~90 m from the injector
  flow_height: 100 m       # assumed propped extent normal to the flow
  rate: 26.5 L/s           # 420 gpm, Aug-Sep 2024 circulation
  threshold: 100 md*ft     # assumed: below it one fracture's impedance mu L/(C h) exceeds 4.19 MPa/(L/s) (111 MPa at 26.5 L/s)
# Operations at a point of the fracture near the producer (where the
# drawdown loads the pack most); the last phase is extended to the life.
schedule:
  - {name: stimulation, duration: 3 h, pressure: 47 MPa, temperature: 70 degC}    # above Shmin: open
  - {name: shut-in, duration: 120 d, pressure: 24 MPa, temperature: 225 degC}     # 2024 stimulation -> circulation
  - {name: circulation, duration: 30 d, pressure: 26 MPa, temperature: 188 degC}  # 30 d at 26.5 L/s, production 188 degC
  - {name: shut-in, duration: 60 d, pressure: 24 MPa, temperature: 225 degC}
  - {name: production, duration: 20 yr, pressure: 16.5 MPa, temperature: 190 degC} # 5-10 MPa drawdown, middle
mechanisms:
  poroelastic: {on: true, tau: 10 d}          # A = biot (1-2 nu)/(1-nu); tau assumed
  thermal: {on: true, tau: 30 d, factor: 0.5} # geometry factor in [0, 1], middle; tau assumed
  # The pack's time mechanisms (docs/coupling.md, "Time mechanisms: values and
  # sources"). The analytic response stands for the pack after 50 h at each
  # stress (response.reference_time: the API RP 19D step it is fitted to), so
  # each mechanism adds only what comes after those 50 h.
  creep:               # log-time creep: C ln((1+t/tau_c)/(1+50h/tau_c)), C = c x strain
    on: true
    tau_r: 10 min      # relaxation to a new stress's strain: assumed (no source)
    tau_c: 1 h         # assumed; beyond 50 h nearly irrelevant while tau_c << 50 h
    c: 0.03            # C_alpha/C_c, constant for sands (Mesri & Vardhanabhuti 2009); 0.03: upper end (docs/coupling.md)
    recover: 1         # < 1: hysteresis (slow at loose rtol)
  corrosion:           # Charles' static fatigue. OFF: no source for t_ref, beta, floor (docs/coupling.md)
    on: false
    t_ref: 60 s        # assumed (a strength test lasts about a minute); no source
    T_ref: 20 degC
    beta: 1            # assumed
    floor: 0.4         # assumed
    rate_cap: 1e12
  embedment: {on: true, tau: 2 d, factor: 1}  # elastic Hertz into granodiorite only; growth (factor > 1, tau): no source
  dissolution:         # pressure solution. OFF: no source for time, max, f_mat (docs/coupling.md)
    on: false
    time: 14 d         # assumed ("hours to weeks above 150-200 degC", FORGE.md, unsourced there)
    activation_energy: 75 kJ/mol   # quartz dissolution 86-90 (Gratz et al. 1990); pressure solution 24 at 25-45 degC
    T_ref: 200 degC
    sigma_ref: 25 MPa
    d_ref: 0.5 mm      # rate ~ d^-3 (diffusion-controlled pressure solution)
    max: 0.1           # assumed
numerics:
  rtol: 1e-6             # from the work-precision study (docs/performance.md); above 1e-4 is refused
  method: cvode-bdf
  trajectory_points: 120
rank:
  metric: mean           # life-averaged conductivity; also end, threshold, 1d, 30d, 1y, 5y, 20y
  bounds: true           # every candidate also at -1/+1 sigma of the pack response
  error_estimate: true   # and at rtol/10: its integration error is printed beside the result
candidates:              # defaults per type and mesh: FORGE.md (cpl_rank.c lists the sources)
  types: [white_sand, resin_coated_sand, lwc, intermediate_ceramic, bauxite]
  meshes: ["20/40", "30/50", "40/70", "100"]
# Every uncertainty in one place (issue 17; docs/study.md): each input is a
# config key sampled like --set (in its own unit, truncated to the key's
# range), or a standard-normal score of the pack response's stated error
# (response.z_error) or of the DEM seed-to-seed scatter `fit` measured
# (response.z_seed; no effect on the analytic response, which has no seeds).
# The same samples serve every candidate (common random numbers), except the
# two response scores, drawn for each candidate (below). With these
# inputs rank.bounds is not run: the response's error is sampled instead.
# --set uncertainty.samples=0 gives the nominal ranking with its bounds alone.
uncertainty:
  samples: 32            # N: A and B have N rows each (2N samples for the bands), + N per input for the Sobol' indices
  method: lhs            # or sobol (gsl_qrng_sobol)
  seed: 1
  level: 0.9             # a pair is "separated" when P(A > B) > 0.9
  sensitivity: true      # Sobol' first-order and total indices (Saltelli 2010, Jansen)
  bootstrap: 200
  inputs:
    - {key: site.shmin, dist: uniform, low: 39 MPa, high: 46 MPa}              # FORGE.md: 39-46 MPa at TVD
    - {key: site.pore_pressure, dist: uniform, low: 22 MPa, high: 26 MPa}      # FORGE.md: 22-26 MPa (models)
    - {key: site.temperature, dist: uniform, low: 219 degC, high: 230 degC}    # FORGE.md: 219-230 degC
    - {key: rock.youngs_modulus, dist: uniform, low: 55 GPa, high: 62 GPa}     # FORGE.md: 55-62 GPa
    - {key: rock.poisson_ratio, dist: uniform, low: 0.26, high: 0.30}          # FORGE.md: 0.26-0.30
    - {key: rock.thermal_expansion, dist: uniform, low: 1e-6 1/K, high: 9e-6 1/K}  # models 1-2e-6, lab granite 6-9e-6
    - {key: mechanisms.thermal.factor, dist: uniform, low: 0, high: 1}         # FORGE.md: geometry factor in [0, 1]
    - {key: "schedule[4].pressure", dist: uniform, low: 12 MPa, high: 21 MPa}  # production: FORGE.md pore pressure 22-26 less 5-10 MPa drawdown
    - {key: mechanisms.creep.c, dist: uniform, low: 0.01, high: 0.03}          # docs/coupling.md: 0.01-0.03 (Mesri)
    - {key: mechanisms.creep.tau_c, dist: uniform, low: 10 min, high: 5 h}     # docs/coupling.md: 10 min-5 h tried (no source)
    # The response's error and the DEM seed scatter are drawn for each candidate
    # (per_candidate): the seed scatter is independent from point to point, and
    # how strongly one surrogate's errors at two products are correlated is not
    # measured; independent is the reading that claims no separation it cannot
    # show (docs/study.md: with one common score, as until 2026-12-17, the top
    # pair reads separated, P = 0.92; drawn per candidate no pair is).
    - {key: response.z_error, dist: normal, mean: 0, sd: 1, per_candidate: true}  # the response's stated 1-sigma error of K
    - {key: response.z_seed, dist: normal, mean: 0, sd: 1, per_candidate: true}   # the DEM seed scatter (surrogate only)
