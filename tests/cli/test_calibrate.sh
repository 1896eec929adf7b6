#!/usr/bin/env bash
# test_calibrate.sh - `propcond calibrate` (cli/cmd_calibrate.c,
# dem/crush_fit.c; docs/breakage.md, "Calibrating sigma0 on the crush test"):
# a product whose sheet value is the DEM's own fines at a known sigma0 (a
# twin experiment on the small column of test_crush.sh) is fitted from
# another sigma0; the answer is an exact hit or a bracket holding the known
# sigma0, the residuals are printed and the calibrated product resolves with
# the fitted strength; an input is never the output; a product that already
# has a strength is refused; the PRODUCT form's preset is the shipped
# crush-carbolite-20-40.yaml scene.
# pc-test-requires: frm
# $1 = build dir, $2 = source dir.
set -u
B=${1:?usage: test_calibrate.sh BUILD_DIR SOURCE_DIR}
S=${2:?usage: test_calibrate.sh BUILD_DIR SOURCE_DIR}
P="$B/propcond"
T=$(mktemp -d "${TMPDIR:-/tmp}/pc_calibrate.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "PASS $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
mkdir -p "$T/proppants"
SMALL=(--set "particles.diameter=0.5 mm" --set particles.void_ratio=0.9 --set "cell.diameter=2.6 mm"
  --set "crush.concentration=1 lb/ft^2" --set pack.max_steps=8000)
# the twin: the fines at sigma0 = 120 MPa, 7,500 psi
sed -e 's/^  stress: .*/  stress: [7500 psi]/' "$S/configs/proppants/carbolite-20-40.yaml" |
  sed -e 's/^  fines: .*/  fines: [FINES]/' >"$T/proppants/template.yaml"
sed -e 's/FINES/1/' "$T/proppants/template.yaml" >"$T/proppants/twin.yaml"
sed -e "s|proppants/carbolite-20-40.yaml|$T/proppants/twin.yaml|" "$S/configs/tiny-crush.yaml" >"$T/crush.yaml"
"$P" dem "$T/crush.yaml" "${SMALL[@]}" --set "breakage.sigma0=120 MPa" -o "$T/twin.h5" >"$T/twin.out" 2>&1 ||
  bad "twin run: $(tail -3 "$T/twin.out")"
f=$(awk '$1 == "dem:" && $2 == "7500" { print $4 }' "$T/twin.out")
if [ -n "$f" ] && awk -v f="$f" 'BEGIN { exit !(f > 0) }'; then ok "twin fines $f % at 120 MPa"; else bad "twin fines '$f': $(cat "$T/twin.out")"; fi
sed -e "s/FINES/${f:-0}/" "$T/proppants/template.yaml" >"$T/proppants/twin.yaml"
"$P" calibrate "$T/crush.yaml" "${SMALL[@]}" --tolerance 0.2 -o "$T/cal.yaml" >"$T/cal.out" 2>"$T/cal.err"
rc=$?
[ $rc -eq 0 ] && ok "calibrate ran" || bad "calibrate rc $rc: $(tail -3 "$T/cal.err")"
line=$(grep "fitted sigma0" "$T/cal.out")
lo=$(echo "$line" | sed -nE 's/.*bracket \[([0-9.e+-]+), ([0-9.e+-]+)\].*/\1/p')
hi=$(echo "$line" | sed -nE 's/.*bracket \[([0-9.e+-]+), ([0-9.e+-]+)\].*/\2/p')
res=$(sed -nE 's/.*7500 psi: .*residual ([-+0-9.]+) points/\1/p' "$T/cal.out")
if [ -n "$lo" ] && awk -v lo="$lo" -v hi="$hi" -v r="$res" 'BEGIN { exit !((lo <= 120 && 120 <= hi) || r + 0 == 0) }'; then
  ok "the known 120 MPa is in the bracket [$lo, $hi] or hit (residual $res)"
else
  bad "bracket [$lo, $hi], residual $res: $(cat "$T/cal.out")"
fi
grep -q "test  1: sigma0       170 MPa" "$T/cal.out" && ok "starts from the scene's sigma0" || bad "first test: $(head -3 "$T/cal.out")"
grep -q "^  sigma0: .* MPa" "$T/cal.yaml" && "$P" check "$T/cal.yaml" >"$T/chk" 2>&1 &&
  grep -q "strength.sigma0" "$T/chk" && ok "the calibrated product resolves" || bad "cal.yaml: $(cat "$T/chk" 2>/dev/null | head -3)"
# never an input
"$P" calibrate "$T/crush.yaml" "${SMALL[@]}" -o "$T/proppants/twin.yaml" >/dev/null 2>"$T/err1"
[ $? -eq 2 ] && ok "the product as output refused" || bad "product as output: $(cat "$T/err1")"
# a product that already has a strength
"$P" calibrate "$T/crush.yaml" "${SMALL[@]}" --set "particles.product=$T/cal.yaml" -o "$T/again.yaml" >/dev/null 2>"$T/err2"
[ $? -eq 2 ] && grep -q "already has a strength section" "$T/err2" && ok "a calibrated product is refused" ||
  bad "strength: $(cat "$T/err2")"
# the PRODUCT form's preset is the shipped scene (same resolved listing but the product's path)
"$P" check "$S/configs/crush-carbolite-20-40.yaml" | grep -vE "^#|particles.product|listing" | sort >"$T/a"
grep -q 'static const char preset\[\]' "$S/cli/cmd_calibrate.c" && ok "preset present" || bad "no preset"
for k in "diameter: 6 mm" "sigma0: 170 MPa" "d_ref: 0.6 mm" "weibull_m: 4.2" "min_diameter: 0.2 mm" "strength: weibull" \
  "youngs_modulus: 11 GPa" "growth_steps: 10000" "strain_increment: 0.002"; do
  grep -q "^ *$k" "$S/configs/crush-carbolite-20-40.yaml" || bad "the shipped config lacks '$k'"
  grep -q "$k" "$S/cli/cmd_calibrate.c" || bad "the preset lacks '$k'"
done
# the calibrated strength reaches a DEM scene on the calibrated product (key
# by key: a scene that sets breakage.sigma0 keeps its own)
s0=$(sed -n 's/^  sigma0: \([0-9.e+-]*\) MPa.*/\1/p' "$T/cal.yaml" | head -1)
{ sed -e "s|proppants/carbolite-20-40.yaml|$T/cal.yaml|" "$S/configs/tiny-product-dem.yaml"
  printf 'breakage:\n  enabled: true\n'; } >"$T/on-cal.yaml"
"$P" check "$T/on-cal.yaml" >"$T/chk2" 2>&1
grep -q "^breakage.sigma0 = $s0 MPa (strength of product" "$T/chk2" && ok "the scene runs at the calibrated sigma0" ||
  bad "calibrated sigma0 $s0 MPa not used: $(grep 'breakage.sigma0' "$T/chk2")"
grep -q "^breakage.d_ref = 0.6 mm (strength of product" "$T/chk2" && ok "and at its d_ref" ||
  bad "d_ref: $(grep 'breakage.d_ref' "$T/chk2")"
"$P" check "$T/on-cal.yaml" --set "breakage.sigma0=55 MPa" 2>&1 | grep -q "^breakage.sigma0 = 55 MPa" &&
  ok "a scene's own sigma0 wins" || bad "the scene's sigma0 was overridden"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
