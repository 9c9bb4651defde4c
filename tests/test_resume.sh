#!/usr/bin/env bash
# A run killed with SIGKILL at a random moment and resumed with `sph run --resume` ends
# with results bitwise identical to an uninterrupted run: every frame (positions,
# velocities, densities, pressures), series.csv with its probe and force columns, the
# .pvd index and particles_out.csv. What the killed run left behind is readable: series.csv
# ends with a whole line, every frame is a whole file. Then SIGTERM: the run writes a
# checkpoint, stops with exit code 5 and resumes to completion.
# Usage: test_resume.sh SPH_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
sph=$1 src=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
scene=$src/configs/dambreak_box.yaml
sets=(--set end_time=0.5 output.interval=0.05 output.checkpoint_interval=0.03 output.series_interval=0.002
  "measurements.probes=[{name: right_wall, position: [3.95, 0.1]}]"
  "measurements.forces=[{name: right, min: [3.98, 0.0], max: [4.1, 4.1]}]")

echo "== the uninterrupted run"
"$sph" run "$scene" -o "$work/whole" -q "${sets[@]}" >/dev/null 2>&1 || fail "the uninterrupted run failed"

echo "== the same run, killed with SIGKILL at a random moment after its first checkpoint"
"$sph" run "$scene" -o "$work/killed" -q "${sets[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  compgen -G "$work/killed/checkpoints/*.ckpt" >/dev/null && break
  sleep 0.05
done
compgen -G "$work/killed/checkpoints/*.ckpt" >/dev/null || fail "no checkpoint was written"
delay=$(( RANDOM % 1500 ))
sleep "$(printf '0.%03d' "$delay")"
kill -9 "$pid" 2>/dev/null || fail "the run ended before it could be killed: make it longer"
wait "$pid" 2>/dev/null || true
rows=$(grep -c '^[0-9]' "$work/killed/series.csv" || true)
echo "killed ${delay} ms after the first checkpoint, with $rows rows of series.csv and $(ls "$work/killed/checkpoints" | wc -l) checkpoint(s)"
[ -f "$work/killed/summary.json" ] && fail "the killed run had finished already"
# What a kill leaves is whole: the series ends with a newline, each frame with its closing tag.
[ "$(tail -c 1 "$work/killed/series.csv" | od -An -c | tr -d ' ')" = '\n' ] || fail "series.csv ends mid-line"
for f in "$work"/killed/frames/*.vtu; do
  tail -c 12 "$f" | grep -q '</VTKFile>' || fail "$f is not a whole frame"
done

echo "== resumed"
"$sph" run --resume "$work/killed" -q >"$work/resume.log" 2>&1 || { cat "$work/resume.log"; fail "the resumed run failed"; }
grep -q "resuming from" "$work/killed/run.log" || fail "run.log does not say where it resumed from"
n=0
for f in $(cd "$work/whole" && ls frames/*.vtu series.csv particles.pvd particles_out.csv 2>/dev/null); do
  cmp -s "$work/whole/$f" "$work/killed/$f" || fail "$f differs between the uninterrupted and the resumed run"
  n=$((n + 1))
done
[ "$(ls "$work/whole/frames" | wc -l)" = "$(ls "$work/killed/frames" | wc -l)" ] || fail "the frame counts differ"
head -2 "$work/whole/series.csv" | tail -1 | grep -q "p_right_wall,F_right_x,F_right_z" ||
  fail "series.csv lacks the probe and force columns"
echo "$n files bitwise identical"

echo "== a damaged newest checkpoint: the older one is used"
ckpts=("$work"/killed/checkpoints/*.ckpt)
[ "${#ckpts[@]}" = 2 ] || fail "not the last two checkpoints kept: ${#ckpts[@]}"
cp -r "$work/killed" "$work/damaged"
rm "$work/damaged/summary.json"  # as if killed again just before the end (a completed run has nothing to resume)
newest=$(ls "$work"/damaged/checkpoints/*.ckpt | sort | tail -1)
printf 'X' | dd of="$newest" bs=1 seek=100 conv=notrunc status=none
"$sph" run --resume "$work/damaged" -q >"$work/damaged.log" 2>&1 || { cat "$work/damaged.log"; fail "no fallback"; }
grep -q "fails its checksum" "$work/damaged.log" || fail "the damaged checkpoint was not reported"
cmp -s "$work/whole/series.csv" "$work/damaged/series.csv" || fail "series.csv differs after the fallback"

echo "== SIGTERM: a checkpoint, exit code 5, then resumed to the end"
"$sph" run "$scene" -o "$work/term" -q "${sets[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ "$(grep -c '^[0-9]' "$work/term/series.csv" 2>/dev/null || echo 0)" -gt 20 ] && break
  sleep 0.05
done
kill -TERM "$pid"
code=0
wait "$pid" || code=$?
[ "$code" = 5 ] || fail "SIGTERM gave exit code $code, not 5"
grep -q '"status": "interrupted"' "$work/term/summary.json" || fail "the summary does not say interrupted"
"$sph" run --resume "$work/term" -q >/dev/null 2>&1 || fail "the run stopped by SIGTERM did not resume"
grep -q '"status": "completed"' "$work/term/summary.json" || fail "the resumed run did not complete"
[ "$(wc -l <"$work/whole/series.csv")" = "$(wc -l <"$work/term/series.csv")" ] || fail "series.csv row counts differ"
echo "PASS"
