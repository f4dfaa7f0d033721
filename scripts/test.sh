#!/usr/bin/env bash
# Builds and runs the whole test suite with ctest, in the release and the asan presets.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
motif_install_packages
motif_vendor_three
jobs=$(nproc)
# House style first: clang-format (the repository's .clang-format) must leave every source as it is.
echo "== clang-format =="
git ls-files '*.hpp' '*.cpp' | xargs clang-format --dry-run --Werror
echo "clang-format: $(git ls-files '*.hpp' '*.cpp' | wc -l) files clean"
for preset in release asan; do
  echo "== $preset =="
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs"
  ctest --preset "$preset" -j"$jobs"
done
