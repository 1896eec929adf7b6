#!/usr/bin/env bash
# test_rank_products.sh - products as ranking candidates (candidates.products;
# coupling/cpl_config.c, docs/config.md "Products as ranking candidates"): a
# data sheet's CARBOLITE 20/40 ranks beside the type-default LWC 20/40 with
# the sheet's values: its name, its d50, and its initial width
# w0 = concentration (1 + e0) / (ASG rho_w) = concentration / bulk density
# (checked by hand against the sheet's 1.57 g/cm^3), where the type default's
# is concentration 1.85 / 2710 kg/m^3; its sigma0 is the type default (stated
# as such by `rank` on stderr and by `check`) until a strength section gives
# one, which then sets it (moved to the candidate's d_ref, 0.5 mm); a path is
# relative to the config's folder; products alone are the whole candidate
# set; `table` takes them too. Analytic response, under a second.
# $1 = build dir, $2 = source dir.
set -u
B=${1:?usage: test_rank_products.sh BUILD_DIR SOURCE_DIR}
S=${2:?usage: test_rank_products.sh BUILD_DIR SOURCE_DIR}
P="$B/propcond"
T=$(mktemp -d "${TMPDIR:-/tmp}/pc_rank_products.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "PASS $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
attr() { h5dump -m %.17g -a "/rank/candidates/$2/$3" "$1" 2>/dev/null | awk '/\(0\)/ {sub(/.*\(0\): */, ""); gsub(/"/, ""); print; exit}'; }
close() { awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a == a && d <= r * (b < 0 ? -b : b)) }'; }

mkdir -p "$T/proppants"
cp "$S/configs/proppants/carbolite-20-40.yaml" "$T/proppants/"
# the sheet, by hand: bulk density 1.57 g/cm^3, ASG 2.71, d50 730 um
grep -q '^  bulk_density: 1.57 g/cm^3' "$T/proppants/carbolite-20-40.yaml" &&
  grep -q '^  apparent_specific_gravity: 2.71$' "$T/proppants/carbolite-20-40.yaml" &&
  grep -q '^  d50: 730 um' "$T/proppants/carbolite-20-40.yaml" && ok "the sheet's values are the ones checked below" ||
  bad "configs/proppants/carbolite-20-40.yaml changed: update the hand values of this test"
cat >"$T/r.yaml" <<'YAML'
kind: rank
fracture:
  concentration: 2 lb/ft^2
numerics:
  rtol: 1e-6
candidates:
  types: [lwc]
  meshes: ["20/40"]
  products: [proppants/carbolite-20-40.yaml]
YAML
conc=$(awk 'BEGIN { printf "%.17g", 2 * 0.45359237 / (0.3048 * 0.3048) }') # 2 lb/ft^2 in kg/m^2
"$P" rank "$T/r.yaml" -o "$T/r.h5" -q >"$T/out" 2>"$T/err"
rc=$?
[ "$rc" -eq 0 ] && ok "rank with a product candidate" || bad "rank: exit $rc: $(head -3 "$T/err")"
name=$(attr "$T/r.h5" c01 name)
[ "$name" = "CARBOLITE 20/40" ] && ok "the candidate is named by the product" || bad "c01 name '$name'"
w_p=$(attr "$T/r.h5" c01 initial_width_m)
w_t=$(attr "$T/r.h5" c00 initial_width_m)
want_p=$(awk -v c="$conc" 'BEGIN { printf "%.17g", c / 1570 }')
want_t=$(awk -v c="$conc" 'BEGIN { printf "%.17g", c * 1.85 / 2710 }')
close "$w_p" "$want_p" 1e-9 && ok "product w0 $w_p m = concentration / bulk density ($want_p)" ||
  bad "product w0 $w_p m, want concentration / bulk density = $want_p"
close "$w_t" "$want_t" 1e-9 && ok "type-default w0 $w_t m = concentration (1 + 0.85) / 2710" ||
  bad "type-default w0 $w_t, want $want_t"
d=$(attr "$T/r.h5" c01 diameter_m)
close "$d" 730e-6 1e-12 && ok "d50 from the sheet" || bad "c01 diameter $d m (want 730e-6)"
s0=$(attr "$T/r.h5" c01 sigma0_Pa)
close "$s0" 80e6 1e-12 && ok "no strength section: the lwc default sigma0" || bad "c01 sigma0 $s0 (want 80e6)"
# a lower e0 is a narrower, less porous pack: the product conducts less than the type default
grep -q '^1 .*LWC 20/40' "$T/out" && grep -q '^2 .*CARBOLITE 20/40' "$T/out" &&
  ok "the sheet's denser pack ranks below the type default" || bad "ranking: $(grep -E '^[12] ' "$T/out")"
"$P" rank "$T/r.yaml" -o "$T/r2.h5" >/dev/null 2>"$T/err"
grep -q "^propcond rank: candidates.products\[0\]: CARBOLITE 20/40 from .*sigma0 80 MPa at 0.5 mm, m 5 (type default of lwc: the product has no strength section)" "$T/err" &&
  ok "rank says the sigma0 is the type default" || bad "rank stderr: $(head -2 "$T/err")"
"$P" check "$T/r.yaml" >"$T/chk" 2>&1
grep -q "candidates.products\[0\] = CARBOLITE 20/40 from .*e0 0.7261 (bulk density 1570 kg/m^3), sigma0 80 MPa at 0.5 mm, m 5 (type default of lwc: the product has no strength section)" "$T/chk" &&
  ok "check states where each value came from" || bad "check: $(grep products "$T/chk")"

# a calibrated product (the strength section `propcond calibrate` writes) sets sigma0 and m
{
  cat "$T/proppants/carbolite-20-40.yaml"
  printf 'strength:\n  sigma0: 142.4 MPa\n  weibull_m: 4.2\n  d_ref: 0.6 mm\n  source: "test: a calibrated strength"\n'
} >"$T/proppants/cal.yaml"
sed -e 's|proppants/carbolite-20-40.yaml|proppants/cal.yaml|' -e '/types:/d' -e '/meshes:/d' "$T/r.yaml" >"$T/c.yaml"
"$P" rank "$T/c.yaml" -o "$T/c.h5" -q >"$T/out" 2>"$T/err"
rc=$?
[ "$rc" -eq 0 ] && ok "rank with a calibrated product alone" || bad "rank calibrated: exit $rc: $(head -3 "$T/err")"
n=$(h5ls "$T/c.h5/rank/candidates" 2>/dev/null | grep -c Group)
[ "$n" -eq 1 ] && ok "products alone are the whole candidate set" || bad "$n candidates (want 1)"
s0=$(attr "$T/c.h5" c00 sigma0_Pa)
m=$(attr "$T/c.h5" c00 weibull_m)
# at the candidate's d_ref 0.5 mm by the same law: 142.4 MPa (0.5/0.6)^(-3/4.2) = 162.2 MPa
want_s0=$(awk 'BEGIN { printf "%.17g", 142.4e6 * (0.5 / 0.6) ^ (-3 / 4.2) }')
close "$s0" "$want_s0" 1e-12 && close "$m" 4.2 1e-12 && ok "the calibrated sigma0 (at 0.5 mm: $s0 Pa) and m" ||
  bad "sigma0 $s0 (want $want_s0), m $m"
"$P" check "$T/c.yaml" 2>&1 | grep -q "sigma0 162.2 MPa at 0.5 mm, m 4.2 (the product's strength, 142.4 MPa at 0.6 mm: test: a calibrated strength)" &&
  ok "check names the product's strength" || bad "check: $("$P" check "$T/c.yaml" 2>&1 | grep products)"

# table takes the same candidates
sed -e 's/^kind: rank/kind: table/' "$T/c.yaml" >"$T/t.yaml"
"$P" table "$T/t.yaml" -o "$T/t.h5" -q >"$T/out" 2>"$T/err"
rc=$?
[ "$rc" -eq 0 ] && grep -q 'CARBOLITE 20/40' "$T/out" && ok "table with a product candidate" ||
  bad "table: exit $rc: $(head -3 "$T/err") $(head -3 "$T/out")"

echo "rank_products: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
