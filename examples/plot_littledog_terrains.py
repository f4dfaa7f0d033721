"""Draws motif_littledog_terrains' results: DIR/locomotion.json -> DIR/littledog_terrains.png.

Left, Table 5.2: how far each paired run got on the held-out rocks module, per reward (a dot
per run, filled when it reached the goal line; the seed's success rate beside). Right, Table
5.3: per class the distance of every trial, the rough modules' extent shaded, the seed's
speed in the label.

    python3 examples/plot_littledog_terrains.py [DIR]
"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

d = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out")
j = json.loads((d / "locomotion.json").read_text())
fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4.8))
methods = ["features_only", "templates_only", "templates_features", "expert", "hand_tuned"]
seed = j["table_5_2"]["seed"]
rng = np.random.default_rng(0)  # jitter only
for k, m in enumerate(methods):
    t = j["table_5_2"][m]
    dist = [o["distance_m"] for o in t["outcomes"]]
    ok = [o["outcome"] == "goal" for o in t["outcomes"]]
    x = k + rng.uniform(-0.15, 0.15, len(dist))
    a.scatter(x, dist, s=18, facecolors=["C0" if g else "none" for g in ok], edgecolors="C0")
    label = f"{t['successes']}/{t['runs']}"
    if m in seed:
        label += f"\n(seed {100 * seed[m]['success_rate']:.0f}%)"
    a.text(k, max(dist) + 0.05, label, ha="center", fontsize=8)
a.margins(y=0.15)
a.axhspan(0.61 - 0.22, 1.22 - 0.22, color="0.9", zorder=0, label="the rocks module")
a.set_xticks(range(len(methods)), [m.replace("_", "\n") for m in methods], fontsize=8)
a.set_ylabel("distance walked (m)")
a.set_title(f"Table 5.2: {j['table_5_2'][methods[0]]['runs']} paired runs, held-out rocks")
a.legend(loc="upper right", fontsize=8)
classes = list(j["table_5_3"].keys())
for k, c in enumerate(classes):
    t = j["table_5_3"][c]
    b.bar(k, t["mean_distance_m"], color="C1", alpha=0.6)
    b.text(k, t["mean_distance_m"] + 0.03, f"{t['successes']}/{t['terrains'] * t['trials']}", ha="center", fontsize=8)
b.axhspan(0.61 - 0.22, 1.83 - 0.22, color="0.9", zorder=0, label="the two rough modules")
b.axhline(1.83 + 0.36 - 0.22, color="k", lw=0.8, ls="--", label="goal line")
b.set_xticks(range(len(classes)),
              [f"{c.replace('_', ' ')}\n(seed {j['table_5_3'][c]['seed_speed_cm_s']} cm/s)" for c in classes],
              fontsize=7, rotation=45, ha="right")
b.set_ylabel("mean distance walked (m)")
b.set_title("Table 5.3: held-out courses per class (crossed / trials)")
b.legend(loc="upper right", fontsize=8)
fig.tight_layout()
fig.savefig(d / "littledog_terrains.png", dpi=120)
print(f"wrote {d / 'littledog_terrains.png'}")
