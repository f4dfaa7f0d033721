#!/usr/bin/env python3
"""Figures of the PI2 contact tasks from DIR/pi2_tasks.json (motif_pi2_tasks --out DIR):
pi2_learning.png (cost vs trials for the door and the pen, Fig 3.15), pi2_door_policy.png
(learned vs sensed forces/torques and the door and handle angles, Fig 3.14),
pi2_pen_policy.png (learned vs sensed z force, pen and hand heights, Fig 3.16),
pi2_pen_robustness.png (pen offset x yaw grid, Fig 3.17) and pi2_pen_stochastic.png (the
stochastic pen learned with and without re-evaluating reused rollouts)."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
data = json.loads((out / "pi2_tasks.json").read_text())

# 1. Learning curves (Fig 3.15): the noise-free policy's cost after each iteration, and the
# share of the iteration's noisy rollouts that succeeded.
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for ax, task, title in zip(axes, ["door", "pen"], ["(a) door opening", "(b) pen grasping"]):
    run = data[task]
    c = run["curve"]
    ax.semilogy(c["trials"], c["cost"], "o-", color="C0", label="cost of the noise-free policy")
    ax.set_xlabel("trials (episodes run by PI2)")
    ax.set_ylabel("cost", color="C0")
    if run["trials_to_success"] is not None:
        ax.axvline(run["trials_to_success"], color="k", ls=":", lw=1)
        ax.text(run["trials_to_success"], ax.get_ylim()[1], "every rollout succeeds ", va="top", ha="right", fontsize=8)
    ax2 = ax.twinx()
    ax2.plot(c["trials"], c["rollout_success"], "s--", color="C2", ms=3, label="rollouts succeeding")
    ax2.set_ylim(-0.05, 1.05)
    ax2.set_ylabel("share of the iteration's rollouts succeeding", color="C2")
    seed = data["seed"][task]
    ax.set_title(f"{title}: final {run['final_cost_mean']:.1f} +- {run['final_cost_sd']:.1f} "
                 f"(seed {seed['final_cost_mean']} +- {seed['final_cost_sd']})", fontsize=9)
fig.tight_layout()
fig.savefig(out / "pi2_learning.png", dpi=120)
plt.close(fig)

# 2. The door policy (Fig 3.14).
tr = data["door_trace"]
t = np.array(tr["time"])
fig, axes = plt.subplots(2, 4, figsize=(14, 6))
names = ["force x (N)", "force y (N)", "force z (N)", "torque x (N m)", "torque y (N m)", "torque z (N m)"]
for k in range(6):
    ax = axes[k // 3, k % 3]
    ax.plot(t, tr[f"sensed_{k}"], "--", color="C0", lw=1, label="sensed")
    ax.plot(t, tr[f"desired_{k}"], "-", color="C2", lw=2, label="learned (desired)")
    ax.set_title(names[k], fontsize=9)
    ax.set_xlabel("t (s)")
axes[0, 0].legend(fontsize=8)
ax = axes[0, 3]
ax.plot(t, tr["door_demo"], "k:", label="door, demonstration")
ax.plot(t, tr["door"], "C3", label="door")
ax.plot(t, tr["handle_demo"], "k--", lw=1, label="handle, demonstration")
ax.plot(t, tr["handle"], "C1", label="handle")
ax.axhline(0.55, color="grey", lw=0.5)
ax.text(0, 0.56, "latch release", fontsize=7, color="grey")
ax.set_title("angles (rad)", fontsize=9)
ax.legend(fontsize=7)
axes[1, 3].axis("off")
axes[1, 3].text(0, 0.5, f"door: zero-force replay succeeds\nin {data['door']['baseline_success_rate'] * 100:.0f}% of episodes;\n"
                f"learned policy in {data['door']['final_success_rate'] * 100:.0f}%", fontsize=10)
fig.tight_layout()
fig.savefig(out / "pi2_door_policy.png", dpi=110)
plt.close(fig)

# 3. The pen policy (Fig 3.16).
tr = data["pen_trace"]
t = np.array(tr["time"])
fig, axes = plt.subplots(1, 3, figsize=(14, 3.8))
axes[0].plot(t, tr["sensed_force"], "--", color="C0", lw=1, label="sensed")
axes[0].plot(t, tr["desired_force"], "-", color="C2", lw=2, label="learned (desired)")
axes[0].set_title("z force at the wrist (N)", fontsize=9)
axes[0].legend(fontsize=8)
axes[1].plot(t, np.array(tr["pen_height"]) * 100, "C3", label="pen, learned force")
axes[1].plot(t, np.array(tr["zero_force_pen_height"]) * 100, "C3", ls=":", label="pen, zero-force replay")
axes[1].plot(t, np.array(tr["hand_height"]) * 100, "C0", label="hand, learned force")
axes[1].plot(t, np.array(tr["zero_force_hand_height"]) * 100, "C0", ls=":", label="hand, zero-force replay")
axes[1].set_title("heights (cm)", fontsize=9)
axes[1].legend(fontsize=7)
axes[2].plot(t, np.array(tr["pad_travel_demo"]) * 1000, "k:", label="demonstration")
axes[2].plot(t, np.array(tr["pad_travel"]) * 1000, "C1", label="learned force")
axes[2].set_title("pad travel (mm)", fontsize=9)
axes[2].legend(fontsize=8)
for ax in axes:
    ax.set_xlabel("t (s)")
    ax.axvline(6.0, color="grey", lw=0.5)
fig.tight_layout()
fig.savefig(out / "pi2_pen_policy.png", dpi=110)
plt.close(fig)

# 4. Robustness (Fig 3.17): the policy learned on the fixed pen, and (beyond the seed) one
# learned on the stochastic pen.
rb = data["robustness"]
fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
for ax, key, title in zip(axes, ["success", "success_stochastic_policy"],
                          ["learned on the fixed pen (as the seed)", "learned on the stochastic pen (+-8 mm, friction +-0.25)"]):
    grid = np.array(rb[key])
    ax.imshow(grid, cmap="RdYlGn", vmin=0, vmax=1, origin="lower", aspect="auto")
    for y in range(grid.shape[0]):
        for x in range(grid.shape[1]):
            centre = rb["offsets"][x] == 0 and rb["yaw_degrees"][y] == 0
            ax.text(x, y, "O" if centre else ("" if grid[y, x] else "X"), ha="center", va="center", fontsize=12)
    ax.set_xticks(range(len(rb["offsets"])), [f"{o * 1000:.0f}" for o in rb["offsets"]])
    ax.set_yticks(range(len(rb["yaw_degrees"])), [f"{y:.0f}" for y in rb["yaw_degrees"]])
    ax.set_xlabel("pen offset along the closing direction (mm)")
    ax.set_ylabel("pen yaw error (degrees)")
    ax.set_title(f"{title}: {int(grid.sum())}/{grid.size} succeed", fontsize=9)
fig.suptitle("pen policies against pen position and yaw errors: green success, X failure, O the learned position",
             fontsize=10)
fig.tight_layout()
fig.savefig(out / "pi2_pen_robustness.png", dpi=120)
plt.close(fig)

# 5. The stochastic pen: every learning run, with and without re-evaluation.
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
variants = [("pen_stochastic_reevaluated", "re-evaluating reused rollouts", "C2"),
            ("pen_stochastic_not_reevaluated", "not re-evaluating", "C3")]
rates = []
for key, label, color in variants:
    runs = data[key]
    for i, r in enumerate(runs):
        axes[0].semilogy(r["curve"]["trials"], r["curve"]["cost"], color=color, alpha=0.6, lw=1,
                         label=label if i == 0 else None)
    rates.append([r["final_success_rate"] for r in runs])
axes[0].set_xlabel("trials")
axes[0].set_ylabel("mean cost of the noise-free policy (5 random pens)")
axes[0].legend(fontsize=8)
axes[0].set_title("stochastic pen (random offset and friction)", fontsize=9)
pos = np.arange(len(variants))
for i, rr in enumerate(rates):
    axes[1].scatter(np.full(len(rr), i) + np.linspace(-0.1, 0.1, len(rr)), np.array(rr) * 100, color=variants[i][2])
    axes[1].bar(i, np.mean(rr) * 100, color=variants[i][2], alpha=0.3)
axes[1].set_xticks(pos, [v[1] for v in variants])
axes[1].set_ylabel("final success rate of each run (%)")
axes[1].set_ylim(0, 105)
fig.tight_layout()
fig.savefig(out / "pi2_pen_stochastic.png", dpi=120)
plt.close(fig)
print("wrote", ", ".join(f"pi2_{n}.png" for n in ["learning", "door_policy", "pen_policy", "pen_robustness", "pen_stochastic"]))
