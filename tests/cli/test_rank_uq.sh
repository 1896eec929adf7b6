#!/usr/bin/env bash
# test_rank_uq.sh - `propcond rank` under an `uncertainty:` section (issue 17,
# docs/study.md): the table of medians, bands, P(best) and rank bands; the
# samples common to every candidate (the AB_i rows are A with one column from
# B; two candidates whose bands overlap are still ordered in every sample);
# the same seed gives the same numbers; the CSV and the store carry the new
# columns; a sample whose runs fail is counted, kept and makes the command
# exit 1. Analytic response (no surrogate), the two-candidate tiny ranking.
# $1 = build dir, $2 = source dir.
set -u
B=$1
S=$2
P="$B/propcond"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }

cfg() { # $1 = file, $2 = method, $3... = extra input lines
  local f=$1 m=$2
  shift 2
  { cat "$S/configs/tiny-rank.yaml"
    printf 'uncertainty:\n  samples: 8\n  method: %s\n  seed: 5\n  bootstrap: 50\n  inputs:\n' "$m"
    printf '    - {key: site.shmin, dist: uniform, low: 39 MPa, high: 46 MPa}\n'
    printf '    - {key: mechanisms.creep.c, dist: triangular, low: 0.01, mode: 0.02, high: 0.03}\n'
    printf '    - {key: candidates.sigma0, dist: lognormal, median: 1, sdlog: 0.1}\n'
    printf '    - {key: response.z_error, dist: normal, mean: 0, sd: 1}\n'
    for l in "$@"; do printf '    - %s\n' "$l"; done; } >"$f"
}

cfg "$T/u.yaml" lhs
"$P" rank "$T/u.yaml" -o "$T/u.h5" --csv "$T/u.csv" -q >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] && ok || bad "rank exit $rc: $(tail -3 "$T/err")"
grep -q "Under uncertainty: 8 + 8 samples (A, B: Latin hypercube, seed 5) of 4 inputs" "$T/out" && ok || bad "header"
grep -q "sampling cost: 48 samples x 2 candidates = 96 integrations" "$T/out" && ok || bad "cost line: $(grep cost "$T/out")"
grep -Eq "coarse 0.59 mm > fine 0.56 mm: P = 1.000, separated" "$T/out" && ok || bad "pair line: $(grep ' > ' "$T/out")"
grep -q "Sobol' indices of the difference coarse 0.59 mm - fine 0.56 mm" "$T/out" && ok || bad "sobol of the difference"
# the -1/+1 sigma runs give way to the sampled response error
grep -q "ok/-/-/ok" "$T/out" && ok || bad "bounds still run: $(grep -c 'ok/ok/ok' "$T/out")"
"$P" export "$T/u.h5" --csv "$T/x" -q 2>"$T/err" || bad "export: $(tail -2 "$T/err")"
python3 - "$T/x" "$T/u.csv" <<'PY' && ok || bad "store and CSV tables"
import csv, sys, math
d = sys.argv[1]
def rows(n):
    with open(f"{d}/rank_uncertainty_{n}.csv") as f:
        r = list(csv.reader(f))
    return r[0], [[float(v) for v in row] for row in r[1:]]
h, summ = rows("summary")
H = {k: i for i, k in enumerate(h)}
assert len(summ) == 2, summ
assert abs(sum(r[H["p_best"]] for r in summ) - 1) < 1e-12, "P(best) sums to 1"
for r in summ:
    assert r[H["p05"]] <= r[H["median"]] <= r[H["p95"]], r
    assert r[H["rank_p05"]] <= r[H["rank_median"]] <= r[H["rank_p95"]], r
    assert r[H["runs_failed"]] == 0
# common random numbers: AB_i = A with column i from B (rows A, B, AB_0..AB_3 of N = 8)
hd, des = rows("design")
N, D = 8, 4
assert len(des) == N * (2 + D) and len(hd) == D, (len(des), hd)
for i in range(D):
    for j in range(N):
        ab = des[2 * N + i * N + j]
        for k in range(D):
            want = des[N + j][k] if k == i else des[j][k]
            assert ab[k] == want, (i, j, k)
# the two candidates' bands overlap, yet with the same samples one is ahead in every one
hm, met = rows("metric")
c, f = hm.index("coarse 0.59 mm"), hm.index("fine 0.56 mm")
lo_c, hi_f = summ[c][H["p05"]], summ[f][H["p95"]]
assert lo_c < hi_f, ("bands do not overlap: the check would be empty", lo_c, hi_f)
assert all(r[c] > r[f] for r in met[:2 * N]), "coarse ahead in every A and B sample"
hp, pg = rows("p_greater")
assert pg[c][f] == 1.0 and pg[f][c] == 0.0, pg
hs, sob = rows("sobol")
S = {k: i for i, k in enumerate(hs)}
assert len(sob) == 3 * D, len(sob)  # 2 candidates + the difference, 4 inputs each
# the input that moves every K by the same factor (response.z_error) drives both metrics
for cand in (0, 1):
    st = [r[S["ST"]] for r in sob if r[S["candidate"]] == cand]
    assert max(range(D), key=lambda i: st[i]) == 3, st
# the ranking CSV carries the new columns
with open(sys.argv[2]) as fh:
    rr = list(csv.reader(l for l in fh if not l.startswith("#")))
hh = rr[0]
for col in ("uq_median", "uq_p05", "uq_p95", "uq_p_best", "uq_rank_p05", "uq_rank_p95", "uq_driver1"):
    assert col in hh, col
for r in rr[1:]:
    assert float(r[hh.index("uq_p05")]) <= float(r[hh.index("uq_median")]) <= float(r[hh.index("uq_p95")])
    assert r[hh.index("uq_driver1")] == "response.z_error", r[hh.index("uq_driver1")]
PY

# the tornado charts (plot/plot_tornado.c): the inputs sorted by total index,
# the largest on top, the values the store holds
if command -v gnuplot >/dev/null 2>&1; then
  "$P" plot "$T/u.h5" -o "$T/p" -q 2>"$T/err" || bad "plot: $(tail -3 "$T/err")"
  for n in rank_tornado rank_tornado_difference; do
    [ -s "$T/p/$n.png" ] && [ -s "$T/p/$n.gp" ] && ok || bad "figure $n"
  done
  python3 - "$T/p/rank_tornado.dat" "$T/x/rank_uncertainty_sobol.csv" "$T/x/rank_uncertainty_summary.csv" <<'PY' && ok || bad "tornado data"
import csv, sys, shlex
rows = [shlex.split(l) for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
assert len(rows) == 4, rows
st = [float(r[1]) for r in rows]
assert st == sorted(st), st                       # smallest at the bottom, largest on top
assert rows[-1][5] == "response.z_error", rows[-1]
with open(sys.argv[3]) as f:
    s = list(csv.reader(f))
h = s[0]
lead = [i for i, r in enumerate(s[1:]) if float(r[h.index("order")]) == 1][0]
with open(sys.argv[2]) as f:
    t = list(csv.reader(f))
H = t[0]
want = sorted(float(r[H.index("ST")]) for r in t[1:] if float(r[H.index("candidate")]) == lead)
assert all(abs(a - b) <= 1e-8 * max(1, abs(b)) for a, b in zip(st, want)), (st, want)
PY
else
  echo "skip: gnuplot not installed: the tornado charts are not checked"
fi

# without sensitivity there are no indices and no tornado, but still the bands
"$P" rank "$T/u.yaml" --set uncertainty.sensitivity=false -q >"$T/out" 2>&1 && ok || bad "sensitivity off"
grep -q "sampling cost: 16 samples x 2 candidates = 32 integrations" "$T/out" && ok || bad "cost without the AB_i rows"
grep -q "Sobol' indices" "$T/out" && bad "indices printed without sensitivity" || ok

# the same seed, the same numbers; another seed, others
"$P" rank "$T/u.yaml" -o "$T/v.h5" -q >/dev/null 2>&1 && "$P" export "$T/v.h5" --csv "$T/y" -q 2>/dev/null
cmp -s "$T/x/rank_uncertainty_metric.csv" "$T/y/rank_uncertainty_metric.csv" && ok || bad "same seed, other numbers"
"$P" rank "$T/u.yaml" --set uncertainty.seed=6 -o "$T/w.h5" -q >/dev/null 2>&1 && "$P" export "$T/w.h5" --csv "$T/z" -q 2>/dev/null
cmp -s "$T/x/rank_uncertainty_metric.csv" "$T/z/rank_uncertainty_metric.csv" && bad "another seed, same numbers" || ok

# an input drawn per candidate (per_candidate: true) is one design column per
# candidate, a group the AB_i rows swap together. With the response's error
# drawn independently for the two close candidates, coarse is no longer ahead
# in every sample (with the common score above it is: P = 1).
cfg "$T/i.yaml" lhs
sed -i 's/{key: response.z_error, dist: normal, mean: 0, sd: 1}/{key: response.z_error, dist: normal, mean: 0, sd: 1, per_candidate: true}/' "$T/i.yaml"
grep -q "per_candidate: true" "$T/i.yaml" || bad "per_candidate not in the test config"
"$P" rank "$T/i.yaml" -o "$T/i.h5" -q >"$T/out" 2>"$T/err" && ok || bad "per candidate: $(tail -2 "$T/err")"
grep -q "response.z_error .*normal 0 sd 1, drawn for each candidate" "$T/out" && ok ||
  bad "input line: $(grep z_error "$T/out" | head -1)"
grep -q "coarse 0.59 mm > fine 0.56 mm: P = .*NOT separated" "$T/out" && ok || bad "pair: $(grep ' > ' "$T/out")"
"$P" export "$T/i.h5" --csv "$T/ix" -q 2>"$T/err" || bad "export: $(tail -2 "$T/err")"
python3 - "$T/ix" <<'PY' && ok || bad "per-candidate design"
import csv, sys
d = sys.argv[1]
def rows(n):
    with open(f"{d}/rank_uncertainty_{n}.csv") as f:
        r = list(csv.reader(f))
    return r[0], [[float(v) for v in row] for row in r[1:]]
hd, des = rows("design")
assert hd[:3] == ["site.shmin", "mechanisms.creep.c", "candidates.sigma0"], hd
assert sorted(hd[3:]) == ["response.z_error[coarse 0.59 mm]", "response.z_error[fine 0.56 mm]"], hd
N, D = 8, 4                       # 4 inputs (Sobol' groups), 5 design columns
assert len(des) == N * (2 + D), len(des)
group = [0, 1, 2, 3, 3]           # design column -> input
for i in range(D):
    for j in range(N):
        ab = des[2 * N + i * N + j]
        for k in range(5):
            assert ab[k] == (des[N + j][k] if group[k] == i else des[j][k]), (i, j, k)
assert any(r[3] != r[4] for r in des[:2 * N]), "the two candidates' scores are one"
hp, pg = rows("p_greater")
hm, _ = rows("metric")
c, f = hm.index("coarse 0.59 mm"), hm.index("fine 0.56 mm")
assert 0 < pg[c][f] < 1, pg
PY

# a phase of the schedule as an input (schedule[i].pressure): the fluid
# pressure lowers the effective closure stress s' = Shmin - p_f, so each
# candidate's conductivity rises with it, sample by sample (monotone: the
# metric sorted by the sampled pressure is sorted too)
{ sed '/^uncertainty:/,$d' "$S/configs/tiny-rank.yaml"
  printf 'uncertainty:\n  samples: 8\n  seed: 3\n  sensitivity: false\n  inputs:\n'
  printf '    - {key: "schedule[0].pressure", dist: uniform, low: 12 MPa, high: 21 MPa}\n'; } >"$T/ph.yaml"
"$P" rank "$T/ph.yaml" -o "$T/ph.h5" -q >"$T/out" 2>"$T/err" && ok || bad "phase input: $(tail -2 "$T/err")"
grep -q "schedule\[0\].pressure .*uniform 12-21 MPa" "$T/out" && ok || bad "phase input line: $(grep schedule "$T/out")"
"$P" export "$T/ph.h5" --csv "$T/phx" -q 2>"$T/err" || bad "export: $(tail -2 "$T/err")"
python3 - "$T/phx" <<'PY' && ok || bad "conductivity rises with the phase's fluid pressure"
import csv, sys
d = sys.argv[1]
def rows(n):
    with open(f"{d}/rank_uncertainty_{n}.csv") as f:
        r = list(csv.reader(f))
    return r[0], [[float(v) for v in row] for row in r[1:]]
hd, des = rows("design")
hm, met = rows("metric")
assert hd == ["schedule[0].pressure"], hd
p = [r[0] for r in des]
assert min(p) >= 12e6 and max(p) <= 21e6 and max(p) - min(p) > 4e6, (min(p), max(p))
for c in range(len(hm)):
    m = [r[c] for r in met]
    order = sorted(range(len(p)), key=lambda i: p[i])
    assert all(m[order[k]] < m[order[k + 1]] for k in range(len(p) - 1)), (hm[c], p, m)
PY
"$P" check "$T/ph.yaml" --set 'uncertainty.samples=8' -q >/dev/null 2>&1 || bad "check of the phase input"
sed 's/schedule\[0\].pressure/schedule[1].pressure/' "$T/ph.yaml" >"$T/ph2.yaml"
"$P" rank "$T/ph2.yaml" -q >/dev/null 2>"$T/err"
[ $? -eq 2 ] && grep -q "schedule\[i\].pressure, schedule\[i\].temperature, schedule\[i\].duration with i in \[0, 0\]" "$T/err" && ok ||
  bad "a phase past the schedule: $(tail -1 "$T/err")"

# the Sobol' sequence design runs too
cfg "$T/s.yaml" sobol
"$P" rank "$T/s.yaml" -q >"$T/out" 2>"$T/err" && ok || bad "sobol design: $(tail -2 "$T/err")"
grep -q "A, B: Sobol' sequence" "$T/out" && ok || bad "sobol header"

# runs that fail in some samples: a life under 1 d has no state for the
# non-Darcy flow. Counted, kept (NAN), exit 1, the tables still written.
cfg "$T/f.yaml" lhs "{key: life, dist: uniform, low: 0.5 d, high: 2 d}"
"$P" rank "$T/f.yaml" -o "$T/f.h5" --csv "$T/f.csv" -q >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 1 ] && ok || bad "failed samples: exit $rc, want 1"
grep -Eq "error: [1-9][0-9]* of [0-9]+ sampled runs failed \(in [1-9][0-9]* of 56 samples" "$T/err" && ok ||
  bad "failure count: $(tail -2 "$T/err")"
grep -q "failed in sample" "$T/out" && ok || bad "failure message in the table"
[ -s "$T/f.h5" ] && [ -s "$T/f.csv" ] && ok || bad "results not kept"
"$P" export "$T/f.h5" --csv "$T/fx" -q 2>/dev/null
python3 - "$T/fx" <<'PY' && ok || bad "failed runs in the store"
import csv, sys, math
with open(f"{sys.argv[1]}/rank_uncertainty_summary.csv") as f:
    r = list(csv.reader(f))
h = r[0]
nf = [float(x[h.index("runs_failed")]) for x in r[1:]]
assert all(n > 0 for n in nf), nf
with open(f"{sys.argv[1]}/rank_uncertainty_metric.csv") as f:
    m = list(csv.reader(f))[1:]
nan = sum(1 for row in m for v in row if math.isnan(float(v)))
assert nan == sum(nf), (nan, nf)
PY

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
