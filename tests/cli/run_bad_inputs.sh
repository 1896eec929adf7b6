#!/usr/bin/env bash
# run_bad_inputs.sh - every case of tests/bad-inputs/MANIFEST (format in its
# header): run the propcond command line, check the exit code, that stderr
# holds every expected substring (and the line count when given), and, for
# exit 2, that no output (@OUT@ or @OUT@.partial) was written: the input was
# refused before any work. Usage: run_bad_inputs.sh PROPCOND SRCDIR
set -u
if [ $# -ne 2 ]; then
  echo "usage: $0 PROPCOND SRCDIR" >&2
  exit 2
fi
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
in=$src/tests/bad-inputs
manifest=$in/MANIFEST
if [ ! -x "$bin" ] || [ ! -f "$manifest" ]; then
  echo "$0: need an executable '$bin' and $manifest" >&2
  exit 2
fi
# Under ASan a memory error in a reading child must end it by a signal (as the
# crash itself would without ASan), so that the parent reports it: abort.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}abort_on_error=1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
skipped=0
# a build without the FRM breakage module (-DPC_FRM=OFF) skips the cases marked `requires frm`
has_frm=1
"$bin" --version | grep -q '^frm: no' && has_frm=0

# --- the HDF5 files the cases read
if ! "$bin" dem "$src/configs/tiny-dem.yaml" -o "$tmp/dem.h5" -q >"$tmp/mk.log" 2>&1; then
  echo "FAIL setup: propcond dem on configs/tiny-dem.yaml: $(tail -2 "$tmp/mk.log" | tr '\n' ' ')"
  echo "0 passed, 1 failed"
  exit 1
fi
head -c 10000 "$tmp/dem.h5" >"$tmp/trunc.h5"
cp "$tmp/dem.h5" "$tmp/corrupt.h5"
dd if=/dev/zero of="$tmp/corrupt.h5" bs=1 seek=96 count=64 conv=notrunc 2>/dev/null
: >"$tmp/empty.h5"
head -c 5000 /dev/urandom >"$tmp/random.h5"
printf 'kind: dem\nthis is a YAML file, not a store\n' >"$tmp/text.h5"
if command -v h5copy >/dev/null; then
  h5copy -i "$tmp/dem.h5" -o "$tmp/foreign.h5" -s /input -d /x
else
  echo "FAIL setup: h5copy (hdf5-tools) is needed to make a foreign HDF5 file"
  failed=$((failed + 1))
fi
cp "$tmp/dem.h5" "$tmp/gone.h5.partial"

subst() {
  local s=$1
  s=${s//@SRC@/$src}
  s=${s//@IN@/$in}
  s=${s//@OUT@/$out}
  s=${s//@DEM@/$tmp/dem.h5}
  s=${s//@TRUNC@/$tmp/trunc.h5}
  s=${s//@CORRUPT@/$tmp/corrupt.h5}
  s=${s//@EMPTY@/$tmp/empty.h5}
  s=${s//@RANDOM@/$tmp/random.h5}
  s=${s//@TEXT@/$tmp/text.h5}
  s=${s//@FOREIGN@/$tmp/foreign.h5}
  s=${s//@ONLYPARTIAL@/$tmp/gone.h5}
  printf '%s' "$s"
}

run_case() {
  [ -n "$name" ] || return 0
  if [ "$needs_frm" = 1 ] && [ "$has_frm" = 0 ]; then
    echo "SKIP $name (needs the FRM breakage module; this build has -DPC_FRM=OFF)"
    skipped=$((skipped + 1))
    return 0
  fi
  local why="" rc
  if [ -z "$cmd" ] || [ -z "$want_exit" ]; then
    why="case without 'run' or 'exit'"
  else
    # the command line is bash words: quotes group values with spaces
    local line
    line=$(subst "$cmd")
    line=${line/#propcond/\"\$bin\"}
    (cd "$tmp" && eval "$line") >"$tmp/out" 2>"$tmp/err" </dev/null
    rc=$?
    if [ "$rc" -ne "$want_exit" ]; then
      why="exit $rc, expected $want_exit"
    fi
    local e
    for e in "${expects[@]}"; do
      [ -n "$why" ] && break
      e=$(subst "$e")
      grep -qF -- "$e" "$tmp/err" || why="stderr lacks '$e'"
    done
    if [ -z "$why" ] && [ -n "$want_lines" ]; then
      local n
      n=$(grep -c '' "$tmp/err")
      [ "$n" -eq "$want_lines" ] || why="$n lines on stderr, expected $want_lines"
    fi
    if [ -z "$why" ] && [ "$want_exit" -eq 2 ] && { [ -e "$out" ] || [ -e "$out.partial" ]; }; then
      why="exit 2 but it wrote $(ls -d "$out"* | head -1)"
    fi
  fi
  if [ -z "$why" ]; then
    echo "PASS $name"
    passed=$((passed + 1))
  else
    echo "FAIL $name: $why; stderr: $(head -n 4 "$tmp/err" 2>/dev/null | tr '\n' '|')"
    failed=$((failed + 1))
  fi
  rm -rf "$out" "$out.partial" "$out.tmp"
}

name=""
ncase=0
while IFS= read -r l || [ -n "$l" ]; do
  case "$l" in
  "#"* | "") continue ;;
  "case "*)
    run_case
    name=${l#case }
    ncase=$((ncase + 1))
    out=$tmp/out-$ncase.h5
    want_exit=""
    want_lines=""
    needs_frm=0
    cmd=""
    expects=()
    ;;
  "exit "*) want_exit=${l#exit } ;;
  "lines "*) want_lines=${l#lines } ;;
  "requires frm") needs_frm=1 ;;
  "expect "*) expects+=("${l#expect }") ;;
  "run "*) cmd=${l#run } ;;
  *)
    echo "FAIL manifest: cannot read the line '$l'"
    failed=$((failed + 1))
    ;;
  esac
done <"$manifest"
run_case
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
