#!/usr/bin/env bash
# Builds and runs the whole test suite with ctest, in the release and the asan presets.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
motif_install_packages
jobs=$(nproc)
for preset in release asan; do
  echo "== $preset =="
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs"
  ctest --preset "$preset" -j"$jobs"
done
