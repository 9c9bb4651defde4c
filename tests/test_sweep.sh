#!/usr/bin/env bash
# `sph sweep` (docs/sweeps.md): a small sweep on Koshizuka & Oka's collapse at L/25 runs
# its four combinations two at a time and tabulates them with their front errors against
# the data; interrupted with SIGINT, or its process killed with SIGKILL, and started
# again, it reruns only the runs that did not finish (finished ones keep their files
# untouched, stopped ones resume from their checkpoints) and ends with the same table as
# an uninterrupted sweep; a wrong expectation fails --check with exit 6; a bad sweep file
# is refused with exit 2, naming the file, line, key and what is allowed.
# Usage: test_sweep.sh SPH_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
sph=$1 src=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"

# Koshizuka & Oka at L/25 (apps/validate/cases.py column_sets): L = 0.146 m, dx = L/25.
cat >"$work/small.yaml" <<EOF
sweep_version: 1
name: small
base: $src/configs/koshizuka_oka.yaml
set: [dx=0.00584, "geometry.tank.min=[-0.00292, -0.00292]", "geometry.tank.max=[0.58692, 0.4]",
      "geometry.fluid_blocks[0].min=[0.00292, 0.00292]", "geometry.fluid_blocks[0].max=[0.14308, 0.28908]",
      end_time=END, output.frames=false, output.checkpoint_interval=0.02]
axes:
  physics.viscosity.alpha: [0.02, 0.1]
  time_step.cfl: [0.1, 0.2]
metrics:
  front: {data: $src/configs/reference/koshizuka_oka_1996_front.csv, time_scale: 11.5925, length: 0.146}
EOF
sed 's/END/0.3/' "$work/small.yaml" >"$work/short.yaml"
sed 's/END/0.6/' "$work/small.yaml" >"$work/long.yaml"
rows() { grep -c '^small-' "$1/sweep.csv" || true; }
# sph_exits CODE OUT ARGS...: `sph ARGS` with its output in OUT must exit CODE.
sph_exits() {
  local want=$1 out=$2 code=0
  shift 2
  "$sph" "$@" >"$out" 2>&1 || code=$?
  [ "$code" = "$want" ] || fail "sph $* exits $code, not $want: $(tail -3 "$out")"
}
# Columns: 1 name, 5 outcome, 12 front_error_pct, 13 front_points.
# Two tables agree: the same runs with the same outcomes, front errors within 0.5% of each
# other (a run stopped by a signal resumes from a checkpoint taken mid-step, which matches
# the uninterrupted run to rounding, not to the bit: docs/reliability.md).
same_table() {
  join -t, <(cut -d, -f1,5,12 "$1/sweep.csv" | sort) <(cut -d, -f1,5,12 "$2/sweep.csv" | sort) |
    awk -F, -v n="$(rows "$1")" '{ k++ } $2 != $4 || ($3 - $5) ^ 2 > (0.005 * $3) ^ 2 { print "differs: " $0; bad = 1 }
      END { exit bad || k != n + 1 }'
}

echo "== four runs, two at a time"
"$sph" sweep "$work/short.yaml" -j 2 -o "$work/whole" --no-charts >"$work/whole.out" 2>&1 || {
  cat "$work/whole.out"
  fail "the sweep failed"
}
[ "$(rows "$work/whole")" = 4 ] || fail "expected 4 rows in sweep.csv"
grep -q ',completed,' "$work/whole/sweep.csv" || fail "no completed run"
# Every run has a front error over the data points it reached (T up to 3.5 at 0.3 s).
awk -F, 'NR > 1 && ($12 == "" || $13 < 3) { bad = 1 } END { exit bad }' "$work/whole/sweep.csv" ||
  fail "a run without a front error: $(cat "$work/whole/sweep.csv")"
cat "$work/whole/sweep.csv"

echo "== interrupted with SIGINT after its first finished run, then started again"
"$sph" sweep "$work/long.yaml" -j 2 -o "$work/int" --no-charts >"$work/int1.out" 2>&1 &
pid=$!
for _ in $(seq 1 1200); do
  [ -f "$work/int/sweep.csv" ] && [ "$(rows "$work/int")" -ge 1 ] && break
  sleep 0.05
done
[ "$(rows "$work/int")" -ge 1 ] || fail "no run finished"
kill -INT "$pid"
code=0
wait "$pid" || code=$?
[ "$code" = 5 ] || fail "an interrupted sweep exits 5, not $code: $(tail -3 "$work/int1.out")"
grep -q "unfinished" "$work/int1.out" || fail "no word of the unfinished runs"
finished=$(awk -F, 'NR > 1 && $5 == "completed" { print $1 }' "$work/int/sweep.csv")
declare -A stamp
for f in $finished; do stamp[$f]=$(stat -c %Y.%s "$work/int/runs/$f/summary.json"); done
echo "finished before the interrupt: $finished"
"$sph" sweep "$work/long.yaml" -j 2 -o "$work/int" --no-charts >"$work/int2.out" 2>&1 || fail "the restarted sweep failed"
grep -q "$(echo "$finished" | wc -w) finished before" "$work/int2.out" || fail "the restart did not keep the finished runs"
for f in $finished; do
  [ "${stamp[$f]}" = "$(stat -c %Y.%s "$work/int/runs/$f/summary.json")" ] || fail "$f was run again"
  [ "$(grep -c 'done:' "$work/int/logs/$f.log")" = 1 ] || fail "$f ran twice"
done
grep -l "resuming from" "$work"/int/logs/*.log >/dev/null || fail "no stopped run resumed from its checkpoint"
[ "$(rows "$work/int")" = 4 ] || fail "the restarted sweep's table lacks runs"

echo "== the sweep process killed with SIGKILL: its runs stop (checkpointed), the restart resumes them"
"$sph" sweep "$work/long.yaml" -j 2 -o "$work/kill" --no-charts >"$work/kill1.out" 2>&1 &
pid=$!
for _ in $(seq 1 1200); do
  compgen -G "$work/kill/runs/*/checkpoints/*.ckpt" >/dev/null && break
  sleep 0.05
done
sleep 0.5
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
sleep 2 # the runs see their parent die (SIGTERM), write a checkpoint and exit
pgrep -f "run $src/configs/koshizuka_oka.yaml -o $work/kill" >/dev/null && fail "a run outlived the killed sweep"
"$sph" sweep "$work/long.yaml" -j 2 -o "$work/kill" --no-charts >"$work/kill2.out" 2>&1 || fail "the restarted sweep failed"
[ "$(rows "$work/kill")" = 4 ] || fail "the restarted sweep's table lacks runs"
grep -l "resuming from" "$work"/kill/logs/*.log >/dev/null || fail "no run of the killed sweep resumed from its checkpoint"

echo "== the same results, interrupted or not (times aside)"
"$sph" sweep "$work/long.yaml" -j 2 -o "$work/ref" --no-charts >/dev/null 2>&1 || fail "the uninterrupted sweep failed"
same_table "$work/ref" "$work/int" || fail "the interrupted sweep's table differs"
same_table "$work/ref" "$work/kill" || fail "the killed sweep's table differs"

echo "== a missed expectation fails --check with exit 6"
sed 's/^metrics:/expect: failed\nmetrics:/' "$work/short.yaml" >"$work/wrong.yaml"
sph_exits 6 "$work/wrong.out" sweep "$work/wrong.yaml" -o "$work/whole" --check --no-charts
grep -q "expected failed, got completed" "$work/wrong.out" || fail "no word of what was expected"
grep -q "4 finished before" "$work/wrong.out" || fail "the check reran finished runs"

echo "== a bad sweep file: exit 2, naming the file, line, key and what is allowed"
sed 's/^axes:/axis:/' "$work/short.yaml" >"$work/bad.yaml"
sph_exits 2 "$work/bad.out" sweep "$work/bad.yaml" -o "$work/bad"
grep -q "bad.yaml:7" "$work/bad.out" || fail "no file:line in: $(cat "$work/bad.out")"
grep -q "allowed: .*axes" "$work/bad.out" || fail "no allowed keys in: $(cat "$work/bad.out")"
[ -e "$work/bad" ] && fail "a refused sweep made its folder"

echo "== a sweep none of whose runs the scene checks accept: exit 2, with the reason"
sed 's/^axes:/axes:\n  physics.kernel: [wendlnd]/' "$work/short.yaml" >"$work/typo.yaml"
sph_exits 2 "$work/typo.out" sweep "$work/typo.yaml" -o "$work/typo"
grep -q "is invalid: .*wendlnd" "$work/typo.out" || fail "no reason in: $(cat "$work/typo.out")"
echo "all sweep checks passed"
