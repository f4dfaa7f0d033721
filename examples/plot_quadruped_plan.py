#!/usr/bin/env python3
"""Draws motif_quadruped_plan's DIR/plan.json: a top view (the left front leg's terrain reward
map, the body path, the footholds per leg, a few support triangles, the COG and ZMP traces)
and the per-stage planning times per step. Usage: plot_quadruped_plan.py DIR [DIR ...]"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

COLOURS = {"LF": "tab:blue", "RF": "tab:orange", "LH": "tab:green", "RH": "tab:red"}

for d in map(pathlib.Path, sys.argv[1:] or ["out"]):
    j = json.loads((d / "plan.json").read_text())
    fig, ax = plt.subplots(2, 1, figsize=(12, 6.5), gridspec_kw={"height_ratios": [2.2, 1]})
    rm = j["reward_map"]
    v = np.array(rm["values"], dtype=float)
    v[v < -1e8] = np.nan
    x0, y0, s = rm["origin"][0], rm["origin"][1], rm["step"]
    im = ax[0].imshow(v.T, origin="lower", cmap="viridis", aspect="equal",
                      extent=[x0 - s / 2, x0 + s * (v.shape[0] - 0.5), y0 - s / 2, y0 + s * (v.shape[1] - 0.5)])
    fig.colorbar(im, ax=ax[0], fraction=0.02, label="LF terrain reward")
    p = np.array(j["body_path"])
    if len(p):
        ax[0].plot(p[:, 0], p[:, 1], "w--", lw=1, label="body path")
    for k, st in enumerate(j["steps"]):
        f = st["foothold"]
        ax[0].plot(f[0], f[1], "o", ms=3.5, color=COLOURS[st["leg"]], label=st["leg"] if k < 4 else None)
        if k % 8 == 0:
            t = np.array(st["support"] + [st["support"][0]])
            ax[0].plot(t[:, 0], t[:, 1], "-", color="white", lw=0.6, alpha=0.7)
    c, z = np.array(j["cog"]), np.array(j["zmp"])
    if len(c):
        ax[0].plot(c[:, 0], c[:, 1], "k-", lw=1, label="COG")
        ax[0].plot(z[:, 0], z[:, 1], "m-", lw=0.6, alpha=0.8, label="ZMP")
    sm = j["summary"]
    ax[0].set_title(f"{j['terrain']} ({j['split']}, seed {j['seed']}), scorer {j['scorer']['name']}: {sm['outcome']} "
                    f"after {sm['steps']} steps, {sm['distance_m']:.2f} m; min ZMP margin "
                    f"{1000 * sm['min_zmp_margin_m']:.1f} mm")
    ax[0].set_xlabel("x (m)")
    ax[0].set_ylabel("y (m)")
    ax[0].legend(loc="upper right", fontsize=7, ncol=4)
    stages = ["footsteps", "body", "swing", "total"]
    data = [[st["ms"][k] for st in j["steps"]] for k in stages]
    ax[1].boxplot(data, labels=stages, vert=False)
    ax[1].set_xlabel("planning time per step (ms)")
    ax[1].set_xscale("log")
    fig.tight_layout()
    fig.savefig(d / "quadruped_plan.png", dpi=120)
    print("wrote", d / "quadruped_plan.png")
