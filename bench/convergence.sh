#!/usr/bin/env bash
# convergence.sh PROPCOND [D_OVER_D] [SHAPES] [SEEDS] [SIGMA0_MPA] [OUTDIR] - issue 15's
# convergence study against cell size: the grid's scene (configs/forge-grid-base.yaml:
# servo loading to 35 MPa, H = 3 d, walls 10 GPa, fragments to 0.6 d) at the issue's
# product (d 0.51 mm, Weibull m 3.5, sigma0 SIGMA0_MPA at 0.5 mm, default 80), for each
# cell size D/d in D_OVER_D (default "8 14 20"), cell shape in SHAPES ("cylinder
# periodic"; the periodic cell has the cylinder's area, width sqrt(pi) D/2) and pack
# seed in SEEDS ("1 2 3"). Prints K/K0, particles and broken at 10/20/30/35 MPa per run
# and mean +- sample sd per shape and size (build/bench/strength_readings reads the
# stores with pc_curve_at, the one definition of K/K0 at a stress), then the CPU
# seconds per run. Runs already in OUTDIR are reused. Run it under nice.
set -eu
exe=${1:?usage: convergence.sh PROPCOND [D_OVER_D] [SHAPES] [SEEDS] [SIGMA0_MPA] [OUTDIR]}
sizes=${2:-8 14 20}
shapes=${3:-cylinder periodic}
seeds=${4:-1 2 3}
s0=${5:-80}
out=${6:-$(mktemp -d)}
mkdir -p "$out"
root=$(cd "$(dirname "$0")/.." && pwd)
reader=${STRENGTH_READER:-$(dirname "$exe")/bench/strength_readings}
d=0.51
args=()
times=()
for n in $sizes; do
  D=$(awk -v n="$n" -v d="$d" 'BEGIN { printf "%.6g", n * d }')
  for shape in $shapes; do
    for s in $seeds; do
      f="$out/$shape-${n}d-s$s-sigma$s0.h5"
      if [ ! -e "$f" ]; then
        t0=$(date +%s.%N)
        # (a store is written as FILE.partial and renamed when complete: an
        # interrupted run leaves no FILE, and is rerun next time)
        "$exe" dem "$root/configs/forge-grid-base.yaml" -o "$f" -q \
          --set "particles.diameter=$d mm" --set "cell.diameter=$D mm" --set "cell.height=1.53 mm" \
          --set "breakage.min_diameter=0.306 mm" --set "breakage.sigma0=$s0 MPa" --set breakage.weibull_m=3.5 \
          --set "cell.shape=$shape" --set seed="$s" >/dev/null || { echo "run $f failed (exit $?)" >&2; continue; }
        t1=$(date +%s.%N)
        times+=("$shape ${n}d seed $s: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s wall")
      fi
      args+=("$shape-${n}d=$f")
    done
  done
done
"$reader" "10,20,30,35" "${args[@]}"
for t in ${times[@]+"${times[@]}"}; do echo "time: $t"; done
