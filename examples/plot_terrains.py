#!/usr/bin/env python3
"""Draws terrain_classes.png: a training and a held-out module of each of the ten classes."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
data = json.loads((out / "terrains.json").read_text())
modules = data["modules"]
classes = list(dict.fromkeys(m["class"] for m in modules))
fig, axes = plt.subplots(4, 5, figsize=(15, 12.5), constrained_layout=True)
for k, cls in enumerate(classes):
    for s, split in enumerate(("training", "held_out")):
        m = next(m for m in modules if m["class"] == cls and m["split"] == split)
        h = np.array(m["heights"]) * 100.0  # cm; rows along x
        ax = axes[(k // 5) * 2 + s, k % 5]
        extent = [-30.5, 30.5, 0.0, 61.0]  # y across, x up the page (the walking direction)
        im = ax.imshow(h, origin="lower", extent=extent, cmap="terrain", vmin=-4.0, vmax=12.0)
        ax.set_title(f"{cls.replace('_', ' ')} ({split.replace('_', '-')})", fontsize=10)
        ax.set_xticks([-30, 0, 30])
        ax.set_yticks([0, 30, 60])
fig.colorbar(im, ax=axes, shrink=0.6, label="height (cm); gaps show the pit at -15 cm")
fig.suptitle("The ten terrain classes (61 x 61 cm modules at 1 mm, drawn every 5 mm; x in cm up the page)")
fig.savefig(out / "terrain_classes.png", dpi=80)
print(f"wrote {out / 'terrain_classes.png'}")
