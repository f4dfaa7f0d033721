#!/usr/bin/env python3
"""Draws motif_foothold_learning's figures: kept templates, reward maps, lambda paths and the
learning curve (foothold_templates.png, foothold_reward_maps.png, foothold_lambda_path.png,
foothold_learning_curve.png)."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
d = json.loads((out / "foothold_learning.json").read_text())
models = ["features_only", "templates_only", "templates_features"]
label = {"features_only": "features only", "templates_only": "templates only", "templates_features": "templates + features"}

# Kept templates (templates + features, front legs), strongest first, per scale.
kept = d["kept_templates"]
rows = [s for s in ("small", "medium", "large")]
n = max(1, max(len(kept[s]["weights"]) for s in rows))
n = min(n, 12)
fig, axes = plt.subplots(3, n, figsize=(1.6 * n, 5.2), squeeze=False)
for r, s in enumerate(rows):
    w = np.array(kept[s]["weights"])
    order = np.argsort(-np.abs(w))[:n]
    nx, ny = kept[s]["shape"]
    for c in range(n):
        ax = axes[r, c]
        ax.set_xticks([])
        ax.set_yticks([])
        if c >= len(order):
            ax.axis("off")
            continue
        p = np.array(kept[s]["patches"][order[c]]).reshape(nx, ny) * 1000.0
        ax.imshow(p, origin="lower", cmap="terrain", vmin=-20, vmax=20)
        ax.set_title(f"{w[order[c]]:+.2f}", fontsize=8)
    axes[r, 0].set_ylabel(s, fontsize=9)
fig.suptitle("Kept templates (templates + features, front legs): heights relative to the foothold, +-20 mm; title: weight")
fig.savefig(out / "foothold_templates.png", dpi=90)
plt.close(fig)

# Reward maps: the height, the expert's terrain terms, each model's terrain + template part.
maps = d["reward_maps"]
fig, axes = plt.subplots(len(maps), 5, figsize=(16, 3.6 * len(maps)), squeeze=False, constrained_layout=True)
for r, m in enumerate(maps):
    xs = np.arange(m["x"][0], m["x"][1] + 1e-9, m["step"])
    ys = np.arange(m["y"][0], m["y"][1] + 1e-9, m["step"])
    shape = (len(xs), len(ys))
    extent = [m["y"][0] * 100, m["y"][1] * 100, m["x"][0] * 100, m["x"][1] * 100]
    panels = [("height (cm)", np.array(m["heights"]) * 100, "terrain"), ("expert (terrain terms)", np.array(m["expert"]), "viridis")]
    panels += [(label[k], np.array(m[k]), "viridis") for k in models]
    for c, (title, v, cmap) in enumerate(panels):
        ax = axes[r, c]
        im = ax.imshow(v.reshape(shape), origin="lower", extent=extent, cmap=cmap)
        ax.set_title(f"{m['split'].replace('_', '-')}: {title}", fontsize=9)
        fig.colorbar(im, ax=ax, shrink=0.7)
fig.suptitle("Reward maps (the terrain module of each course, front-leg models; x up, cm)")
fig.savefig(out / "foothold_reward_maps.png", dpi=80)
plt.close(fig)

# Lambda paths of the cross-validation (front legs).
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for k in models:
    f = d["models"][k]["front"]
    axes[0].semilogx(f["lambdas"], f["cv_held_out_loss"], "o-", label=label[k])
    axes[1].semilogx(f["lambdas"], f["cv_pair_errors"], "o-", label=label[k])
    axes[0].axvline(f["lambda"], color=axes[0].lines[-1].get_color(), ls=":", lw=1)
axes[0].set_xlabel("lambda")
axes[0].set_ylabel("held-out loss (5 folds)")
axes[1].set_xlabel("lambda")
axes[1].set_ylabel("held-out pair error")
axes[0].legend()
fig.suptitle("Cross-validation along the lambda path (front legs; dotted: chosen)")
fig.tight_layout()
fig.savefig(out / "foothold_lambda_path.png", dpi=90)
plt.close(fig)

# Learning curve: held-out top-1 and the expert's regret against training demonstrations
# (the final models' course-bootstrap 95% intervals drawn at the right end).
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for k in models:
    m = d["models"][k]
    c = m["learning_curve"]
    line = axes[0].semilogx(c["demonstrations"], c["held_out_top1"], "o-", label=label[k])[0]
    if "held_out_expert_regret" in c:
        axes[1].semilogx(c["demonstrations"], c["held_out_expert_regret"], "o-", color=line.get_color(), label=label[k])
    # With --curve-orders: the band of mean +- sd over the nested orders.
    for ax, key in ((axes[0], "held_out_top1"), (axes[1], "held_out_expert_regret")):
        if key + "_order_mean" in c:
            mean = [float("nan") if v is None else v for v in c[key + "_order_mean"]]
            sd = [float("nan") if v is None else v for v in c[key + "_order_sd"]]
            ax.fill_between(c["demonstrations"], [a - b for a, b in zip(mean, sd)], [a + b for a, b in zip(mean, sd)],
                            color=line.get_color(), alpha=0.15, linewidth=0)
    h = m["held_out"]
    n = d["demonstrations"]["training"]
    if "top1_ci95" in h:
        lo, hi = h["top1_ci95"]
        axes[0].errorbar([n], [h["top1"]], yerr=[[h["top1"] - lo], [hi - h["top1"]]], fmt="s", color=line.get_color(),
                         capsize=3)
        lo, hi = h["expert_regret_ci95"]
        axes[1].errorbar([n], [h["expert_regret"]], yerr=[[h["expert_regret"] - lo], [hi - h["expert_regret"]]],
                         fmt="s", color=line.get_color(), capsize=3)
for ax in axes:
    ax.set_xlabel("training demonstrations (both leg pairs)")
    ax.legend()
axes[0].set_ylabel("held-out top-1 (higher is better)")
axes[1].set_ylabel("expert's regret of the pick (lower is better)")
held = d["models"][models[0]]["held_out"]
fig.suptitle(f"Learning curve on {held.get('courses', '?')} held-out courses ({held['demonstrations']} demonstrations; "
             "squares: all training data, 95% course bootstrap"
             + (f"; bands: mean +- sd over {d['models'][models[0]]['learning_curve']['orders']} nested orders"
                if "orders" in d["models"][models[0]]["learning_curve"] else "") + ")", fontsize=10)
fig.tight_layout()
fig.savefig(out / "foothold_learning_curve.png", dpi=90)
print(f"wrote the foothold figures to {out}")
