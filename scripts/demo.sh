#!/usr/bin/env bash
# Builds the release preset, runs the main examples and writes their tables and figures
# under out/. Extra arguments go to motif_stomp_2d (e.g. --runs 20 for a quick look).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
motif_install_packages
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target motif_stomp_2d motif_quickstart motif_wam_model motif_littledog_model motif_wam_shelf motif_pi2_tasks
mkdir -p out
./build/release/examples/motif_quickstart
./build/release/examples/motif_wam_model --out out
"$(motif_python)" examples/plot_wam_model.py out
./build/release/examples/motif_littledog_model --out out
"$(motif_python)" examples/plot_littledog_model.py out
./build/release/examples/motif_stomp_2d --out out "$@" | tee out/stomp_2d.txt
"$(motif_python)" examples/plot_stomp_2d.py out
# The same experiments with the acceleration-based R of the original code (docs/stomp.md).
mkdir -p out/acceleration
./build/release/examples/motif_stomp_2d --out out/acceleration --smoothness acceleration "$@" \
  | tee out/acceleration/stomp_2d.txt
"$(motif_python)" examples/plot_stomp_2d.py out/acceleration
# The shelf experiment (Table 3.3, Fig 3.10), on one thread and then on two (same results).
./build/release/examples/motif_wam_shelf --out out | tee out/wam_shelf.txt
"$(motif_python)" examples/plot_wam_shelf.py out
mkdir -p out/two_threads
./build/release/examples/motif_wam_shelf --out out/two_threads --threads 2 | tee out/two_threads/wam_shelf.txt
# PI2 learning force control in MuJoCo: door and pen (Figs 3.14-3.17), 10 stochastic-pen runs
# per variant (about 10 minutes on 2 threads).
./build/release/examples/motif_pi2_tasks --out out --threads "$(nproc)" --runs 10 | tee out/pi2_tasks.txt
"$(motif_python)" examples/plot_pi2_tasks.py out
echo "Figures: out/fig3_3.png ... out/fig3_6.png (and under out/acceleration/), out/wam_shelf*.png, out/pi2_*.png"
