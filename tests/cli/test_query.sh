#!/usr/bin/env bash
# pc-test-requires: frm (its scenes are breakable, configs/tiny-grid-base.yaml; left out of -DPC_FRM=OFF builds)
# test_query.sh - `propcond query` on a surrogate fitted to the tiny grid on 3 diameters (0.5, 0.55,
# 0.6 mm x 2 seeds; sigma0 and m at one value each): at the grid's diameters the surrogate's K/K0 agrees
# with the grid summary's (the same equilibrated reading, core/pc_curve.h) within its stated 1 sigma; text
# and CSV rows; a key left out is taken only on a one-value axis, and said; a point or stress outside the
# fitted domain is an out_of_domain row naming the coordinate and exit 1, the rows inside still answered;
# a key left out on a fitted axis exits 2 naming the key and its range. And `fit --holdout-every 2`'s
# held-out check (0.55 mm held out): its /surrogate/holdout_check table is what the query's own answers at
# the held-out curves' equilibrated records give (n, bias, RMSE, coverage), recomputed here from `query`
# and the records. (Bad keys and values: tests/bad-inputs/MANIFEST.)
# $1 = build dir, $2 = source dir.
set -u
B=$1
S=$2
P="$B/propcond"
T=$(mktemp -d "${TMPDIR:-/tmp}/pc-query.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() {
  pass=$((pass + 1))
  echo "PASS $*"
}
bad() {
  fail=$((fail + 1))
  echo "FAIL $*"
}

cp "$S/configs/tiny-grid.yaml" "$S/configs/tiny-grid-base.yaml" "$T/"
sed -i 's/^  particles.diameter: \[0.55 mm, 0.6 mm\]$/  particles.diameter: [0.5 mm, 0.55 mm, 0.6 mm]/' "$T/tiny-grid.yaml"
grep -q '^  particles.diameter: \[0.5 mm, 0.55 mm, 0.6 mm\]$' "$T/tiny-grid.yaml" || bad "could not set 3 diameters in the copied tiny-grid.yaml"
"$P" grid "$T/tiny-grid.yaml" -o "$T/g.h5" -j 2 -q >/dev/null 2>"$T/g.err" || bad "grid: $(tail -2 "$T/g.err")"
"$P" fit "$T/g.h5" -o "$T/s.h5" -q >/dev/null 2>"$T/f.err" || bad "fit: $(tail -2 "$T/f.err")"

# 1. the grid summary (the mean over seeds of /index's K/K0 at 5, 10, 20 MPa) and the surrogate at the
# same diameter and stresses agree within the surrogate's 1 sigma; /index carries the record gap of each
"$P" export "$T/g.h5" --csv - >"$T/index.csv" 2>/dev/null
head -1 "$T/index.csv" | grep -q 'K/K0 at 10 MPa,K/K0 at 20 MPa,gap at 5 MPa,gap at 10 MPa,gap at 20 MPa' &&
  ok "index: a record gap column per summary stress" || bad "index header: $(head -1 "$T/index.csv")"
for d in 0.5 0.55 0.6; do
  "$P" query "$T/s.h5" --set "particles.diameter=$d mm" --stress "5 MPa" --stress "10 MPa" --stress "20 MPa" \
    --csv - >"$T/q$d.csv" 2>"$T/q.err"
  rc=$?
  # index columns: point, diameter, seed, status, wall, steps, K/K0 at 5/10/20 (7-9)
  res=$(awk -F, -v d="$d" 'NR == FNR { if (FNR > 1 && $2 * 1e3 > d - 1e-6 && $2 * 1e3 < d + 1e-6 && $4 == 1) {
           for (k = 0; k < 3; k++) { sum[k] += $(7 + k) } n++ } next }
         FNR > 1 { k = FNR - 2; m = sum[k] / n; diff = $5 - m; if (diff < 0) diff = -diff
           printf "%s MPa: summary %.4f query %.4f sigma %.4f %s\n", $4, m, $5, $6, (n == 2 && $12 == "ok" && diff <= $6) ? "agree" : "DISAGREE" }' \
    "$T/index.csv" "$T/q$d.csv")
  if [ $rc -eq 0 ] && [ "$(echo "$res" | grep -c ' agree$')" = 3 ]; then
    ok "d $d mm: grid summary and surrogate within 1 sigma: $(echo "$res" | tr '\n' ';')"
  else
    bad "d $d mm (rc $rc): $res $(cat "$T/q.err")"
  fi
done

# 2. text: the fitted domain, the values taken on one-value axes (said), what strain is, an ok row per stress
"$P" query "$T/s.h5" --set "particles.diameter=0.58 mm" >"$T/t.out" 2>"$T/t.err"
rc=$?
if [ $rc -eq 0 ] && grep -q "breakage.sigma0 40 MPa (its only value), breakage.weibull_m 3 (its only value)" "$T/t.out" &&
  grep -q "strain = (e0 - e)/(1 + e0)" "$T/t.out" && [ "$(grep -c ' ok$' "$T/t.out")" = 2 ] &&
  grep -q "stress 0-20 MPa" "$T/t.out"; then
  ok "text: default stresses 10 and 20 MPa (the fitted range ends at 20), one-value axes said"
else
  bad "text (rc $rc): $(cat "$T/t.out" "$T/t.err")"
fi

# 3. a stress beyond the fitted range: that row out_of_domain naming the stress, the other answered, exit 1
"$P" query "$T/s.h5" --set "particles.diameter=0.58 mm" --stress "10 MPa" --stress "25 MPa" --csv "$T/o.csv" \
  >"$T/o.out" 2>"$T/o.err"
rc=$?
if [ $rc -eq 1 ] && grep -q ' ok$' "$T/o.out" && grep -q "out_of_domain: stress 25 MPa outside 0-20 MPa" "$T/o.out" &&
  grep -q "^propcond query: error: 1 of 2 rows outside the fitted domain of $T/s.h5 (stress 25 MPa outside 0-20 MPa)" "$T/o.err" &&
  grep -q ',25,nan,.*,out_of_domain,"stress 25 MPa outside 0-20 MPa"$' "$T/o.csv" && grep -q ',10,.*,ok,$' "$T/o.csv"; then
  ok "stress out of domain: row named, exit 1, the row inside answered (text and --csv FILE)"
else
  bad "stress out of domain (rc $rc): $(cat "$T/o.out" "$T/o.err" "$T/o.csv")"
fi

# 4. a point outside the box in two coordinates: every row says both, exit 1
"$P" query "$T/s.h5" --set "particles.diameter=0.7 mm" --set "breakage.sigma0=60 MPa" --stress "10 MPa" \
  --csv - >"$T/p.csv" 2>"$T/p.err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'out_of_domain,"particles.diameter 0.7 mm outside 0.4982-0.6022 mm; breakage.sigma0 60 MPa outside 40-40 MPa"$' "$T/p.csv" &&
  grep -q "1 of 1 rows outside" "$T/p.err"; then
  ok "point out of domain: both coordinates named, exit 1"
else
  bad "point out of domain (rc $rc): $(cat "$T/p.csv" "$T/p.err")"
fi

# 5. the diameter left out: the surrogate was fitted over a range of it, so the query needs it (exit 2)
"$P" query "$T/s.h5" >"$T/m.out" 2>"$T/m.err"
rc=$?
if [ $rc -eq 2 ] && [ ! -s "$T/m.out" ] &&
  grep -q "give --set particles.diameter=VALUE (a length > 0, e.g. \"0.42 mm\"; the surrogate $T/s.h5 covers 0.4982-0.6022 mm)" "$T/m.err"; then
  ok "a fitted axis left out: exit 2 naming the key and the range"
else
  bad "missing key (rc $rc): $(cat "$T/m.out" "$T/m.err")"
fi

# 6. fit's held-out check, recomputed: hold out 0.55 mm (every 2nd grid point), then ask `query` at every
# equilibrated record (no later record at a lower stress) of its 2 curves and compare with DEM there
"$P" fit "$T/g.h5" -o "$T/h.h5" --holdout-every 2 >"$T/h.out" 2>"$T/h.err"
rc=$?
"$P" export "$T/h.h5" --csv - --table /surrogate/holdout_check >"$T/chk.csv" 2>>"$T/h.err"
: >"$T/mine.txt"
for h in $(awk -F, 'NR > 1 && $2 > 0.000549 && $2 < 0.000551 { print $1 }' "$T/index.csv"); do
  hash=$(h5dump -d /index_points "$T/g.h5" | grep -o '[0-9a-f]\{16\}' | sed -n "$((h + 1))p")
  "$P" export "$T/g.h5" --csv - --table "/points/$hash/records" >"$T/r.csv"
  # records: strain 1, stress MPa 2, void ratio 4, K/K0 6; the equilibrated branch by a backward scan
  awk -F, 'NR > 1 { n++; s[n] = $2; line[n] = $1 " " $2 " " $4 " " $6 }
    END { low = 1e300; for (i = n; i >= 1; i--) if (s[i] < low) { keep[i] = 1; low = s[i] }
          for (i = 1; i <= n; i++) if (keep[i]) print line[i] }' "$T/r.csv" >"$T/eq.txt"
  args=()
  while read -r eps st e k; do args+=(--stress "$st MPa"); done <"$T/eq.txt"
  "$P" query "$T/h.h5" --set "particles.diameter=0.55 mm" "${args[@]}" --csv - >"$T/qa.csv" 2>/dev/null
  # pair each query row with its record; rows beyond the fitted range (out_of_domain) are not counted
  paste -d' ' "$T/eq.txt" <(tail -n +2 "$T/qa.csv" | tr ',' ' ') >>"$T/mine.txt"
done
# columns of mine.txt: dem strain, stress, e, K | d, sigma0, m, stress, K, K sigma, strain, strain sigma, ...
cmp=$(awk 'NR == FNR { if (FNR > 1) { for (j = 1; j <= NF; j++) tab[FNR - 1, j] = $j } next }
  $16 == "ok" { b = $2 < 10 ? 1 : $2 < 20 ? 2 : $2 < 35 ? 3 : 4; n[b]++
    dk = $9 - $4; de = $11 - $1; bk[b] += dk; sk[b] += dk * dk; be[b] += de
    c1[b] += (dk < 0 ? -dk : dk) <= $10; c2[b] += (dk < 0 ? -dk : dk) <= 2 * $10 }
  END { bad = 0
    for (b = 1; b <= 4; b++) {
      if (tab[b, 3] != n[b] + 0) { printf "band %d: n %s, recomputed %d; ", b, tab[b, 3], n[b]; bad++; continue }
      if (!n[b]) continue
      want[1] = bk[b] / n[b]; want[2] = sqrt(sk[b] / n[b]); want[3] = c1[b] / n[b]; want[4] = c2[b] / n[b]; want[5] = be[b] / n[b]
      col[1] = 5; col[2] = 6; col[3] = 8; col[4] = 9; col[5] = 10
      for (j = 1; j <= 5; j++) { d = tab[b, col[j]] - want[j]; if (d < 0) d = -d
        if (d > 1e-6) { printf "band %d column %d: %s, recomputed %.10g; ", b, col[j], tab[b, col[j]], want[j]; bad++ } }
      printf "band %d: n %d K bias %+.4f rmse %.4f cov %.2f/%.2f; ", b, n[b], want[1], want[2], want[3], want[4] }
    print (bad ? "MISMATCH" : "same") }' FS=, "$T/chk.csv" FS=' ' "$T/mine.txt")
if [ $rc -eq 0 ] && grep -q "^held-out check (the query's answers at the held-out records" "$T/h.out" &&
  [ "$(awk -F, 'NR == 2 { print ($3 > 0) }' "$T/chk.csv")" = 1 ] && [ "${cmp##* }" = same ]; then
  ok "held-out check: the stored table is the query's answers at the held-out records: $cmp"
else
  bad "held-out check (rc $rc): $cmp $(tail -3 "$T/h.err")"
fi

# the sign test per held-out curve (2 curves at 0.55 mm): the counts of each
# band add up to at most the curves, p is the exact two-sided binomial one,
# and the fit prints it
python3 - "$T/chk.csv" <<'PY' && ok "sign test per held-out curve: counts and p" || bad "sign test columns"
import csv, math, sys
r = list(csv.reader(open(sys.argv[1])))
h = r[0]
seen = 0
for row in r[1:]:
    v = dict(zip(h, row))
    a, b = float(v["k_curves_above"]), float(v["k_curves_below"])
    n = a + b
    assert a == int(a) and b == int(b) and n <= 2, (a, b)
    if n == 0:
        assert v["k_sign_p"].lower() == "nan", v["k_sign_p"]
        continue
    seen += 1
    k = int(min(a, b))
    want = min(1.0, 2 * sum(math.comb(int(n), i) for i in range(k + 1)) / 2 ** n)
    assert abs(float(v["k_sign_p"]) - want) < 1e-12, (v["k_sign_p"], want)
assert seen > 0, "no band with a signed curve"
PY
grep -q "sign test of K per held-out curve .* above / .* below, p = " "$T/h.out" && ok "fit prints the sign test" ||
  bad "no sign test line: $(grep -i sign "$T/h.out")"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
