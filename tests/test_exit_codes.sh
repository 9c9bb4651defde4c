#!/usr/bin/env bash
# The `sph` command's exit codes, as a script or a sweep sees them (docs/reliability.md):
# 0 completed, 1 command-line misuse, 2 a scene that cannot be run (nothing is run and no
# output folder is made), 3 a run that failed, 4 output that cannot be written,
# 5 stopped by a signal (tests/test_resume.sh). Each message names the file, line and key.
# Usage: test_exit_codes.sh SPH_BINARY SOURCE_DIR WORK_DIR
set -uo pipefail
sph=$1 src=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
box=$src/configs/dambreak_box.yaml
still=$src/configs/still_tank.yaml

# expect CODE TEXT -- COMMAND...: runs it, checks the exit code and that stderr+stdout hold TEXT.
expect() {
  local code=$1 text=$2
  shift 3
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  [ "$rc" = "$code" ] || { echo "$out" | tail -5; fail "'$*' exited $rc, not $code"; }
  [[ "$out" == *"$text"* ]] || { echo "$out" | tail -5; fail "'$*' does not say '$text'"; }
  echo "ok ($rc): $*"
}

echo "== 2: scene errors, each located, and no output folder made"
printf 'schema_version: 1\nname: bad\ndx: [0.1\n' >"$work/malformed.yaml"
expect 2 "malformed.yaml:4" -- "$sph" run "$work/malformed.yaml" -o "$work/out_malformed"
sed 's/^h_over_dx:/h_over_dxx:/' "$box" >"$work/typo.yaml"
expect 2 "did you mean 'h_over_dx'" -- "$sph" run "$work/typo.yaml" -o "$work/out_typo"
sed 's/^dx: .*/dx: -0.03/' "$box" >"$work/negative_dx.yaml"
line=$(grep -n '^dx:' "$box" | cut -d: -f1)
expect 2 "negative_dx.yaml:$line:5: dx: value -0.03 is out of range; allowed: (0, inf) m" -- \
  "$sph" run "$work/negative_dx.yaml" -o "$work/out_dx"
expect 2 "--set dx: dx: value -0.03 is out of range" -- "$sph" run "$box" -o "$work/out_dx" --set dx=-0.03
expect 2 "h_over_dx" -- "$sph" run "$box" -o "$work/out_h" --set physics.kernel=cubic_spline h_over_dx=2
expect 2 "wholly outside the tank" -- "$sph" run "$box" -o "$work/out_block" \
  --set "geometry.fluid_blocks=[{min: [5.0, 0.1], max: [6.0, 1.0]}]"
expect 2 "does not hold the tank's walls" -- "$sph" run "$box" -o "$work/out_domain" \
  --set "domain={min: [0.5, 0.0], max: [4.1, 6.0]}"
expect 2 "cannot open the scene file" -- "$sph" run "$work/no_such.yaml" -o "$work/out_missing"
for d in out_malformed out_typo out_dx out_h out_block out_domain out_missing; do
  [ -e "$work/$d" ] && fail "a scene error left the output folder $d"
done

echo "== 1: command-line misuse"
expect 1 "scene file or --resume" -- "$sph" run
expect 1 "no --set" -- "$sph" run --resume "$work" --set dx=0.1

echo "== 2: --resume from a folder with no checkpoint"
expect 2 "" -- "$sph" run --resume "$work/none"
mkdir -p "$work/empty_run" && cp "$still" "$work/empty_run/scene.resolved.yaml"
expect 2 "no checkpoint" -- "$sph" run --resume "$work/empty_run" -q

echo "== 4: an output folder that cannot be made"
touch "$work/a_file"
expect 4 "cannot create the output folder" -- "$sph" run "$still" -o "$work/a_file/results" -q --set end_time=0.01

echo "== 3: a run that blows up keeps what it wrote and says why"
expect 3 "density_bound" -- "$sph" run "$still" -o "$work/blowup" -q --set "time_step={type: fixed, dt: 0.005}"
grep -q '"failure_cause": "density_bound"' "$work/blowup/summary.json" || fail "summary.json lacks the cause"
[ -f "$work/blowup/failed_state.vtu" ] && [ -f "$work/blowup/frames/frame_00000.vtu" ] || fail "frames lost"

echo "== 0: a run that completes; there is then nothing to resume (2)"
expect 0 "Results in" -- "$sph" run "$still" -o "$work/ok" -q --set end_time=0.01
expect 2 "nothing to resume" -- "$sph" run --resume "$work/ok" -q
echo PASS
