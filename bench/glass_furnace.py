#!/usr/bin/python3
"""Issue 13's furnace table for the renderer, at sample counts a unit test cannot afford.

    /usr/bin/python3 bench/glass_furnace.py [--facet build/release/facet] [--spp 2048] [--seeds 4]
        [--out build/glass_furnace]

Fifteen clear glass spheres (base colour 1, specTrans 1), rows ior 1.1, 1.5, 2.4, columns
roughness 0, 0.25, 0.5, 0.75, 1, in a uniform white environment (radiance 1), max depth 1024,
rendered by `facet render` once per seed. A sphere that conserves energy vanishes: its pixels
read 1. For each sphere: the mean over its pixels (those whose centre ray hits it within 0.9 of
its radius) averaged over the seeds, and the standard error from the seeds' spread (independent
renders: honest even for the heavy-tailed paths that total internal reflection makes at ior 2.4,
where a per-pixel error would not be). Prints a Markdown table. Needs python3-numpy.

Render.WhiteFurnaceClearGlass checks the same scene at 96 spp (1 % up to roughness 0.5 at ior
2.4; the two roughest spheres there to 7 %, too heavy-tailed for a test's budget).
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_glass import sphere_masks  # noqa: E402  (the same sphere pixels)
from compare_gltf import read_pfm  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
IORS = (1.1, 1.5, 2.4)
ROUGHNESS = (0.0, 0.25, 0.5, 0.75, 1.0)
W, H, FOV, CAM_Z, RADIUS = 300, 200, 12.0, 6.0, 0.2


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    ap.add_argument("--spp", type=int, default=2048)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "glass_furnace"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    materials, shapes, centres = {}, [], []
    for row, ior in enumerate(IORS):
        for col, r in enumerate(ROUGHNESS):
            name = "glass_%d_%d" % (row, col)
            materials[name] = {"baseColor": [1, 1, 1], "specTrans": 1, "roughness": r, "ior": ior}
            c = [(col - 2) * 0.42, (1 - row) * 0.42, 0.0]
            centres.append(c)
            shapes.append({"type": "sphere", "center": c, "radius": RADIUS, "material": name})
    scene = {"camera": {"position": [0, 0, CAM_Z], "lookAt": [0, 0, 0], "up": [0, 1, 0], "fov": FOV},
             "environment": {"type": "uniform", "color": [1, 1, 1]},
             "render": {"width": W, "height": H, "spp": args.spp, "maxDepth": 1024},
             "materials": materials, "shapes": shapes}
    path = os.path.join(args.out, "glass_furnace.json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    ms = sphere_masks(W, FOV, CAM_Z, centres, RADIUS, height=H)
    means = []  # [seed][sphere]
    for seed in range(1, args.seeds + 1):
        out = os.path.join(args.out, "furnace.seed%d.pfm" % seed)
        subprocess.run([args.facet, "render", path, "-o", out, "-s", str(seed), "-q", "-j", str(args.threads)], check=True)
        img = read_pfm(out)[..., 1]
        means.append([float(img[m].mean()) for m in ms])
    means = np.array(means)
    print("Clear glass in a white furnace, %d spp x %d seeds (mean ± standard error over the seeds):\n" % (args.spp, args.seeds))
    print("| ior | " + " | ".join("r %g" % r for r in ROUGHNESS) + " |")
    print("|---|" + "---|" * len(ROUGHNESS))
    worst = 0.0
    for row, ior in enumerate(IORS):
        cells = []
        for col in range(len(ROUGHNESS)):
            v = means[:, row * len(ROUGHNESS) + col]
            m, se = v.mean(), v.std(ddof=1) / math.sqrt(len(v)) if len(v) > 1 else float("nan")
            worst = max(worst, abs(m - 1))
            cells.append("%.4f ± %.4f" % (m, se))
        print("| %g | " % ior + " | ".join(cells) + " |")
    print("\nlargest |mean - 1|: %.4f" % worst)


if __name__ == "__main__":
    main()
