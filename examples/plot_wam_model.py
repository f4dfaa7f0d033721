#!/usr/bin/env python3
"""Draws the WAM model (link chain and collision spheres) from out/wam_model.json."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
data = json.loads((out / "wam_model.json").read_text())
poses = data["poses"]
fig = plt.figure(figsize=(4.2 * len(poses), 4.8))
u, v = np.mgrid[0 : 2 * np.pi : 16j, 0 : np.pi : 8j]
for k, pose in enumerate(poses):
    ax = fig.add_subplot(1, len(poses), k + 1, projection="3d")
    o = np.array(pose["origins"])
    ax.plot(o[:, 0], o[:, 1], o[:, 2], "k-o", lw=2, ms=3, label="DH frame origins")
    t = pose["tool"]
    ax.plot([o[-1, 0], t[0]], [o[-1, 1], t[1]], [o[-1, 2], t[2]], "r-", lw=2, label="tool")
    for x, y, z, r in pose["spheres"]:
        ax.plot_surface(x + r * np.cos(u) * np.sin(v), y + r * np.sin(u) * np.sin(v), z + r * np.cos(v),
                        color="tab:blue", alpha=0.25, linewidth=0)
    ax.set_xlim(-0.8, 0.8)
    ax.set_ylim(-0.8, 0.8)
    ax.set_zlim(-0.4, 1.2)
    ax.set_box_aspect((1.6, 1.6, 1.6))
    ax.set_title(f"WAM, {pose['name']} pose")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    if k == 0:
        ax.legend(loc="upper left", fontsize=8)
fig.tight_layout()
fig.savefig(out / "wam_model.png", dpi=80)
print("wrote", out / "wam_model.png")
