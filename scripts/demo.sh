#!/usr/bin/env bash
# Builds the release preset, runs every reproduction and writes its tables and figures under
# out/. By default each runs in a quick version (a few minutes in all on 2 cores); with
# --full they run the seed's protocols (100 runs per 2-D curve, 210 shelf trials per
# scenario on 1 and 2 threads, 10 stochastic pen runs per variant: about 25 minutes).
# Other arguments go to motif_stomp_2d (e.g. --runs 20).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
motif_install_packages
motif_vendor_three
full=0
args=()
for a in "$@"; do
  if [ "$a" = "--full" ]; then full=1; else args+=("$a"); fi
done
jobs=$(nproc)
cmake --preset release >/dev/null
targets="motif_stomp_2d motif_stomp_2d_reference motif_quickstart motif_wam_model motif_littledog_model motif_custom_robot motif_chomp_analytic
         motif_dynamic_dof motif_terrains motif_quadruped_plan"
# The examples that need an optional dependency (FCL, urdfdom, MuJoCo) exist only when it was found.
for t in motif_wam_shelf motif_urdf_robot motif_pi2_tasks motif_irl_fig4_3 motif_foothold_learning motif_littledog_terrains; do
  cmake --build --preset release --target help | grep -q " $t\$" && targets="$targets $t"
done
cmake --build --preset release -j"$jobs" --target $targets
bin=./build/release/examples
py=$(motif_python)
mkdir -p out
start=$(date +%s)

# The plug-in examples (docs/concepts.md).
$bin/motif_quickstart
$bin/motif_custom_robot
$bin/motif_chomp_analytic
$bin/motif_dynamic_dof
$bin/motif_urdf_robot

# Robot models (pictures).
$bin/motif_wam_model --out out && "$py" examples/plot_wam_model.py out
$bin/motif_littledog_model --out out && "$py" examples/plot_littledog_model.py out

# Figs 3.3-3.6: STOMP on the 2-D maps (quick: 10 runs per curve).
if [ $full = 1 ]; then stomp_runs=(); else stomp_runs=(--runs 10); fi
$bin/motif_stomp_2d --out out "${stomp_runs[@]}" "${args[@]}" | tee out/stomp_2d.txt
"$py" examples/plot_stomp_2d.py out
if [ $full = 1 ]; then  # the same with the acceleration-based R of the original code (docs/stomp.md)
  mkdir -p out/acceleration
  $bin/motif_stomp_2d --out out/acceleration --smoothness acceleration "${args[@]}" | tee out/acceleration/stomp_2d.txt
  "$py" examples/plot_stomp_2d.py out/acceleration
  # MAZE and MAZE-BOOL by an independent dense STOMP of the authors' code, beside motif's.
  $bin/motif_stomp_2d_reference --runs 100 | tee out/stomp_2d_reference.txt
fi

# Table 3.3 and Fig 3.10: the shelf (quick: 42 trials per scenario instead of 210).
if [ $full = 1 ]; then
  $bin/motif_wam_shelf --out out | tee out/wam_shelf.txt
  mkdir -p out/two_threads
  $bin/motif_wam_shelf --out out/two_threads --threads 2 | tee out/two_threads/wam_shelf.txt
else
  $bin/motif_wam_shelf --out out --repeats 1 --threads "$jobs" | tee out/wam_shelf.txt
fi
"$py" examples/plot_wam_shelf.py out

# Figs 3.14-3.17: PI2 learning force control in MuJoCo (quick: short runs).
if [ -x $bin/motif_pi2_tasks ]; then
  if [ $full = 1 ]; then pi2=(--runs 10); else pi2=(--quick --iterations 25); fi
  $bin/motif_pi2_tasks --out out --threads "$jobs" "${pi2[@]}" | tee out/pi2_tasks.txt
  "$py" examples/plot_pi2_tasks.py out
fi

# Fig 4.3: inverse RL on the IK and trajectory domains, PI LOC against PI OPT and RelEnt
# (quick: 3 IK runs and 2 trajectory runs at K 1, 10, 20, PI OPT once; full: the seed's 20
# and 10 runs, PI OPT's trajectory runs limited to 2 for time, and the 42 shelf pairs re-planned).
if [ -x $bin/motif_irl_fig4_3 ]; then
  if [ $full = 1 ]; then ik=(); traj=(); else ik=(--runs 3); traj=(--runs 2 --opt-runs 1 --samples 1,10,20); fi
  $bin/motif_irl_fig4_3 ik --out out --threads "$jobs" "${ik[@]}" | tee out/fig4_3_ik.txt
  $bin/motif_irl_fig4_3 trajectory --out out --threads "$jobs" "${traj[@]}" | tee out/fig4_3_trajectory.txt
  "$py" examples/plot_irl_fig4_3.py out
fi

# Chapter 5: the terrain classes, and foothold ranking learned from the synthetic expert
# (Table 5.1; quick: 300 demonstrations, full: 800).
$bin/motif_terrains --out out && "$py" examples/plot_terrains.py out
if [ -x $bin/motif_foothold_learning ]; then
  if [ $full = 1 ]; then fl=(); else fl=(--demos 300); fi
  $bin/motif_foothold_learning --out out --threads "$jobs" "${fl[@]}" | tee out/foothold_learning.txt
  "$py" examples/plot_foothold_learning.py out
fi
# The quadruped planner (kinematic, the hand-tuned scorer) over every terrain class.
for t in flat gap barrier rocks sloped_rocks round_rocks logs large_steps wavy_dunes small_steps mixed_steps; do
  mkdir -p out/quadruped_$t
  $bin/motif_quadruped_plan --terrain $t --seed 3 --out out/quadruped_$t | tee out/quadruped_$t/plan.txt || true
  "$py" examples/plot_quadruped_plan.py out/quadruped_$t
done
# Footsteps by ARA* over the gap with the learned model (the full foothold run's), and the
# walk table over every class (expert and learned, greedy and ARA*): out/walk_table.json.
if [ -f docs/figures/foothold_model.txt ]; then
  mkdir -p out/quadruped_gap_ara
  $bin/motif_quadruped_plan --terrain gap --seed 3 --scorer learned --model docs/figures/foothold_model.txt \
    --footsteps ara --out out/quadruped_gap_ara | tee out/quadruped_gap_ara/plan.txt || true
  "$py" examples/plot_quadruped_plan.py out/quadruped_gap_ara
  "$py" examples/quadruped_walk_table.py $bin/motif_quadruped_plan out | tee out/walk_table.txt
fi
# LittleDog walking in MuJoCo (Tables 5.2 and 5.3) with the full foothold run's three models
# (docs/figures/foothold_model_<name>.txt): out/locomotion.json.
if [ -x $bin/motif_littledog_terrains ]; then
  $bin/motif_littledog_terrains --out out --threads "$jobs" | tee out/littledog_terrains.txt || true
  "$py" examples/plot_littledog_terrains.py out
fi

echo "demo ($([ $full = 1 ] && echo full || echo quick)) took $(( $(date +%s) - start )) s after the build."
echo "Tables: out/*.txt; figures: out/fig3_3.png ... out/fig3_6.png, out/wam_shelf*.png, out/pi2_*.png, out/fig4_3a.png, out/fig4_3b.png, out/irl_*.png, out/terrain_classes.png, out/foothold_*.png, out/quadruped_*/quadruped_{plan,swings,ara}.png, out/walk_table.txt, out/littledog_terrains.png, out/littledog_slips_speeds.png, out/littledog_snapshots.png, out/wam_model.png, out/littledog_model.png"
echo "Animations: out/viewer_*.json; serve the repository (python3 -m http.server 8000) and open http://localhost:8000/viewer/index.html?scene=../out/viewer_littledog_rocks.json (docs/viewer.md)"
