#!/usr/bin/env bash
# The performance issue's scaling benchmark (docs/performance.md): `sph bench` on the
# lattice dam breaks at each size, one process per size so that each memory figure
# starts from a clean heap. Prints markdown table rows and writes them, with a CSV for
# scripts/plot_scaling.py, to $OUT (default /tmp/sph_scaling).
#   scripts/bench_scaling.sh            # 2D: 5k, 20k, 100k, 1M; 3D: 100k, 1M; 1 and 2 threads
#   SIZES_2D="100000" SIZES_3D="" scripts/bench_scaling.sh
set -euo pipefail
cd "$(dirname "$0")/.."
SPH=${SPH:-build/apps/sph/sph}
OUT=${OUT:-/tmp/sph_scaling}
THREADS=${THREADS:-1,2}
SIZES_2D=${SIZES_2D:-5000 20000 100000 1000000}
SIZES_3D=${SIZES_3D:-100000 1000000}
mkdir -p "$OUT"
# Steps timed: about 5-50 M particle-steps per run, so that the small sizes run long
# enough to time and the large ones finish.
steps_for() { local n=$1; local s=$((20000000 / n)); ((s < 20)) && s=20; ((s > 2000)) && s=2000; echo $s; }
rows="$OUT/rows.md"
: >"$rows"
run() {
  local scene=$1 n=$2
  "$SPH" bench "$scene" -n "$n" -t "$THREADS" --warmup 10 --steps "$(steps_for "$n")" | tail -n +3 | tee -a "$rows"
}
echo "| scene | particles | threads | steps | wall s | particle-steps/s | neighbours | rhs | derive | other | list builds | bytes/particle |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in $SIZES_2D; do run configs/bench_lattice_2d.yaml "$n"; done
for n in $SIZES_3D; do run configs/bench_lattice_3d.yaml "$n"; done
# CSV: scene, particles, threads, particle-steps per second (M), bytes per particle.
sed -E 's/^\| *//; s/ *\| */,/g; s/,$//' "$rows" | awk -F, '{gsub(/ M/, "", $6); print $1 "," $2 "," $3 "," $6 "," $12}' >"$OUT/scaling.csv"
echo "rows and CSV in $OUT/"
