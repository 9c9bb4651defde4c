#!/usr/bin/env bash
# The README's second command: install what is missing, build, run every test (ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure "$@"
