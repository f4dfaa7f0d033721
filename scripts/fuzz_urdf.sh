#!/usr/bin/env bash
# Fuzzes motif::urdf::load under ASan+UBSan with mutated copies of the shipped URDFs (not part
# of CI). Usage: scripts/fuzz_urdf.sh [SECONDS (default 600)] [SEED]. Any crash, sanitizer
# report or exception other than std::invalid_argument fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
motif_install_packages
seconds=${1:-600}
seed=${2:-1}
out=build/fuzz
mkdir -p "$out"
g++ -std=c++20 -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer \
  -I include -I /usr/include/eigen3 tests/fuzz/fuzz_urdf.cpp -o "$out/fuzz_urdf" -lurdfdom_model
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 "$out/fuzz_urdf" "$seconds" "$seed" robots/urdf/*.urdf
