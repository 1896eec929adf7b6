#!/usr/bin/env bash
# run_bad_configs.sh - `propcond check` on every broken config in a folder: each must
# exit 2 with exactly one diagnostic line "FILE:LINE:COL: ..." that contains the
# text of its first line "# expect: <text>". Usage: run_bad_configs.sh PROPCOND DIR
# A build without the FRM breakage module (-DPC_FRM=OFF; `--version` says "frm: no")
# also reports "breakage is not available" at breakage.enabled for the files that
# enable breakage: that line is set aside (and must be the only one for the
# reference), and files with a line "# requires: frm" are skipped.
set -u
if [ $# -ne 2 ]; then
  echo "usage: $0 PROPCOND DIR" >&2
  exit 2
fi
bin=$1
dir=${2%/}
if [ ! -x "$bin" ]; then
  echo "$0: '$bin' is not an executable" >&2
  exit 2
fi
passed=0
failed=0
skipped=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
has_frm=1
"$bin" --version | grep -q '^frm: no' && has_frm=0
nofrm="key 'breakage.enabled': breakage is not available: this propcond was built without the FRM breakage module"

# The reference every broken file deviates from must itself be valid.
if [ -f "$dir/reference.good" ]; then
  cp "$dir/reference.good" "$tmp/reference.yaml"
  if [ "$has_frm" = 0 ]; then
    "$bin" check -q "$tmp/reference.yaml" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    if [ "$rc" -eq 2 ] && [ "$(grep -c '' "$tmp/err")" -eq 1 ] && grep -qF "$nofrm" "$tmp/err" &&
      grep -q "^$tmp/reference.yaml:[0-9]*:[0-9]*: " "$tmp/err"; then
      echo "PASS reference.good (breakable: refused by the build without FRM, exit 2, one line)"
      passed=$((passed + 1))
    else
      echo "FAIL reference.good without FRM: exit $rc; stderr: $(head -3 "$tmp/err" | tr '\n' '|')"
      failed=$((failed + 1))
    fi
  elif "$bin" check -q "$tmp/reference.yaml" >"$tmp/out" 2>"$tmp/err"; then
    echo "PASS reference.good (valid, exit 0)"
    passed=$((passed + 1))
  else
    echo "FAIL reference.good: exit $? on the valid reference: $(head -3 "$tmp/err" | tr '\n' ' ')"
    failed=$((failed + 1))
  fi
fi

shopt -s nullglob
files=("$dir"/*.yaml)
if [ ${#files[@]} -eq 0 ]; then
  echo "$0: no *.yaml files in '$dir'" >&2
  exit 2
fi
for f in "${files[@]}"; do
  name=${f##*/}
  first=$(head -n 1 "$f")
  case "$first" in
  "# expect: "*) expect=${first#"# expect: "} ;;
  *)
    echo "FAIL $name: first line is not '# expect: <text>'"
    failed=$((failed + 1))
    continue
    ;;
  esac
  if [ "$has_frm" = 0 ] && sed -n 2p "$f" | grep -q '^# requires: frm'; then
    echo "SKIP $name (needs the FRM breakage module)"
    skipped=$((skipped + 1))
    continue
  fi
  "$bin" check "$f" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  if [ "$has_frm" = 0 ]; then
    grep -vF -- "$nofrm" "$tmp/err" >"$tmp/err2"
    mv "$tmp/err2" "$tmp/err"
  fi
  nlines=$(grep -c '' "$tmp/err")
  diag=$(head -n 1 "$tmp/err")
  why=""
  if [ "$rc" -ne 2 ]; then
    why="exit $rc, expected 2"
  elif [ "$nlines" -ne 1 ]; then
    why="$nlines lines on stderr, expected exactly one"
  elif [[ "$diag" != "$f":[0-9]*:[0-9]*:\ * ]]; then
    why="the line does not start with '$f:LINE:COL: '"
  elif [[ "$diag" != *"$expect"* ]]; then
    why="the line does not contain '$expect'"
  fi
  if [ -z "$why" ]; then
    echo "PASS $name"
    passed=$((passed + 1))
  else
    echo "FAIL $name: $why; stderr: $(head -n 3 "$tmp/err" | tr '\n' '|')"
    failed=$((failed + 1))
  fi
done
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
