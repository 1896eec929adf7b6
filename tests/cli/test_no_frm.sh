#!/usr/bin/env bash
# pc-test-requires: no-frm (registered only in a -DPC_FRM=OFF build)
# test_no_frm.sh - the build without the FRM breakage module: a breakable
# config is refused at validation with the rebuild hint and exit 2, before any
# work (no output written), for `check`, `dem` (file and --set) and `grid`; the
# single-particle command and config kind are absent; an unbreakable tiny run
# works and its store says "frm: no". $1 = build dir, $2 = source dir.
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
msg="this propcond was built without the FRM breakage module (cmake -DPC_FRM=OFF); rebuild with -DPC_FRM=ON"

"$P" --version | grep -q '^frm: no' && ok || bad "--version does not say 'frm: no': $("$P" --version | tail -1)"

# check: exactly one diagnostic, at the key's line and column in the file
f="$S/configs/reference-breakable.yaml"
line=$(grep -n '^  enabled: true' "$f" | head -1 | cut -d: -f1)
"$P" check "$f" >"$T/o" 2>"$T/e"
rc=$?
[ "$rc" -eq 2 ] && ok || bad "check breakable: exit $rc (want 2)"
[ "$(grep -c '' "$T/e")" -eq 1 ] && ok || bad "check breakable: $(grep -c '' "$T/e") lines on stderr (want 1): $(cat "$T/e")"
grep -qF "$f:$line:12: key 'breakage.enabled': breakage is not available: $msg" "$T/e" && ok ||
  bad "check breakable: unexpected diagnostic: $(cat "$T/e")"

# dem: refused before any work, nothing written
"$P" dem "$f" -o "$T/b.h5" >"$T/o" 2>"$T/e"
rc=$?
[ "$rc" -eq 2 ] && ok || bad "dem breakable: exit $rc (want 2)"
grep -qF "$msg" "$T/e" && ok || bad "dem breakable: message missing: $(head -3 "$T/e")"
[ ! -e "$T/b.h5" ] && [ ! -e "$T/b.h5.partial" ] && ok || bad "dem breakable wrote $(ls "$T"/b.h5*)"
"$P" dem "$S/configs/tiny-dem.yaml" --set breakage.enabled=true -o "$T/s.h5" >"$T/o" 2>"$T/e"
rc=$?
[ "$rc" -eq 2 ] && grep -qF "key 'breakage.enabled': breakage is not available" "$T/e" && ok ||
  bad "dem --set breakage.enabled=true: exit $rc: $(head -3 "$T/e")"
[ ! -e "$T/s.h5" ] && ok || bad "dem --set breakage wrote a store"

# grid of breakable points: refused at validation too
"$P" grid "$S/configs/tiny-grid.yaml" -o "$T/g.h5" >"$T/o" 2>"$T/e"
rc=$?
[ "$rc" -eq 2 ] && grep -qF "$msg" "$T/e" && ok || bad "grid breakable: exit $rc: $(head -3 "$T/e")"
[ ! -e "$T/g.h5" ] && ok || bad "grid breakable wrote a store"

# single-particle: neither the command nor the config kind exists
"$P" single-particle "$S/configs/single-particle.yaml" >"$T/o" 2>"$T/e"
rc=$?
[ "$rc" -eq 2 ] && grep -q "unknown command 'single-particle'" "$T/e" && ok || bad "single-particle: exit $rc: $(head -2 "$T/e")"
"$P" --help | grep -q 'single-particle' && bad "--help lists single-particle" || ok
"$P" check "$S/configs/single-particle.yaml" >"$T/o" 2>"$T/e"
rc=$?
[ "$rc" -eq 2 ] && grep -q "unknown kind 'single_particle'" "$T/e" && ok || bad "check single_particle: exit $rc: $(head -2 "$T/e")"

# an unbreakable run works, and its store names the build
"$P" check "$S/configs/reference-unbreakable.yaml" >/dev/null 2>"$T/e" && ok || bad "check unbreakable: $(head -3 "$T/e")"
"$P" dem "$S/configs/tiny-dem.yaml" -o "$T/u.h5" -q >"$T/o" 2>"$T/e"
rc=$?
[ "$rc" -eq 0 ] && ok || bad "dem tiny unbreakable: exit $rc: $(tail -3 "$T/e")"
"$P" info "$T/u.h5" >"$T/info" 2>&1 && grep -q '^frm: *no' "$T/info" && ok || bad "info: no 'frm: no' line: $(head -8 "$T/info")"
rows=$("$P" export "$T/u.h5" --csv - 2>/dev/null | wc -l)
[ "$rows" -gt 3 ] && ok || bad "export of the unbreakable run: $rows lines"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
