#!/usr/bin/env bash
# regenerate.sh - redraw the reference figures of docs/figures/ with `propcond plot`
# from fresh stores of the reference scenes and the tiny configs (about a minute on
# 2 cores). Usage: docs/figures/regenerate.sh [BUILD_DIR]   (default: build)
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
P=$(cd "${1:-$src/build}" && pwd)/propcond
out="$src/docs/figures"
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
cd "$w"
C="$src/configs"
"$P" dem "$C/reference-unbreakable.yaml" -o u.h5 -q
"$P" dem "$C/reference-breakable.yaml" -o b.h5 -q
"$P" grid "$C/tiny-grid.yaml" -o g.h5 -j 2 -q
"$P" study "$C/tiny-study.yaml" -o s -j 2 -q >/dev/null
"$P" rank "$C/forge-rank.yaml" -o r.h5 -q >/dev/null
"$P" table "$C/forge-table.yaml" -o t.h5 -q >/dev/null
"$P" single-particle "$C/single-particle.yaml" -o sp.h5 -q >/dev/null
find "$out" -maxdepth 1 \( -name "*.png" ! -name dem_snapshot.png -o -name "*.gp" -o -name "*.dat" \) -delete
"$P" plot u.h5 b.h5 -o "$out"
"$P" plot g.h5 -o "$out"
"$P" plot s/surrogate.h5 s/grid.h5 -o "$out/study"
"$P" plot r.h5 -o "$out"
"$P" plot t.h5 -o "$out"
"$P" plot sp.h5 -o "$out"
"$P" plot --work-precision "$src/docs/performance.md" -o "$out"
# the study's grid is the tiny grid again: keep only its surrogate figures
mv "$out"/study/surrogate_* "$out"/ && rm -rf "$out/study"
if "$P" --help | grep -q "^  fidelity"; then
  "$P" fidelity "$C/tiny-fidelity.yaml" -o fid.h5 -q >/dev/null && "$P" plot fid.h5 -o "$out"
fi
# the ParaView snapshot (tools/render_snapshot.py), when ParaView and Xvfb are installed
if command -v pvbatch >/dev/null && command -v xvfb-run >/dev/null; then
  for try in 1 2 3; do # xvfb-run -a sometimes loses the race for a display: retry
    xvfb-run -a pvbatch "$src/tools/render_snapshot.py" b.h5 -o "$out/dem_snapshot.png" 2>/dev/null |
      grep "^render_snapshot" && break
  done
fi
du -sh "$out"
