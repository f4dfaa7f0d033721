#!/usr/bin/env python3
"""Figures of the shelf experiment from DIR/wam_shelf.json (motif_wam_shelf --out DIR):
wam_shelf.png (the shelf, planned grasp-point paths and arm poses, like Fig 3.8),
wam_shelf_costs.png (Fig 3.10a) and wam_shelf_torque.png (Fig 3.10b)."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
data = json.loads((out / "wam_shelf.json").read_text())


def box_faces(center, size):
    c, h = np.array(center), 0.5 * np.array(size)
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h + c
    idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [[corners[i] for i in f] for f in idx]


# 1. The shelf with planned paths and arm poses.
fig = plt.figure(figsize=(11, 5.5))
for k, (elev, azim) in enumerate([(18, -150), (8, -95)]):
    ax = fig.add_subplot(1, 2, k + 1, projection="3d")
    faces = [f for b in data["boxes"] for f in box_faces(b["center"], b["size"])]
    ax.add_collection3d(Poly3DCollection(faces, facecolor=(0.8, 0.65, 0.45, 0.18), edgecolor=(0.5, 0.35, 0.2, 0.35), lw=0.3))
    colors = plt.cm.tab10(np.linspace(0, 1, max(len(data["paths"]), 1)))
    for color, item in zip(colors, data["paths"]):
        g = np.array(item["path"]["grasp"])
        ax.plot(g[:, 0], g[:, 1], g[:, 2], color=color, lw=2, label=item["name"])
        for pose in item["path"]["poses"]:
            p = np.array(pose)
            ax.plot(p[:, 0], p[:, 1], p[:, 2], "-o", color=color, lw=1, ms=2, alpha=0.6)
    ax.scatter([0], [0], [0], color="k", s=40)
    ax.set_xlim(-0.3, 1.2)
    ax.set_ylim(-0.75, 0.75)
    ax.set_zlim(-0.8, 0.9)
    ax.set_box_aspect((1.5, 1.5, 1.7))
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    if k == 0:
        ax.legend(loc="upper left", fontsize=6)
fig.suptitle("WAM in the shelf: planned grasp-point paths (thick) and arm at start, middle, goal")
fig.tight_layout()
fig.savefig(out / "wam_shelf.png", dpi=90)

# 2. Fig 3.10(a): trajectory cost against iteration, constrained planner, 10 runs.
runs = data["constrained_costs"]["runs"]
n = min(len(r) for r in runs)
c = np.array([r[:n] for r in runs])
m, s = c.mean(axis=0), c.std(axis=0)
fig, ax = plt.subplots(figsize=(5.5, 3.8))
it = np.arange(n)
ax.plot(it, m, color="tab:blue", label="trajectory cost")
ax.fill_between(it, m - s, m + s, color="tab:blue", alpha=0.25, label="+- 1 standard deviation")
ax.set_xlabel("iteration number")
ax.set_ylabel("trajectory cost")
ax.set_title(f"STOMP constrained, {data['constrained_costs']['problem']}, 10 runs (cf. Fig 3.10a)")
ax.legend()
fig.tight_layout()
fig.savefig(out / "wam_shelf_costs.png", dpi=100)

# 3. Fig 3.10(b): summed |tau| over time with and without the torque term.
t = data["torque"]
fig, ax = plt.subplots(figsize=(5.5, 3.8))
for key, label, color in [("without_torque", "no torque opt.", "tab:red"), ("with_torque", "torque opt.", "tab:green")]:
    v = np.array(t[key]["summed"])
    time = np.arange(v.shape[1]) * t["dt"]
    mean, sd = v.mean(axis=0), v.std(axis=0)
    ax.plot(time, mean, color=color, label=label)
    ax.fill_between(time, mean - sd, mean + sd, color=color, alpha=0.2)
ax.set_xlabel("time [s]")
ax.set_ylabel("sum of abs. joint torques [N m]")
ax.set_title("Slow reach past a pole, 10 runs each (cf. Fig 3.10b)")
ax.legend()
fig.tight_layout()
fig.savefig(out / "wam_shelf_torque.png", dpi=100)
print("wrote", out / "wam_shelf.png", out / "wam_shelf_costs.png", out / "wam_shelf_torque.png")
