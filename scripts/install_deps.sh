#!/usr/bin/env bash
# Installs, with apt-get, whatever of the build's Debian 12 packages is missing.
# Safe to run again: installed packages are left alone.
set -euo pipefail
# clang, libomp-dev and libclang-rt-dev: the scene-loader fuzz target (libFuzzer) of
# scripts/check_code.sh.
packages=(g++ cmake make git libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev doctest-dev
          python3-numpy python3-matplotlib clang libomp-dev libclang-rt-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "[sph] build dependencies: all installed"
  exit 0
fi
echo "[sph] installing: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "[sph] need root (or sudo) to apt-get install: ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
