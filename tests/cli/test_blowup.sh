#!/usr/bin/env bash
# pc-test-requires: frm (its scenes are breakable, configs/tiny-grid-base.yaml; left out of -DPC_FRM=OFF builds)
# test_blowup.sh - a DEM run that becomes numerically unstable stops with a
# message saying what (particle, wall or energy), where (step, strain) and the
# likely cause, exits 1, and keeps the records up to that point in RUN.h5.partial
# marked failed (status "failed: numerical blow-up ...", status_code
# PC_ERR_UNSTABLE). The unstable run: the tiny breakable scene with a fixed
# time step just under the critical estimate (allowed by the config check:
# the Rayleigh/wall estimate is not a bound once Hertz contacts stiffen under
# 60 MPa). A fixed step above the estimate is refused before the run (exit 2,
# tests/bad-inputs). $1 = build dir, $2 = source dir.
set -u
B=$1
S=$2
P="$B/propcond"
T=$(mktemp -d "${TMPDIR:-/tmp}/pc-blowup.XXXXXX")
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
attr() { h5dump -a "$2" "$1" 2>/dev/null | sed -n 's/^ *(0): //p' | head -1; }

"$P" dem "$S/configs/tiny-grid-base.yaml" -o "$T/u.h5" -q --set "time.step=5e-7 s" \
  --set "loading.target_stress=60 MPa" --set "breakage.min_diameter=0.1 mm" >"$T/out" 2>"$T/err"
rc=$?
msg=$(grep "propcond: error:" "$T/err")
if [ $rc -eq 1 ] && grep -q "numerical blow-up during loading at step [0-9]* (strain 0\.[0-9]*): " <<<"$msg" &&
  grep -qE "particle id [0-9]+|particles id [0-9]+|kinetic energy" <<<"$msg" && grep -q "likely cause: .*time" <<<"$msg"; then
  ok "message: ${msg#propcond: error: dem run: }"
else
  bad "message: rc $rc, stderr: $(tr '\n' '|' <"$T/err")"
fi
rows=$(h5dump -H -d /run/records "$T/u.h5.partial" 2>/dev/null | sed -n 's/.*DATASPACE  SIMPLE { ( \([0-9]*\), .*/\1/p')
status=$(attr "$T/u.h5.partial" /run/status)
code=$(attr "$T/u.h5.partial" /run/status_code)
if [ ! -e "$T/u.h5" ] && [ "${rows:-0}" -ge 2 ] && [[ "$status" == '"failed: numerical blow-up'* ]] &&
  [ "$code" = '"PC_ERR_UNSTABLE"' ] && grep -q "records so far are in $T/u.h5.partial" "$T/err"; then
  ok "store: no u.h5, u.h5.partial holds $rows records, status failed, status_code PC_ERR_UNSTABLE"
else
  bad "store: rows '${rows:-}', status $status, code $code, u.h5 $([ -e "$T/u.h5" ] && echo exists || echo absent)"
fi
# the records kept are finite: the state was caught before it went non-finite
if h5dump -d /run/records -m %.9g "$T/u.h5.partial" 2>/dev/null | sed -n '/DATA {/,/}/p' | grep -qiE 'nan|inf'; then
  bad "records: a non-finite value was recorded"
else
  ok "records: all finite"
fi

# The scene as it is (automatic step, breakage) completes: the guard does not fire on a healthy run.
"$P" dem "$S/configs/tiny-grid-base.yaml" -o "$T/h.h5" -q >"$T/out2" 2>"$T/err2"
rc=$?
if [ $rc -eq 0 ] && [ "$(attr "$T/h.h5" /run/status)" = '"complete"' ]; then ok "automatic step: complete"; else
  bad "automatic step: rc $rc, $(tail -2 "$T/err2" | tr '\n' '|')"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
