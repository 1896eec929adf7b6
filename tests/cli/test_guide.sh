#!/usr/bin/env bash
# pc-test-requires: frm (the guide runs breakable scenes, grids and single-particle tests)
# test_guide.sh - every command of the user's guide works as written:
# tools/guide-commands runs the blocks of docs/guide.md marked `<!-- test -->`
# (tiny configs) in a fresh directory; also checks that the extraction finds
# the blocks and that a failing block is reported as a failure.
# $1 = build dir, $2 = source dir.
set -u
B=$1
S=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }

# the extractor: finds the tested blocks, leaves the others
n=$("$S/tools/guide-commands" --list "$S/docs/guide.md" | wc -l)
[ "$n" -ge 10 ] && ok || bad "guide-commands --list found $n tested blocks (want >= 10)"
"$S/tools/guide-commands" --list "$S/docs/guide.md" | grep -q "mpirun" && bad "a not-tested block (mpirun) is listed as tested" || ok

# a failing block fails the run and is named by its line
cat >"$T/g.md" <<'MD'
<!-- test -->
```sh
echo fine
```

<!-- not tested: shown only -->
```sh
exit 7
```

<!-- test -->
```sh
propcond no-such-command
```
MD
"$S/tools/guide-commands" --build "$B" "$T/g.md" >"$T/out" 2>&1
rc=$?
[ $rc -eq 1 ] && ok || bad "a guide with a failing block: exit $rc (want 1)"
grep -q "FAIL  g.md:13" "$T/out" && ok || bad "the failing block is not named by its line: $(cat "$T/out")"
grep -q "1 blocks passed, 1 failed" "$T/out" && ok || bad "the not-tested block ran, or the count is wrong: $(tail -1 "$T/out")"

# the guide itself
"$S/tools/guide-commands" --build "$B" "$S/docs/guide.md" >"$T/guide.out" 2>&1
rc=$?
cat "$T/guide.out"
[ $rc -eq 0 ] && ok || bad "docs/guide.md: a tested block failed (exit $rc)"
grep -q " 0 failed" "$T/guide.out" && ok || bad "guide-commands summary"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
