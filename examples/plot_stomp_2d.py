#!/usr/bin/env python3
"""Draws Figs 3.3-3.6 of the seed from motif_stomp_2d's out/stomp_2d_curves.json."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
data = json.loads((out / "stomp_2d_curves.json").read_text())
summary = json.loads((out / "stomp_2d.json").read_text())
runs = summary["runs"]
smooth = summary.get("smoothness", "velocity")

# Fig 3.3: the eight maps with the initial, CHOMP and STOMP trajectories.
names = list(data["maps"].keys())
fig, axes = plt.subplots(4, 2, figsize=(9, 17))
for ax, name in zip(axes.flatten(), names):
    m = data["maps"][name]
    res = m["resolution"]
    grid = np.array(m["grid"]).reshape(res, res)
    im = ax.imshow(grid, origin="lower", extent=(0, 1, 0, 1), cmap="Greys", vmin=0, vmax=1)
    for key, style in (("initial", "b--"), ("CHOMP", "g-"), ("STOMP", "r-")):
        xs, ys = m[key]
        ax.plot(xs, ys, style, lw=1.8, label="Initial trajectory" if key == "initial" else key)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(name)
    ax.legend(loc="upper left", fontsize=8)
    fig.colorbar(im, ax=ax, fraction=0.046)
fig.suptitle(f"Fig 3.3: 500 iterations of CHOMP and STOMP (motif, {smooth} R)")
fig.tight_layout()
fig.savefig(out / "fig3_3.png", dpi=80)

iters = np.arange(len(data["fig3_4"][0]["mean"]))

# Fig 3.4: cost vs iteration without and with noise adaptation.
fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
for ax, adapt in zip(axes, (False, True)):
    for c in data["fig3_4"]:
        if c["adaptation"] == adapt:
            ax.plot(iters, c["mean"], label=f"$\\sigma_0$ = {c['sigma0']}")
    ax.set_title("(b) With noise adaptation" if adapt else "(a) Without noise adaptation")
    ax.set_xlabel("Number of iterations")
    ax.set_ylim(0, 0.32)
    ax.legend()
axes[0].set_ylabel("Cost")
fig.suptitle(f"Fig 3.4: STOMP on MAZE, K = 50, {smooth} R, mean of {runs} runs")
fig.tight_layout()
fig.savefig(out / "fig3_4.png", dpi=90)

# Fig 3.5: sigma vs iteration under adaptation.
fig, ax = plt.subplots(figsize=(6.5, 4.5))
for c in data["fig3_4"]:
    if c["adaptation"]:
        ax.plot(iters, c["sigma"], label=f"$\\sigma_0$ = {c['sigma0']}")
ax.set_xlabel("Number of iterations")
ax.set_ylabel("Standard deviation of noise ($\\sigma$)")
ax.set_title(f"Fig 3.5: noise adaptation on MAZE, mean of {runs} runs")
ax.legend()
fig.tight_layout()
fig.savefig(out / "fig3_5.png", dpi=90)

# Fig 3.6: number of rollouts.
fig, ax = plt.subplots(figsize=(6.5, 4.5))
for c in data["fig3_6"]:
    ax.plot(iters, c["mean"], label=f"K = {c['K']}")
ax.set_xlabel("Number of iterations")
ax.set_ylabel("Cost")
ax.set_ylim(0, 0.32)
ax.set_title(f"Fig 3.6: rollouts per iteration on MAZE, mean of {runs} runs")
ax.legend()
fig.tight_layout()
fig.savefig(out / "fig3_6.png", dpi=90)
print("wrote", ", ".join(str(out / f) for f in ("fig3_3.png", "fig3_4.png", "fig3_5.png", "fig3_6.png")))
