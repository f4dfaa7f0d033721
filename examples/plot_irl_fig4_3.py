#!/usr/bin/env python3
"""Fig 4.3 from DIR/fig4_3_ik.json and DIR/fig4_3_trajectory.json (motif_irl_fig4_3 ... --out
DIR), whichever exist:
  fig4_3a.png / fig4_3b.png   mean cost difference w* . (phi~ - phi*) against the number of
                              samples per demonstration (semilog x 1-100, +-1 sd bars; CIOC,
                              which uses no samples, as a dashed line);
  irl_relent_ess.png          RelEnt's median effective sample size against K, both domains;
  irl_ik_weights.png,         learned (PI LOC, last run, largest K) against true weights.
  irl_trajectory_weights.png
  irl_cost_by_feature.png     per feature group, the share of the true cost that the local
                              samples move (what the learner can see) beside the share of the
                              re-solves' cost difference (what it got wrong), both domains.
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
labels = {"pi_loc": "PI LOC", "pi_loc_unsigned": "PI LOC, no sign constraint", "pi_opt": "PI OPT",
          "relent": "RELENT", "cioc": "CIOC"}
panels = {"ik": ("a", "inverse kinematics", "instances"), "trajectory": ("b", "trajectories", "problems")}


def runs_of(per_k, k):
    return len(per_k[str(k)]["cost_difference"])


ess_curves = []
by_feature = []  # (domain, title, names, [(label, sample change)], {label: cost difference by feature})


def group_of(domain, name):
    if domain == "ik":
        return {"joint_limit_lower": "joint limits", "joint_limit_upper": "joint limits",
                "manipulability": "manip.", "occlusion_wrist": "occlusion", "occlusion_elbow": "occlusion",
                "elbow_x": "elbow x", "elbow_z": "elbow z", "joint_gaussian": "gaussians"}[name.split("[")[0]]
    if name == "potential" or name.startswith("sigmoid") or name == "collision":
        return "obstacle"
    if name.startswith("ee_"):
        return "tool rates"
    return {"qd": "joint vel.", "qdd": "joint acc."}.get(name.split("[")[0], name)


for domain, (letter, title, unit) in panels.items():
    path = out / f"fig4_3_{domain}.json"
    if not path.exists():
        continue
    data = json.loads(path.read_text())
    ks = data["sample_counts"]
    count = data["setup"][unit] if isinstance(data["setup"][unit], int) else len(data["setup"][unit])
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, per_k in data["methods"].items():
        if name == "cioc":  # no samples: one fit, a reference line
            v = per_k[str(ks[0])]["cost_difference_mean"]
            ax.axhline(v, color="k", ls="--", lw=1.2, label=f"CIOC (Laplace, no samples): {v:.3g}")
            continue
        mean = [per_k[str(k)]["cost_difference_mean"] for k in ks]
        sd = [per_k[str(k)]["cost_difference_sd"] for k in ks]
        n = runs_of(per_k, ks[0])
        ax.errorbar(ks, mean, yerr=sd, marker="o", capsize=3, label=f"{labels.get(name, name)} ({n} runs)")
        if name == "relent":
            ess_curves.append((title, ks, [per_k[str(k)]["ess_median"] for k in ks]))
    ax.set_xscale("log")
    ax.set_xlim(0.8, 125)
    ax.set_xlabel("number of samples per demonstration")
    ax.set_ylabel("cost difference  w* . (phi~ - phi*)")
    ax.set_title(f"({letter}) {title}: {count} {unit}")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / f"fig4_3{letter}.png", dpi=130)
    print("wrote", out / f"fig4_3{letter}.png")

    if "sample_true_cost_change_by_feature" in data["setup"]:
        shown = {}
        for name, ksel in (("pi_loc", ks[-1]), ("pi_opt", 10 if 10 in ks else ks[-1])):
            if name in data["methods"] and "cost_difference_by_feature_mean" in data["methods"][name][str(ksel)]:
                shown[f"{labels[name]}, K = {ksel}: re-solves' cost difference"] = \
                    data["methods"][name][str(ksel)]["cost_difference_by_feature_mean"]
        samples = [("local samples: |w*_j (phi_kj - phi*_j)|", data["setup"]["sample_true_cost_change_by_feature"])]
        if "sample_true_cost_change_by_problem" in data["setup"]:
            # Trajectories: problems whose samples flip the collision flag apart from the rest
            # (where the expert's own plan touches the shelf, the flag dominates).
            rows = data["setup"]["sample_true_cost_change_by_problem"]
            flag = data["feature_names"].index("collision")
            problems = data["setup"]["problems"]
            hit = [i for i, r in enumerate(rows) if r[flag] > 0]
            rest = [i for i, r in enumerate(rows) if r[flag] == 0]
            samples = []
            for label, idx in ((f"local samples, {len(rest)} problems without flag changes", rest),
                               ("local samples, " + ", ".join(problems[i] for i in hit) + " (flag changes)", hit)):
                if idx:
                    samples.append((label, list(np.mean([rows[i] for i in idx], axis=0))))
        by_feature.append((domain, title, data["feature_names"], samples, shown))

    w_star = np.array(data["w_star"])
    k_last = str(ks[-1])
    if "pi_loc" in data["methods"]:
        w_learned = np.array(data["methods"]["pi_loc"][k_last]["weights_last_run"])
        fig, ax = plt.subplots(figsize=(11, 3.5))
        x = np.arange(len(w_star))
        ax.bar(x - 0.2, w_star / max(np.abs(w_star).max(), 1e-12), width=0.4, label="w* (scaled to max 1)")
        ax.bar(x + 0.2, w_learned / max(np.abs(w_learned).max(), 1e-12), width=0.4, label=f"PI LOC, K = {k_last}")
        if domain == "ik":
            groups = [(0, "joint limits"), (14, "manip."), (15, "occl."), (17, "elbow x"), (27, "elbow z"),
                      (37, "joint gaussians")]
            for start, name in groups:
                ax.axvline(start - 0.5, color="0.8", lw=0.8)
                ax.text(start, ax.get_ylim()[1] * 0.9, name, fontsize=8)
        else:
            ax.set_xticks(x)
            ax.set_xticklabels(data["feature_names"], rotation=90, fontsize=7)
        ax.set_xlabel("feature")
        ax.set_ylabel("weight / max |weight|")
        ax.legend(loc="lower right")
        fig.tight_layout()
        name = "irl_ik_weights.png" if domain == "ik" else "irl_trajectory_weights.png"
        fig.savefig(out / name, dpi=130)
        print("wrote", out / name)

if ess_curves:
    fig, ax = plt.subplots(figsize=(6, 4))
    for title, ks, ess in ess_curves:
        ax.plot(ks, ess, marker="o", label=title)
    ax.plot([1, 100], [1, 100], color="0.7", lw=0.8, ls="--", label="all samples count")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("samples per demonstration K")
    ax.set_ylabel("RelEnt: median effective sample size")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "irl_relent_ess.png", dpi=130)
    print("wrote", out / "irl_relent_ess.png")

if by_feature:
    fig, axes = plt.subplots(1, len(by_feature), figsize=(6 * len(by_feature), 4), squeeze=False)
    for ax, (domain, title, names, samples, shown) in zip(axes[0], by_feature):
        groups = []
        for n in names:
            if group_of(domain, n) not in groups:
                groups.append(group_of(domain, n))

        def share(values):
            per = np.array([sum(v for n, v in zip(names, values) if group_of(domain, n) == g) for g in groups])
            total = np.abs(per).sum()
            return per / total if total > 0 else per

        series = samples + list(shown.items())
        width = 0.8 / len(series)
        x = np.arange(len(groups))
        for i, (label, values) in enumerate(series):
            ax.bar(x + (i - (len(series) - 1) / 2) * width, share(values), width=width, label=label)
        ax.set_xticks(x)
        ax.set_xticklabels(groups, rotation=30, fontsize=8)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_ylabel("share of the total (signed)")
        ax.set_title(title)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "irl_cost_by_feature.png", dpi=130)
    print("wrote", out / "irl_cost_by_feature.png")
