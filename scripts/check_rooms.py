#!/usr/bin/env python3
"""Checks the include rules between rooms of include/motif/ against the table in
docs/design.md ("Rooms and what each may include"). Exit 1 naming every broken rule."""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
design = (root / "docs" / "design.md").read_text()
section = design.split("## Rooms and what each may include", 1)
if len(section) < 2:
    sys.exit("docs/design.md has no section 'Rooms and what each may include'")
rules = {}
for line in section[1].splitlines():
    m = re.match(r"\|\s*`(\w+)/`\s*\|\s*([^|]*)\|", line)
    if m:
        rules[m.group(1)] = {r.strip(" `/") for r in m.group(2).split(",") if r.strip(" `/-")}
    elif rules and line.startswith("## "):
        break
if not rules:
    sys.exit("no rules parsed from docs/design.md")

include = root / "include" / "motif"
broken = []
rooms = sorted(p.name for p in include.iterdir() if p.is_dir())
for room in rooms:
    if room not in rules:
        broken.append(f"room {room}/ has no row in docs/design.md")
        continue
    for header in sorted((include / room).rglob("*.hpp")):
        for n, line in enumerate(header.read_text().splitlines(), 1):
            m = re.match(r'\s*#\s*include\s*[<"]motif/(\w+)/', line)
            if not m:
                if re.match(r'\s*#\s*include\s*<motif/', line):
                    broken.append(f"{header.relative_to(root)}:{n}: include motif headers with quotes")
                continue
            target = m.group(1)
            if target != room and target not in rules[room]:
                broken.append(f"{header.relative_to(root)}:{n}: {room}/ may not include {target}/")
            if "examples" in line or "expert" in line:
                broken.append(f"{header.relative_to(root)}:{n}: the library reaches into examples/")
for b in broken:
    print(b)
print(f"rooms: {len(rooms)} checked, {len(broken)} broken rules")
sys.exit(1 if broken else 0)
