#!/usr/bin/env python3
"""Walks motif_quadruped_plan over every terrain class with several planner set-ups and
prints a markdown table of the outcomes (goal / where it stopped), the per-step planning p95,
and the swing legs colliding before and after CHOMP (exact capsule check on the 1 mm map;
in brackets, those with a fixed end configuration in contact). Writes OUT/walk_table.json.
Usage: quadruped_walk_table.py BIN OUT [--seed S] [--model FILE]"""
import json
import pathlib
import subprocess
import sys

CLASSES = ["flat", "gap", "barrier", "rocks", "sloped_rocks", "round_rocks", "logs", "large_steps", "wavy_dunes",
           "small_steps", "mixed_steps"]

args = sys.argv[1:]
if len(args) < 2:
    sys.exit(__doc__)
exe, out = pathlib.Path(args[0]), pathlib.Path(args[1])
seed = args[args.index("--seed") + 1] if "--seed" in args else "3"
model = args[args.index("--model") + 1] if "--model" in args else "docs/figures/foothold_model.txt"
setups = [("expert, greedy", ["--scorer", "expert"]),
          ("learned, greedy", ["--scorer", "learned", "--model", model]),
          ("learned, ARA*", ["--scorer", "learned", "--model", model, "--footsteps", "ara"])]
rows, table = [], {}
for t in CLASSES:
    row = [t.replace("_", " ")]
    for name, flags in setups:
        d = out / f"walk_{t}_{name.replace(', ', '_').replace('*', 'star')}"
        d.mkdir(parents=True, exist_ok=True)
        subprocess.run([str(exe), "--terrain", t, "--seed", seed, "--out", str(d)] + flags,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        s = json.loads((d / "plan.json").read_text())["summary"]
        table[f"{t}/{name}"] = s
        what = "goal" if s["outcome"] == "goal" else f"{s['outcome'].replace('_', ' ')} at {s['distance_m']:.2f} m"
        row.append(f"{what}, {s['steps']} | {s['planning_ms_per_step']['p95']:.0f} | "
                   f"{s['swing_legs_colliding_before_chomp']} / {s['swings_colliding_after_chomp']} "
                   f"({s['swings_with_an_end_configuration_in_contact']})")
    rows.append(row)
    print(t, "done", file=sys.stderr)
head = "| terrain | " + " | ".join(f"{n}: outcome, steps | p95 ms | legs colliding before / after CHOMP (ends in contact)"
                                     for n, _ in setups) + " |"
print(head)
print("|---" * (1 + 3 * len(setups)) + "|")
for r in rows:
    print("| " + " | ".join(r) + " |")
tot = {n: [0, 0, 0, 0] for n, _ in setups}
for k, s in table.items():
    n = k.split("/", 1)[1]
    tot[n][0] += s["steps"]
    tot[n][1] += s["swings_colliding_after_chomp"]
    tot[n][2] += s["swings_with_an_end_configuration_in_contact"]
    tot[n][3] += s["swing_legs_colliding_before_chomp"]
for n, (steps, after, ends, before) in tot.items():
    print(f"{n}: {steps} swings, colliding before CHOMP {before}, after {after} "
          f"({100 * (steps - after) / max(steps, 1):.1f}% collision-free; {ends} with an end configuration in contact)")
(out / "walk_table.json").write_text(json.dumps({"seed": seed, "walks": table, "totals": tot}, indent=1))
