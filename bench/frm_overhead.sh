#!/usr/bin/env bash
# frm_overhead.sh - what the FRM breakage module costs an unbreakable run (issue 4):
# builds propcond twice, with the module (-DPC_FRM=ON) and without it
# (-DPC_FRM=OFF), Release, in build-frm-on/ and build-frm-off/; then runs the
# unbreakable reference scene (configs/reference-unbreakable.yaml, `propcond dem`)
# alternately ON, OFF, ON, OFF... R times each, and prints per build the median
# and min..max of the loading throughput (particle-steps/s, wall clock, as the dem
# command reports it), the run's wall time and its CPU time (user+sys), the
# ON/OFF ratio of the medians and of each alternating pair, and the run-to-run
# spread (max-min)/median of each build: the noise the ratio is to be read against.
# It also checks that both builds write identical records (/run/records as CSV,
# every run against the first ON run): the physics must not change.
# Figures and the machine they were measured on: docs/performance.md.
#
# Usage: bench/frm_overhead.sh [-r R] [--no-build] [CONFIG]
#   -r R        repetitions per build (default 5)
#   --no-build  reuse build-frm-on/ and build-frm-off/ as they are
#   CONFIG      an unbreakable dem config (default configs/reference-unbreakable.yaml)
# Environment: JOBS (build parallelism, default 2), BUILD_ON, BUILD_OFF (build dirs).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
reps=5
build=1
cfg=$root/configs/reference-unbreakable.yaml
while [ $# -gt 0 ]; do
  case "$1" in
    -r) reps=${2:?-r needs a count}; shift ;;
    --no-build) build=0 ;;
    -h | --help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "frm_overhead.sh: unknown option $1" >&2; exit 2 ;;
    *) cfg=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") ;;
  esac
  shift
done
[[ "$reps" =~ ^[1-9][0-9]*$ ]] || { echo "frm_overhead.sh: -r wants a positive count, got '$reps'" >&2; exit 2; }
on=${BUILD_ON:-$root/build-frm-on}
off=${BUILD_OFF:-$root/build-frm-off}
jobs=${JOBS:-2}

if [ "$build" = 1 ]; then
  for v in ON OFF; do
    dir=$on
    [ "$v" = OFF ] && dir=$off
    echo "== building PC_FRM=$v in $dir (Release, -j$jobs)"
    cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DPC_FRM=$v -DPC_BUILD_TESTS=OFF \
      -DPC_BUILD_BENCH=OFF >/dev/null
    cmake --build "$dir" -j"$jobs" --target propcond >/dev/null
  done
fi
for dir in "$on" "$off"; do
  [ -x "$dir/propcond" ] || { echo "frm_overhead.sh: no $dir/propcond (run without --no-build)" >&2; exit 2; }
done
"$on/propcond" --version | grep -q '^frm: yes' || { echo "frm_overhead.sh: $on/propcond is not a PC_FRM=ON build" >&2; exit 2; }
"$off/propcond" --version | grep -q '^frm: no' || { echo "frm_overhead.sh: $off/propcond is not a PC_FRM=OFF build" >&2; exit 2; }
# the scene must be unbreakable: the OFF build refuses anything else
"$off/propcond" check -q "$cfg" >/dev/null

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
results=$tmp/results # build rep loading_psps wall_s cpu_s load1
: >"$results"
echo "== $reps x 2 runs of $(basename "$cfg"), alternating ON/OFF; $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at start"
for i in $(seq 1 "$reps"); do
  for v in ON OFF; do
    dir=$on
    [ "$v" = OFF ] && dir=$off
    load=$(cut -d' ' -f1 /proc/loadavg)
    out=$tmp/$v-$i
    /usr/bin/time -f '%U %S' -o "$out.time" "$dir/propcond" dem "$cfg" -o "$out.h5" >"$out.log" 2>"$out.err" || {
      echo "frm_overhead.sh: run $v $i failed: $(tail -3 "$out.err")" >&2
      exit 1
    }
    # dem: wall time 2.63 s, loading 9.31e+06 particle-steps/s, ...
    line=$(grep 'wall time' "$out.log" || true)
    wall=$(sed -n 's/.*wall time \([0-9.e+-]*\) s.*/\1/p' <<<"$line")
    psps=$(sed -n 's/.*loading \([0-9.e+-]*\) particle-steps\/s.*/\1/p' <<<"$line")
    if [ -z "$wall" ] || [ -z "$psps" ]; then # no summary line: read the store's attributes
      wall=$("$dir/propcond" info "$out.h5" 2>/dev/null | sed -n 's/^ *@wall_time_s = //p' | head -1)
      psps=$("$dir/propcond" info "$out.h5" 2>/dev/null | sed -n 's/^ *@particle_steps_per_s = //p' | head -1)
    fi
    cpu=$(awk '{print $1 + $2}' "$out.time")
    echo "$v $i $psps $wall $cpu $load" >>"$results"
    printf '  run %2d %-3s  loading %9.3e particle-steps/s  wall %6.2f s  cpu %6.2f s  (load %s)\n' \
      "$i" "$v" "$psps" "$wall" "$cpu" "$load"
    "$dir/propcond" export "$out.h5" --csv - >"$out.csv" 2>/dev/null
  done
done

# identical physics: every run's records against the first ON run's
same=1
for f in "$tmp"/*-*.csv; do
  if ! cmp -s "$tmp/ON-1.csv" "$f"; then
    same=0
    echo "  records differ: $(basename "$f" .csv) vs ON-1 ($(diff "$tmp/ON-1.csv" "$f" | grep -c '^[<>]') lines)"
  fi
done
nrec=$(($(grep -c '' "$tmp/ON-1.csv") - 1))

awk -v reps="$reps" -v same="$same" -v nrec="$nrec" '
function sort(a, n,   i, j, t) { for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t } }
function med(a, n,   b, i) { for (i = 1; i <= n; i++) b[i] = a[i]; sort(b, n); return n % 2 ? b[(n + 1) / 2] : (b[n / 2] + b[n / 2 + 1]) / 2 }
function mn(a, n,   i, m) { m = a[1]; for (i = 2; i <= n; i++) if (a[i] < m) m = a[i]; return m }
function mx(a, n,   i, m) { m = a[1]; for (i = 2; i <= n; i++) if (a[i] > m) m = a[i]; return m }
{ k = $1; n[k]++; p[k, n[k]] = $3; w[k, n[k]] = $4; c[k, n[k]] = $5; l[n[k] + (k == "OFF" ? reps : 0)] = $6 }
END {
  for (q = 1; q <= 3; q++) {
    name = q == 1 ? "loading particle-steps/s" : (q == 2 ? "wall time, s" : "CPU time (user+sys), s")
    for (b = 1; b <= 2; b++) {
      k = b == 1 ? "ON" : "OFF"
      for (i = 1; i <= reps; i++) x[i] = q == 1 ? p[k, i] : (q == 2 ? w[k, i] : c[k, i])
      M[q, b] = med(x, reps); L[q, b] = mn(x, reps); H[q, b] = mx(x, reps)
      S[q, b] = M[q, b] > 0 ? (H[q, b] - L[q, b]) / M[q, b] : 0
    }
    for (i = 1; i <= reps; i++) {
      on = q == 1 ? p["ON", i] : (q == 2 ? w["ON", i] : c["ON", i])
      off = q == 1 ? p["OFF", i] : (q == 2 ? w["OFF", i] : c["OFF", i])
      r[i] = off > 0 ? on / off : 0
    }
    R[q] = M[q, 2] > 0 ? M[q, 1] / M[q, 2] : 0; PR[q] = med(r, reps); PL[q] = mn(r, reps); PH[q] = mx(r, reps)
    N[q] = name
  }
  printf "\n%-26s | %-32s | %-32s | %-8s | %-23s | %s\n", "R = " reps " runs each", "PC_FRM=ON median [min..max]", "PC_FRM=OFF median [min..max]", "ON/OFF", "pairs ON/OFF med [range]", "spread ON / OFF"
  printf "%s\n", "---------------------------+----------------------------------+----------------------------------+----------+-------------------------+----------------"
  for (q = 1; q <= 3; q++) {
    fmt = q == 1 ? "%9.3e [%9.3e..%9.3e]" : "%9.2f [%9.2f..%9.2f]"
    printf "%-26s | " fmt " | " fmt " | %8.3f | %6.3f [%6.3f..%6.3f] | %5.1f %% / %5.1f %%\n", N[q], M[q, 1], L[q, 1], H[q, 1], M[q, 2], L[q, 2], H[q, 2], R[q], PR[q], PL[q], PH[q], 100 * S[q, 1], 100 * S[q, 2]
  }
  printf "(ON/OFF: for the throughput above 1 means the ON build is faster, for the times it is slower;\n spread: (max-min)/median over the runs of one build)\n"
  for (q = 1; q <= 3; q++) {
    noise = S[q, 1] > S[q, 2] ? S[q, 1] : S[q, 2]
    d = R[q] - 1; if (d < 0) d = -d
    printf "%-26s ON/OFF = %.3f (%+.1f %%), run-to-run spread up to %.1f %%: %s\n", N[q], R[q], 100 * (R[q] - 1), 100 * noise,
      reps < 3 ? "(R < 3: no noise estimate)" : (d <= noise ? "within noise" : "LARGER than the noise")
  }
  printf "load average (1 min) during the runs: %.2f..%.2f\n", mn(l, 2 * reps), mx(l, 2 * reps)
  printf "records (/run/records, %d rows): %s\n", nrec, same ? "identical in every run of both builds" : "DIFFER (see above)"
}' "$results"
[ "$same" = 1 ]
