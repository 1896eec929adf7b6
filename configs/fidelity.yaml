# Error against run time (issue 6; docs/surrogate.md "Error against run time"):
# every fidelity against the full DEM on the same proppants and stresses.
# The reference is the FORGE grid's base scene (forge-grid-base.yaml: 0.42 mm
# grains, ~150 spheres in a 3.36 mm cell, E = 56 GPa, Weibull strengths m = 4,
# 0.1 m/s platen to 35 MPa), mean over three seeds, for three strengths.
# DEM variants run the same seeds (paired: the difference is the fidelity's,
# not seed scatter), except dem-seeds/dem-1-seed, which measure the scatter.
# 89 DEM runs (about 430 s of CPU); measured wall time in docs/surrogate.md.
# Run: propcond fidelity configs/fidelity.yaml -o fid.h5 -j 2
kind: fidelity
base: forge-grid-base.yaml
proppants:
  - {breakage.sigma0: 60 MPa}
  - {breakage.sigma0: 90 MPa}
  - {breakage.sigma0: 130 MPa}
seeds: [1, 2, 3]
stresses: [10 MPa, 20 MPa, 35 MPa]
fidelities:
  - name: dem-small-cell
    what: "cell 3.36 -> 2.52 mm: ~85 spheres, not ~150"
    set: {cell.diameter: 2.52 mm}
  - name: dem-short-prep
    what: "growth 10000 -> 4000 steps, settle cap 8000"
    set: {pack.growth_steps: 4000, pack.max_steps: 8000}
  - name: dem-dt
    what: "time-step factor 0.15 -> 0.4"
    set: {time.safety_factor: 0.4}
  - name: dem-fast-platen
    what: "platen 0.1 -> 0.4 m/s"
    set: {loading.velocity: 0.4 m/s}
  - name: dem-loose-equil
    what: "breakage equilibrium ubf 0.01 -> 0.1"
    set: {breakage.ubf_tol: 0.1}
  - name: dem-check-500
    what: "breakage checked every 500 steps, not 100"
    set: {breakage.check_every: 500}
  - name: dem-4-fragments
    what: "4 fragments per breakage, not 2"
    set: {breakage.scheme: four_equal}
  - name: dem-seeds
    what: "seeds 4,5,6 (seed scatter of a mean of 3)"
    seeds: [4, 5, 6]
  - name: dem-1-seed
    what: "one run (seed 4) instead of a mean of 3"
    seeds: [4]
  - name: surrogate
    model: surrogate
    what: "surrogate fitted to fidelity-grid.yaml"
    grid: fidelity-grid.yaml
  - name: analytic-hertz
    model: analytic
    what: "no DEM: KC + unbreakable Hertz (EMT c_H 1.6)"
    hertz_c: 1.6
  - name: analytic-coupling
    model: analytic
    what: "no DEM: coupling's calibrated law + crushing"
    crushing: true
