"""Draws motif_littledog_terrains' results: DIR/locomotion.json -> DIR/littledog_terrains.png,
DIR/littledog_slips_speeds.png; DIR/walk_traces.json -> DIR/littledog_snapshots.png.

Left, Table 5.2: how far each paired run got on the held-out rocks module, per reward (a dot
per run, filled when it reached the goal line; the seed's success rate beside). Right, Table
5.3: per class the distance of every trial, the rough modules' extent shaded, the seed's
speed in the label. littledog_slips_speeds.png: the slip of every completed stance per reward
(all runs; the seed's statistic is over successful runs, its means marked) and the speed per
class (the best two of three trials per terrain, averaged, 0 for a course not crossed) against
the seed's and its 7.2 cm/s bar. littledog_snapshots.png: the two traced runs from above (the
terrain's heights, the planned footholds, the feet's and the body's tracks, the trunk every
second) and from the side (the centre line's profile, the body's height measured and planned,
the robot every second).

    python3 examples/plot_littledog_terrains.py [DIR]
"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

d = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out")
j = json.loads((d / "locomotion.json").read_text())
fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4.8))
methods = ["features_only", "templates_only", "templates_features", "expert", "hand_tuned"]
seed = j["table_5_2"]["seed"]
rng = np.random.default_rng(0)  # jitter only
for k, m in enumerate(methods):
    t = j["table_5_2"][m]
    dist = [o["distance_m"] for o in t["outcomes"]]
    ok = [o["outcome"] == "goal" for o in t["outcomes"]]
    x = k + rng.uniform(-0.15, 0.15, len(dist))
    a.scatter(x, dist, s=18, facecolors=["C0" if g else "none" for g in ok], edgecolors="C0")
    label = f"{t['successes']}/{t['runs']}"
    if m in seed:
        label += f"\n(seed {100 * seed[m]['success_rate']:.0f}%)"
    a.text(k, max(dist) + 0.05, label, ha="center", fontsize=8)
a.margins(y=0.15)
a.axhspan(0.61 - 0.22, 1.22 - 0.22, color="0.9", zorder=0, label="the rocks module")
a.set_xticks(range(len(methods)), [m.replace("_", "\n") for m in methods], fontsize=8)
a.set_ylabel("distance walked (m)")
a.set_title(f"Table 5.2: {j['table_5_2'][methods[0]]['runs']} paired runs, held-out rocks")
a.legend(loc="upper right", fontsize=8)
classes = list(j["table_5_3"].keys())
for k, c in enumerate(classes):
    t = j["table_5_3"][c]
    b.bar(k, t["mean_distance_m"], color="C1", alpha=0.6)
    b.text(k, t["mean_distance_m"] + 0.03, f"{t['successes']}/{t['terrains'] * t['trials']}", ha="center", fontsize=8)
b.axhspan(0.61 - 0.22, 1.83 - 0.22, color="0.9", zorder=0, label="the two rough modules")
b.axhline(1.83 + 0.36 - 0.22, color="k", lw=0.8, ls="--", label="goal line")
b.set_xticks(range(len(classes)),
              [f"{c.replace('_', ' ')}\n(seed {j['table_5_3'][c]['seed_speed_cm_s']} cm/s)" for c in classes],
              fontsize=7, rotation=45, ha="right")
b.set_ylabel("mean distance walked (m)")
b.set_title("Table 5.3: held-out courses per class (crossed / trials)")
b.legend(loc="upper right", fontsize=8)
fig.tight_layout()
fig.savefig(d / "littledog_terrains.png", dpi=120)
print(f"wrote {d / 'littledog_terrains.png'}")

# Slips per reward and speeds per class.
fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4.6))
bins = np.linspace(0, 40, 41)
for k, m in enumerate(methods + ["flat_baseline"]):
    t = j["flat_baseline"] if m == "flat_baseline" else j["table_5_2"][m]
    v = np.clip(np.array(t.get("slips_all_mm", [])), 0, 40)
    if len(v):
        a.hist(v, bins=bins, histtype="step", density=True, lw=1.4, color=f"C{k}",
               label=f"{m.replace('_', ' ')} (mean {v.mean():.1f} mm, {len(v)} stances)")
for m, c in [("features_only", "C0"), ("templates_only", "C1"), ("templates_features", "C2")]:
    a.axvline(seed[m]["slip_mm"][0], color=c, ls=":", lw=1)
a.axvline(seed["flat_slip_mm"][0], color="C5", ls=":", lw=1)
a.set_xlabel("slip per stance (mm, 40 and over in the last bin; dotted: the seed's means)")
a.set_ylabel("density")
a.set_title("Slip of every stance, Table 5.2 and the flat baseline")
a.legend(fontsize=7)
sp = [j["table_5_3"][c]["speed_best_two_cm_s"] for c in classes]
ss = [j["table_5_3"][c]["seed_speed_cm_s"] for c in classes]
x = np.arange(len(classes))
b.bar(x - 0.2, sp, 0.4, color="C1", label="this run (best two of three, 0 if not crossed)")
b.bar(x + 0.2, ss, 0.4, color="0.6", label="the seed")
b.axhline(7.2, color="k", ls="--", lw=0.8, label="7.2 cm/s")
b.set_xticks(x, [c.replace("_", "\n") for c in classes], fontsize=7)
b.set_ylabel("speed (cm/s)")
b.set_title("Table 5.3: speed per class")
b.legend(fontsize=8)
fig.tight_layout()
fig.savefig(d / "littledog_slips_speeds.png", dpi=120)
print(f"wrote {d / 'littledog_slips_speeds.png'}")

# Snapshots of the traced runs.
traces = d / "walk_traces.json"
if traces.exists():
    runs = json.loads(traces.read_text())["runs"]
    fig, axes = plt.subplots(2 * len(runs), 1, figsize=(13, 4.4 * len(runs)), squeeze=False)
    hips = np.array([[0.101, 0.03625, 0], [0.101, -0.03625, 0], [-0.101, 0.03625, 0], [-0.101, -0.03625, 0]])
    half = np.array([0.15, 0.09, 0.025])  # the trunk's half sizes (littledog.xml)

    def rot(q):
        w, x_, y, z = q
        return np.array([[1 - 2 * (y * y + z * z), 2 * (x_ * y - w * z), 2 * (x_ * z + w * y)],
                         [2 * (x_ * y + w * z), 1 - 2 * (x_ * x_ + z * z), 2 * (y * z - w * x_)],
                         [2 * (x_ * z - w * y), 2 * (y * z + w * x_), 1 - 2 * (x_ * x_ + y * y)]])

    for k, r in enumerate(runs):
        top, side = axes[2 * k, 0], axes[2 * k + 1, 0]
        h = np.array(r["terrain"]["heights"])
        ox, oy = r["terrain"]["origin"]
        res = r["terrain"]["resolution"]
        ext = [ox - res / 2, ox + res * (h.shape[0] - 0.5), oy - res / 2, oy + res * (h.shape[1] - 0.5)]
        top.imshow(h.T, origin="lower", extent=ext, cmap="Greys", aspect="equal")
        tr = r["trace"]
        body = np.array([s_["body"] for s_ in tr])
        planned = np.array([s_["planned_body"] for s_ in tr])
        feet = np.array([s_["feet"] for s_ in tr])
        for l in range(4):
            top.plot(feet[:, l, 0], feet[:, l, 1], lw=0.6, color=f"C{l}")
        top.plot(body[:, 0], body[:, 1], color="k", lw=1, label="body (measured)")
        fh = np.array(r["footholds"]) if r["footholds"] else np.zeros((0, 3))
        top.scatter(fh[:, 0], fh[:, 1], s=10, marker="x", color="C3", label="planned footholds", zorder=3)
        times = np.array([s_["t"] for s_ in tr])
        picks = [int(np.argmin(np.abs(times - t))) for t in np.arange(times[0], times[-1], 1.0)]
        corners = np.array([[1, 1, 0], [1, -1, 0], [-1, -1, 0], [-1, 1, 0], [1, 1, 0]]) * half
        for i in picks:
            R = rot(tr[i]["q"])
            c = body[i] + corners @ R.T
            top.plot(c[:, 0], c[:, 1], color="C0", lw=0.7, alpha=0.7)
        top.set_title(f"{r['name']}: {r['outcome']} after {r['distance_m']:.2f} m (from above)")
        top.set_xlim(ext[0], ext[1])
        top.legend(fontsize=7, loc="upper right")
        # From the side: the profile under the centre line, the body's height, the robot.
        jc = h.shape[1] // 2
        xs = ox + res * np.arange(h.shape[0])
        side.fill_between(xs, h.min() - 0.02, h[:, jc], color="0.8", label="terrain under the centre line")
        side.plot(body[:, 0], body[:, 2], color="k", lw=1, label="body height, measured")
        side.plot(planned[:, 0], planned[:, 2], color="C1", lw=0.8, ls="--", label="planned")
        box = np.array([[1, 0, 1], [1, 0, -1], [-1, 0, -1], [-1, 0, 1], [1, 0, 1]]) * half
        for i in picks:
            R = rot(tr[i]["q"])
            c = body[i] + box @ R.T
            side.plot(c[:, 0], c[:, 2], color="C0", lw=0.7)
            for l in range(4):
                hp = body[i] + R @ hips[l]
                side.plot([hp[0], feet[i, l, 0]], [hp[2], feet[i, l, 2]], color=f"C{l}", lw=0.7)
        side.set_xlim(ext[0], ext[1])
        side.set_aspect("equal")
        side.set_xlabel("x (m)")
        side.set_ylabel("z (m)")
        side.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(d / "littledog_snapshots.png", dpi=110)
    print(f"wrote {d / 'littledog_snapshots.png'}")
