#!/usr/bin/env bash
# Side-by-side benchmark of two motif_bench binaries on this noisy VM: alternates them
# (before, after, before, ...) for ROUNDS rounds of three repetitions each and prints, per
# benchmark, the minimum of the medians of each side and their ratio.
#   scripts/bench_compare.sh BEFORE_BIN AFTER_BIN ROUNDS 'FILTER_REGEX'
# BEFORE_BIN is typically an older commit built in a work tree:
#   git worktree add /tmp/before <commit> && (cd /tmp/before && cmake --preset release
#     -DMOTIF_BUILD_EXAMPLES=OFF && cmake --build --preset release --target motif_bench)
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: $0 BEFORE_BIN AFTER_BIN ROUNDS FILTER" >&2; exit 2; }
before=$1 after=$2 rounds=$3 filter=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for _ in $(seq "$rounds"); do
  for side in before after; do
    bin=$before; [ $side = after ] && bin=$after
    "$bin" --benchmark_filter="$filter" --benchmark_repetitions=3 --benchmark_min_time=0.2 \
      --benchmark_report_aggregates_only=true 2>/dev/null | awk '/_median/ {print $1, $2, $3}' >> "$tmp/$side"
  done
done
python3 - "$tmp" <<'PY'
import collections, sys
def load(path):
    best = collections.defaultdict(list)
    for line in open(path):
        name, value, unit = line.split()
        best[name.replace("_median", "")].append((float(value), unit))
    return {k: min(v) for k, v in best.items()}
b, a = load(sys.argv[1] + "/before"), load(sys.argv[1] + "/after")
for k in b:
    if k in a:
        print(f"{k:50s} {b[k][0]:12.1f} {a[k][0]:12.1f} {b[k][1]:3s} {a[k][0] / b[k][0]:.3f}")
PY
