#!/usr/bin/env bash
# The README's first command: install what is missing, build, run the default dam
# break (configs/dambreak_box.yaml) and say where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh --target sph
out=results/dambreak_box
build/apps/sph/sph run configs/dambreak_box.yaml -o "$out"
cat <<TXT

Open the flow in ParaView: File > Open > $out/particles.pvd, Apply, colour by
"pressure" or "velocity" (2D runs lie in the x-z plane: use the -Y view), press Play.
Time series (front, energies, mean pressures): $out/series.csv
Run summary ($out/summary.json):
TXT
cat "$out/summary.json"
