#!/usr/bin/env bash
# The red-team cases (docs/reliability.md, "Red-team cases"): one file per case in this
# folder, NN_name.case, each a bash fragment that sets
#   path=    the input path it attacks (scene file, --set, sweep file, point file, ...)
#   case=    what a hostile or careless user does
#   before=  what the command did before the fix (history, for the table)
#   code=    the exit code expected now
#   text=    a text the output (stdout + stderr) must hold now ('' for none)
# and defines attack(), which runs "$sph" (from $work, a fresh folder of its own, with
# $src the source tree) and leaves what it printed to the runner, and optionally
# verify(), run afterwards, which fails (non-zero) when something was lost or left wrong.
# Usage: run.sh SPH_BINARY SOURCE_DIR WORK_DIR [CASE...]
# --table prints the docs table from the cases instead: run.sh --table SOURCE_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ "${1:-}" = "--table" ]; then
  echo "| # | input path | case | before | after | exit |"
  echo "|---|---|---|---|---|---|"
  for f in "$here"/*.case; do
    (
      path='' case='' before='' after='' code=''
      # shellcheck disable=SC1090
      source "$f"
      n=$(basename "$f" .case)
      printf '| %s | %s | %s | %s | %s | %s |\n' "${n%%_*}" "$path" "$case" "$before" "$after" "$code"
    )
  done
  exit 0
fi
sph=$(realpath "$1") src=$(realpath "$2") root=$(realpath -m "$3")
shift 3
rm -rf "$root" && mkdir -p "$root"
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=("$here"/*.case)
failed=0 passed=0
for f in "${cases[@]}"; do
  [ -f "$f" ] || f=$here/$f
  n=$(basename "$f" .case)
  (
    path='' case='' before='' after='' code='' text=''
    verify() { return 0; }
    # shellcheck disable=SC1090
    source "$f"
    work=$root/$n
    mkdir -p "$work" && cd "$work" || exit 1
    export sph src work
    out=$(attack 2>&1)
    rc=$?
    if [ "$rc" != "$code" ]; then
      printf '%s\n' "$out" | tail -8
      echo "FAIL $n: exited $rc, not $code"
      exit 1
    fi
    if [[ "$out" != *"$text"* ]]; then
      printf '%s\n' "$out" | tail -8
      echo "FAIL $n: the output does not say '$text'"
      exit 1
    fi
    if ! vout=$(verify 2>&1); then
      printf '%s\n' "$vout" | tail -8
      echo "FAIL $n: verify"
      exit 1
    fi
    echo "ok ($rc) $n"
  )
  if [ $? -eq 0 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
done
echo "redteam: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
