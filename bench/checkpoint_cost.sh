#!/usr/bin/env bash
# checkpoint_cost.sh - what `propcond dem --checkpoint-every N` costs a run (docs/reliability.md):
# runs one dem scene (default configs/reference-unbreakable.yaml) without checkpoints and with
# checkpoints every N1 and N2 steps (preparation and loading), alternating, R times each, and prints per variant
# the median and min..max wall and CPU time and the number of checkpoints; then the cost of one
# checkpoint, (median wall with N2 - median wall without) / checkpoints, next to the run-to-run
# spread it is to be read against, and the size of one checkpoint file (a run killed by the
# test hook right after its 2nd checkpoint). Every run's records must be identical (checkpoints
# must not change a run).
#
# Usage: bench/checkpoint_cost.sh [-r R] [--every "N1 N2"] [CONFIG]
#   -r R       repetitions per variant (default 5)
#   --every    the two intervals in steps (default "5000 500")
# Environment: PROPCOND (the executable, default build/propcond).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
P=${PROPCOND:-$root/build/propcond}
reps=5
every="5000 500"
cfg=$root/configs/reference-unbreakable.yaml
while [ $# -gt 0 ]; do
  case "$1" in
    -r) reps=${2:?-r needs a count}; shift ;;
    --every) every=${2:?--every needs two intervals}; shift ;;
    -h | --help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "checkpoint_cost.sh: unknown option $1" >&2; exit 2 ;;
    *) cfg=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") ;;
  esac
  shift
done
[[ "$reps" =~ ^[1-9][0-9]*$ ]] || { echo "checkpoint_cost.sh: -r wants a positive count, got '$reps'" >&2; exit 2; }
read -r n1 n2 <<<"$every"
[[ "${n1:-}" =~ ^[1-9][0-9]*$ && "${n2:-}" =~ ^[1-9][0-9]*$ ]] ||
  { echo "checkpoint_cost.sh: --every wants two positive step counts, got '$every'" >&2; exit 2; }
[ -x "$P" ] || { echo "checkpoint_cost.sh: no executable $P (build first, or set PROPCOND)" >&2; exit 2; }
"$P" check -q "$cfg" >/dev/null

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
results=$tmp/results # variant rep wall cpu checkpoints
: >"$results"
echo "== $reps x 3 runs of $(basename "$cfg"): no checkpoints, every $n1, every $n2 steps;" \
  "$(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at start"
for i in $(seq 1 "$reps"); do
  for v in 0 "$n1" "$n2"; do
    out=$tmp/$v-$i
    args=()
    [ "$v" != 0 ] && args=(--checkpoint-every "$v")
    /usr/bin/time -f '%e %U %S' -o "$out.time" "$P" dem "$cfg" -o "$out.h5" "${args[@]}" >"$out.log" 2>"$out.err" || {
      echo "checkpoint_cost.sh: run every=$v #$i failed: $(tail -3 "$out.err")" >&2
      exit 1
    }
    read -r wall u s <"$out.time"
    cpu=$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')
    nck=$(sed -n 's/^dem: \([0-9]*\) checkpoints written.*/\1/p' "$out.log")
    echo "$v $i $wall $cpu ${nck:-0}" >>"$results"
    printf '  run %2d  every %-6s wall %6.2f s  cpu %6.2f s  checkpoints %s\n' "$i" "$v" "$wall" "$cpu" "${nck:-0}"
    "$P" export "$out.h5" --csv - >"$out.csv" 2>/dev/null
  done
done
# the size of one checkpoint: a run killed right after its 2nd (the test hook of propcond dem)
(set +e; PROPCOND_TEST_KILL_AFTER_CHECKPOINT=2 "$P" dem "$cfg" -o "$tmp/size.h5" --checkpoint-every "$n2" -q \
  >/dev/null 2>&1; true) 2>/dev/null
size=$(stat -c %s "$tmp/size.h5.ckpt" 2>/dev/null || echo 0)

same=1
for f in "$tmp"/*-*.csv; do
  cmp -s "$tmp/0-1.csv" "$f" || { same=0; echo "  records differ: $(basename "$f" .csv) vs 0-1"; }
done
awk -v reps="$reps" -v n1="$n1" -v n2="$n2" -v size="$size" -v same="$same" '
function sort(a, n,   i, j, t) { for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t } }
function med(a, n,   b, i) { for (i = 1; i <= n; i++) b[i] = a[i]; sort(b, n); return n % 2 ? b[(n + 1) / 2] : (b[n / 2] + b[n / 2 + 1]) / 2 }
function mn(a, n,   i, m) { m = a[1]; for (i = 2; i <= n; i++) if (a[i] < m) m = a[i]; return m }
function mx(a, n,   i, m) { m = a[1]; for (i = 2; i <= n; i++) if (a[i] > m) m = a[i]; return m }
{ k = $1; n[k]++; w[k, n[k]] = $3; c[k, n[k]] = $4; ck[k] = $5 }
END {
  printf "\n%-14s | %-26s | %-26s | %s\n", "checkpoints", "wall s median [min..max]", "CPU s median [min..max]", "checkpoints per run"
  printf "%s\n", "---------------+----------------------------+----------------------------+--------------------"
  split("0 " n1 " " n2, V, " ")
  for (q = 1; q <= 3; q++) {
    k = V[q]
    for (i = 1; i <= reps; i++) { x[i] = w[k, i]; y[i] = c[k, i] }
    W[q] = med(x, reps); WL[q] = mn(x, reps); WH[q] = mx(x, reps); C[q] = med(y, reps)
    printf "%-14s | %6.2f [%6.2f..%6.2f]     | %6.2f [%6.2f..%6.2f]     | %d\n", k == 0 ? "none" : "every " k, W[q], WL[q], WH[q], C[q], mn(y, reps), mx(y, reps), ck[k]
  }
  noise = (WH[1] - WL[1]) / W[1]
  if (ck[n2] > 0)
    printf "one checkpoint: %+.1f ms of wall time ((%.2f - %.2f) s / %d), %.0f KiB; run-to-run spread without checkpoints %.1f %%\n",
      1000 * (W[3] - W[1]) / ck[n2], W[3], W[1], ck[n2], size / 1024, 100 * noise
  printf "records: %s\n", same ? "identical in every run of every variant" : "DIFFER (see above)"
}' "$results"
[ "$same" = 1 ]
