#!/usr/bin/env python3
"""The viewer in a real browser: serves viewer/ and the given scene files on localhost, opens
each scene in headless Chromium at its first and last frames with a top view and the followed
body highlighted, and checks the screenshot: the canvas is not blank, and the followed body is
drawn where the scene file puts it at that frame (the centre of its shapes, projected here
from the JSON, against the centre of the magenta pixels). Exit 1 naming the failing check.

usage: check_viewer.py --chromium PATH --viewer DIR [--keep DIR] SCENE.json [SCENE.json ...]
"""
import argparse
import functools
import http.server
import json
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import threading

import numpy as np
from matplotlib import image

W, H = 640, 480


def rotate(q, v):
    w, x, y, z = q
    u = np.array([x, y, z])
    v = np.asarray(v, float)
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def body_centre(scene, frame):
    """World centre of the followed body's shapes at `frame` (mean of their centres)."""
    b = [i for i, body in enumerate(scene["bodies"]) if body["name"] == scene["follow"]]
    if not b:
        sys.exit(f"{scene['title']}: no body named {scene['follow']!r} to follow")
    b = b[0]
    f = scene["frames"][frame][7 * b: 7 * b + 7]
    p, q = np.array(f[:3]), f[3:]
    centres = [p + rotate(q, s["position"]) for s in scene["bodies"][b]["shapes"]]
    return np.mean(centres, axis=0)


def top_view(scene):
    """A rectangle of the canvas's aspect around every position the followed body takes."""
    c = np.array([body_centre(scene, k)[:2] for k in range(len(scene["frames"]))])
    lo, hi = c.min(axis=0) - 0.3, c.max(axis=0) + 0.3
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    half = np.maximum(half, [half[1] * W / H, half[0] * H / W])
    return mid[0] - half[0], mid[0] + half[0], mid[1] - half[1], mid[1] + half[1]


def chromium(binary, url, out_png, profile, dom=True):
    """Screenshot of `url` into out_png; with dom, the page's status (state, text) first."""
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
             "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update",
             "--disable-sync", f"--user-data-dir={profile}", f"--window-size={W},{H}", "--hide-scrollbars",
             "--virtual-time-budget=20000"]
    state = ("ready", "")
    if dom:
        text = subprocess.run([binary, *flags, "--dump-dom", url], capture_output=True, text=True, timeout=120).stdout
        m = re.search(r'id="status" data-state="(\w+)">([^<]*)<', text)
        state = (m.group(1), m.group(2)) if m else ("missing", text[-300:])
    subprocess.run([binary, *flags, f"--screenshot={out_png}", url], capture_output=True, timeout=120, check=True)
    return state


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--chromium", required=True)
    ap.add_argument("--viewer", required=True)
    ap.add_argument("--keep", help="copy the screenshots into this folder")
    ap.add_argument("scenes", nargs="+")
    a = ap.parse_args()
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp) / "site"
        (root / "scenes").mkdir(parents=True)
        os.symlink(pathlib.Path(a.viewer).resolve(), root / "viewer")
        for s in a.scenes:
            os.symlink(pathlib.Path(s).resolve(), root / "scenes" / pathlib.Path(s).name)
        handler = functools.partial(type("Quiet", (http.server.SimpleHTTPRequestHandler,),
                                         {"log_message": lambda *args: None}), directory=str(root))
        server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
        threading.Thread(target=server.serve_forever, daemon=True).start()
        port = server.server_address[1]
        for s in a.scenes:
            name = pathlib.Path(s).name
            scene = json.loads(pathlib.Path(s).read_text())
            n = len(scene["frames"])
            if n == 0:
                failures.append(f"{name}: no frames")
                continue
            x0, x1, y0, y1 = top_view(scene)
            for k in sorted({0, n - 1}):
                url = (f"http://127.0.0.1:{port}/viewer/index.html?scene=../scenes/{name}&frame={k}"
                       f"&top={x0:.5f},{x1:.5f},{y0:.5f},{y1:.5f}&highlight=1&test=1")
                png = pathlib.Path(tmp) / f"{name}.{k}.png"
                state, text = chromium(a.chromium, url, png, pathlib.Path(tmp) / "profile", dom=k == 0)
                if state != "ready":
                    failures.append(f"{name} frame {k}: page status {state}: {text}")
                    continue
                img = image.imread(str(png))[:, :, :3]
                if img.shape[:2] != (H, W):
                    failures.append(f"{name} frame {k}: screenshot {img.shape[:2]}, expected {(H, W)}")
                    continue
                drawn = np.any(np.abs(img - 1.0) > 0.02, axis=2).mean()
                colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
                magenta = (img[:, :, 0] > 0.95) & (img[:, :, 1] < 0.05) & (img[:, :, 2] > 0.95)
                c = body_centre(scene, k)
                want = np.array([(c[0] - x0) / (x1 - x0) * W, (y1 - c[1]) / (y1 - y0) * H])
                rows, cols = np.nonzero(magenta)
                got = np.array([cols.mean() + 0.5, rows.mean() + 0.5]) if len(rows) else np.array([math.nan] * 2)
                extent = max(cols.max() - cols.min(), rows.max() - rows.min()) if len(rows) else 0
                err = float(np.hypot(*(got - want)))
                line = (f"{name} frame {k}/{n - 1}: {100 * drawn:.1f}% drawn, {colours} colours; "
                        f"'{scene['follow']}' at ({got[0]:.1f}, {got[1]:.1f}) px, JSON ({want[0]:.1f}, {want[1]:.1f}), "
                        f"off by {err:.1f} px ({magenta.sum()} px)")
                print(line)
                if a.keep:
                    pathlib.Path(a.keep).mkdir(parents=True, exist_ok=True)
                    shutil.copy(png, pathlib.Path(a.keep) / png.name)
                if drawn < 0.02 or colours < 3:
                    failures.append(f"{line}: the canvas is blank")
                if magenta.sum() < 4 or not err <= max(4.0, 0.25 * extent):
                    failures.append(f"{line}: the followed body is not where the JSON puts it")
        server.shutdown()
    for f in failures:
        print("FAIL:", f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
