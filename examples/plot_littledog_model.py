#!/usr/bin/env python3
"""Draws the LittleDog model (body box, legs, shins, feet, centre of mass)."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
data = json.loads((out / "littledog_model.json").read_text())
L, W, H = data["body"]
fig = plt.figure(figsize=(5 * len(data["poses"]), 4.8))
u, v = np.mgrid[0 : 2 * np.pi : 12j, 0 : np.pi : 6j]
corners = np.array([[x, y, z] for x in (-L / 2, L / 2) for y in (-W / 2, W / 2) for z in (-H / 2, H / 2)])
edges = [(0, 1), (0, 2), (1, 3), (2, 3), (4, 5), (4, 6), (5, 7), (6, 7), (0, 4), (1, 5), (2, 6), (3, 7)]
for k, pose in enumerate(data["poses"]):
    ax = fig.add_subplot(1, len(data["poses"]), k + 1, projection="3d")
    for a, b in edges:
        ax.plot(*zip(corners[a], corners[b]), color="grey", lw=1)
    for leg in pose["legs"]:
        pts = np.array(leg)  # hip roll, pitch, knee joints' frames, then the foot
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "k-o", ms=3, lw=1.5)
        ax.plot(pts[-2:, 0], pts[-2:, 1], pts[-2:, 2], color="tab:blue", lw=6, alpha=0.4)  # shin capsule
        r = data["foot_radius"]
        f = pts[-1]
        ax.plot_surface(f[0] + r * np.cos(u) * np.sin(v), f[1] + r * np.sin(u) * np.sin(v), f[2] + r * np.cos(v),
                        color="tab:red", alpha=0.6, linewidth=0)
    c = pose["com"]
    ax.scatter([c[0]], [c[1]], [c[2]], color="tab:green", s=40, label="centre of mass")
    ax.set_xlim(-0.2, 0.2)
    ax.set_ylim(-0.2, 0.2)
    ax.set_zlim(-0.2, 0.1)
    ax.set_box_aspect((0.4, 0.4, 0.3))
    ax.set_title(f"LittleDog, {pose['name']}")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    if k == 0:
        ax.legend(loc="upper left", fontsize=8)
fig.tight_layout()
fig.savefig(out / "littledog_model.png", dpi=80)
print("wrote", out / "littledog_model.png")
