#!/usr/bin/env bash
# Builds and runs the benchmarks; Google Benchmark JSON goes to out/bench.json.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
motif_install_packages
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target motif_bench
mkdir -p out
./build/release/bench/motif_bench --benchmark_out=out/bench.json --benchmark_out_format=json \
  --benchmark_repetitions="${MOTIF_BENCH_REPETITIONS:-3}" --benchmark_report_aggregates_only=true "$@"
