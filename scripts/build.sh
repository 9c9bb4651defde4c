#!/usr/bin/env bash
# Configures and builds (Release, OpenMP) into build/. Arguments are passed to
# `cmake --build`, e.g. `scripts/build.sh --target sph` builds only the command.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" "$@"
