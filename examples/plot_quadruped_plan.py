#!/usr/bin/env python3
"""Draws motif_quadruped_plan's DIR/plan.json: a top view (the left front leg's terrain reward
map, the body path, the footholds per leg, a few support triangles, the COG and ZMP traces)
and the per-stage planning times per step (quadruped_plan.png); and a side view of the swings
that CHOMP changed most, before and after, with the shin drawn (quadruped_swings.png).
Usage: plot_quadruped_plan.py DIR [DIR ...]"""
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
    stages = ["footsteps", "body", "swing", "chomp", "total"]
    data = [[st["ms"].get(k, np.nan) for st in j["steps"]] for k in stages]
    ax[1].boxplot(data, labels=stages, vert=False)
    ax[1].set_xlabel("planning time per step (ms)")
    ax[1].set_xscale("log")
    fig.tight_layout()
    fig.savefig(d / "quadruped_plan.png", dpi=120)
    print("wrote", d / "quadruped_plan.png")

    # Side view: the six swings whose leg clearance CHOMP changed most, in the plane of the swing.
    steps = [st for st in j["steps"] if st.get("chomp", {}).get("foot_after")]
    if not steps:
        continue
    steps.sort(key=lambda st: -abs(st["chomp"]["leg_clearance_after_m"] - st["chomp"]["leg_clearance_before_m"]))
    fig, axes = plt.subplots(2, 3, figsize=(13, 6))
    for ax, st in zip(axes.flat, steps[:6]):
        c = st["chomp"]
        start = np.array(c["foot_before"][0][:2])
        end = np.array(c["foot_before"][-1][:2])
        u = end - start
        u = u / max(np.linalg.norm(u), 1e-9)
        prof = np.array(c["terrain_profile"])
        ax.fill_between(prof[:, 0], prof[:, 1], prof[:, 1].min() - 0.02, color="0.8", label="terrain (max across 2 cm)")
        for key, style, name in (("before", "--", "before CHOMP"), ("after", "-", "after CHOMP")):
            foot, knee = np.array(c["foot_" + key]), np.array(c["knee_" + key])
            along = (foot[:, :2] - start) @ u
            ax.plot(along, foot[:, 2], style, color="tab:blue" if key == "after" else "tab:red", lw=1.2, label="foot " + name)
            kal = (knee[:, :2] - start) @ u
            for t in range(0, len(foot), 4):  # the shin's axis: knee to 0.09 m towards the foot
                dv = foot[t] - knee[t]
                e = knee[t] + dv / np.linalg.norm(dv) * 0.09
                ax.plot([kal[t], (e[:2] - start) @ u], [knee[t][2], e[2]], style,
                        color="tab:blue" if key == "after" else "tab:red", lw=0.6, alpha=0.6)
        ax.set_title(f"{st['leg']}: clearance {1000 * c['leg_clearance_before_m']:.1f} -> "
                     f"{1000 * c['leg_clearance_after_m']:.1f} mm, {c['iterations']} it, {c['ms']:.1f} ms", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("along the swing (m)")
        ax.set_ylabel("z (m)")
    axes.flat[0].legend(fontsize=7, loc="upper left")
    sm = j["summary"]
    fig.suptitle(f"{j['terrain']} seed {j['seed']}, {j['scorer']['name']}: swing legs colliding "
                 f"{sm['swing_legs_colliding_before_chomp']} before CHOMP, {sm['swings_colliding_after_chomp']} after, "
                 f"of {sm['steps']} (exact capsule check on the 1 mm map)")
    fig.tight_layout()
    fig.savefig(d / "quadruped_swings.png", dpi=110)
    print("wrote", d / "quadruped_swings.png")

# ARA*'s published solutions per step (a run with --footsteps ara): cost against time.
for d in map(pathlib.Path, sys.argv[1:] or ["out"]):
    j = json.loads((d / "plan.json").read_text())
    runs = [(k, st["foothold"][0], st["ara_solutions"]) for k, st in enumerate(j["steps"]) if st.get("ara_solutions")]
    if not runs:
        continue
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
    cmap = plt.get_cmap("viridis")
    xs = [x for _, x, _ in runs]
    for k, x, sols in runs:
        t = [1000 * s["s"] for s in sols]
        c = [s["cost"] for s in sols]
        colour = cmap((x - min(xs)) / max(1e-9, max(xs) - min(xs)))
        ax[0].step(t + [t[-1] * 1.05], c + [c[-1]], where="post", color=colour, lw=0.8, alpha=0.8)
        ax[0].plot(t, c, "o", ms=2.5, color=colour)
        for s in sols:
            ax[1].plot(x, s["inflation"], "o", ms=3, color=colour)
    ax[0].set_xscale("log")
    ax[0].set_xlabel("time since the search began (ms)")
    ax[0].set_ylabel("published cost")
    ax[0].set_title("ARA* per step: each line one step's published solutions (colour: foothold x)", fontsize=9)
    ax[1].set_xlabel("foothold x (m)")
    ax[1].set_ylabel("inflation of each published solution")
    sm = j["summary"]
    fig.suptitle(f"{j['terrain']} seed {j['seed']}, {j['scorer']['name']}, footsteps by ARA*: {sm['outcome']} after "
                 f"{sm['steps']} steps, {sm['distance_m']:.2f} m")
    fig.tight_layout()
    fig.savefig(d / "quadruped_ara.png", dpi=110)
    print("wrote", d / "quadruped_ara.png")
