#!/bin/sh
# strength_readings.sh PROPCOND [SEEDS] [OUTDIR] - the reference breakable
# scene (configs/reference-breakable.yaml) under both strength readings,
# deterministic sigma_s(d) and per-particle Weibull draws
# (breakage.strength=weibull, McDowell-de Bono), for each pack seed in SEEDS
# (default "1 2 3"), then K/K0, particles, broken and the first break's strain
# at 10/20/30/35 MPa per run and as mean +- sample sd per reading
# (build/bench/strength_readings reads the stores with pc_curve_at; the
# table in docs/breakage.md, "The two strength readings"). Each run takes
# about a minute; run it under nice.
set -eu
exe=${1:?usage: strength_readings.sh PROPCOND [SEEDS] [OUTDIR]}
seeds=${2:-1 2 3}
out=${3:-$(mktemp -d)}
mkdir -p "$out"
root=$(cd "$(dirname "$0")/.." && pwd)
reader=${STRENGTH_READER:-$(dirname "$exe")/bench/strength_readings}
args=
for s in $seeds; do
  for r in deterministic weibull; do
    f="$out/$r-s$s.h5"
    [ -e "$f" ] || "$exe" dem "$root/configs/reference-breakable.yaml" -o "$f" -q \
      --set seed="$s" --set breakage.strength=$r >/dev/null
    args="$args $r=$f"
  done
done
# shellcheck disable=SC2086 # one LABEL=FILE word per run
"$reader" "10,20,30,35" $args
