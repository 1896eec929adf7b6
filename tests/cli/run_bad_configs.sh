#!/usr/bin/env bash
# run_bad_configs.sh - `propcond check` on every broken config in a folder: each must
# exit 2 with exactly one diagnostic line "FILE:LINE:COL: ..." that contains the
# text of its first line "# expect: <text>". Usage: run_bad_configs.sh PROPCOND DIR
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
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The reference every broken file deviates from must itself be valid.
if [ -f "$dir/reference.good" ]; then
  cp "$dir/reference.good" "$tmp/reference.yaml"
  if "$bin" check -q "$tmp/reference.yaml" >"$tmp/out" 2>"$tmp/err"; then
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
  "$bin" check "$f" >"$tmp/out" 2>"$tmp/err"
  rc=$?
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
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
