#!/usr/bin/env python3
"""Fig 4.3 from DIR/fig4_3_ik.json (motif_irl_fig4_3 ik --out DIR): fig4_3a.png, the mean
cost difference w* . (phi~ - phi*) against the number of samples per demonstration (semilog
x, +-1 sd bars, the seed's axes), and irl_ik_weights.png, learned against true weights at the
largest sample count (last run)."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
data = json.loads((out / "fig4_3_ik.json").read_text())
ks = data["sample_counts"]
labels = {"pi_loc": "PI LOC", "pi_opt": "PI OPT", "relent": "RELENT", "cioc": "CIOC"}

fig, ax = plt.subplots(figsize=(6, 4))
for name, per_k in data["methods"].items():
    mean = [per_k[str(k)]["cost_difference_mean"] for k in ks]
    sd = [per_k[str(k)]["cost_difference_sd"] for k in ks]
    ax.errorbar(ks, mean, yerr=sd, marker="o", capsize=3, label=labels.get(name, name))
ax.set_xscale("log")
ax.set_xlim(0.8, 125)
ax.set_xlabel("number of samples per demonstration")
ax.set_ylabel("cost difference  w* . (phi~ - phi*)")
ax.set_title(f"(a) inverse kinematics: {data['setup']['instances']} instances, {data['runs']} runs")
ax.axhline(0.0, color="0.6", lw=0.8)
ax.legend()
fig.tight_layout()
fig.savefig(out / "fig4_3a.png", dpi=130)

w_star = np.array(data["w_star"])
k_last = str(ks[-1])
w_learned = np.array(data["methods"]["pi_loc"][k_last]["weights_last_run"])
fig, ax = plt.subplots(figsize=(11, 3.5))
x = np.arange(len(w_star))
ax.bar(x - 0.2, w_star / max(np.abs(w_star).max(), 1e-12), width=0.4, label="w* (scaled to max 1)")
ax.bar(x + 0.2, w_learned / max(np.abs(w_learned).max(), 1e-12), width=0.4, label=f"PI LOC, K = {k_last}")
groups = [(0, "joint limits"), (14, "manip."), (15, "occl."), (17, "elbow x"), (27, "elbow z"), (37, "joint gaussians")]
for start, name in groups:
    ax.axvline(start - 0.5, color="0.8", lw=0.8)
    ax.text(start, ax.get_ylim()[1] * 0.9, name, fontsize=8)
ax.set_xlabel("feature")
ax.set_ylabel("weight / max |weight|")
ax.legend(loc="lower right")
fig.tight_layout()
fig.savefig(out / "irl_ik_weights.png", dpi=130)
print("wrote", out / "fig4_3a.png", "and", out / "irl_ik_weights.png")
