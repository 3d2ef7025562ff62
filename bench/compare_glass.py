#!/usr/bin/python3
"""facet against Blender 3.4 Cycles on clear glass spheres (issue 13's comparison).

    /usr/bin/python3 bench/compare_glass.py [--facet build/release/facet] [--blender blender]
        [--env ../shared/data/env/museum.exr | --env uniform] [--size 192] [--spp 256] [--cycles-spp 256]
        [--out build/compare_glass] [--walk] [--no-cycles] [--absorbing]

The scene (bench/glass_cycles.py says it for Cycles): 3 x 3 clear glass spheres, rows ior 1.1,
1.5, 2.4, columns roughness 0, 0.3, 0.6, under the environment map, camera at (0, 0, 6), 40
degrees. facet renders it twice (seeds 1 and 2: the noise floor), Cycles once. For each sphere,
the mean radiance over the pixels whose centre ray hits the sphere within 0.9 of its radius, in
both renderers, their ratio, and facet's seed-to-seed difference. With --walk, a third image:
facet with `--glass-walk` (the microfacet random walk of Heitz et al. 2016 sampling the glass,
BRDF sampling only, the reference for rough glass) and both renderers' ratios to it. Prints a
Markdown table; writes the images under --out. Needs Debian's blender (not with --no-cycles) and
python3-numpy.

With --absorbing the rows are coloured glass of ior 1.5 absorbing by Beer-Lambert inside (facet's
`attenuationColor` c after `attenuationDistance` d, sigma = -ln(c)/d; Cycles' Volume Absorption,
whose coefficient is (1 - colour) x density: density max(sigma), colour 1 - sigma/density):
amber c = (0.9, 0.5, 0.2) at d = 0.8 (the sphere's diameter) and at d = 0.2, and blue-green
c = (0.3, 0.7, 0.9) at d = 0.8.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_gltf import read_pfm  # noqa: E402  (the same PFM reader)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "data")
IORS = (1.1, 1.5, 2.4)
ROUGHNESS = (0.0, 0.3, 0.6)
ABSORBING = (((0.9, 0.5, 0.2), 0.8), ((0.9, 0.5, 0.2), 0.2), ((0.3, 0.7, 0.9), 0.8))  # (c, d) per row, ior 1.5


def sphere_masks(size, fov_deg, cam_z, centres, radius, height=None):
    """Pixels whose centre ray (perspective, `size` wide, `height` high, square by default;
    fov_deg the vertical field of view) hits each sphere within 0.9 radius."""
    height = height or size
    t = math.tan(math.radians(fov_deg) / 2)
    ys, xs = np.mgrid[0:height, 0:size]
    dx = ((xs + 0.5) / size * 2 - 1) * t * size / height
    dy = (1 - (ys + 0.5) / height * 2) * t
    d = np.stack([dx, dy, -np.ones_like(dx)], axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    o = np.array([0.0, 0.0, cam_z])
    masks = []
    for c in centres:
        oc = o - np.array(c)
        b = d @ oc
        cc = oc @ oc - (0.9 * radius) ** 2
        masks.append(b * b - cc > 0)
    return masks


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--env", default=os.path.join(SHARED, "env", "museum.exr"), help="a map, or 'uniform' (the white furnace)")
    ap.add_argument("--size", type=int, default=192)
    ap.add_argument("--spp", type=int, default=256)
    ap.add_argument("--cycles-spp", type=int, default=256)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "compare_glass"))
    ap.add_argument("--lambert", action="store_true", help="white Lambertian spheres: checks that both see the same light")
    ap.add_argument("--walk", action="store_true", help="also render the random-walk reference (facet --glass-walk)")
    ap.add_argument("--walk-spp", type=int, default=0, help="its samples per pixel (default: 4 x --spp)")
    ap.add_argument("--no-cycles", action="store_true", help="facet and the walk only")
    ap.add_argument("--absorbing", action="store_true", help="rows of absorbing coloured glass (ior 1.5) instead")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    env = args.env if args.env == "uniform" else os.path.abspath(args.env)

    centres, materials, shapes = [], {}, []
    for row, ior in enumerate(IORS):
        for col, r in enumerate(ROUGHNESS):
            name = "glass_%d_%d" % (row, col)
            materials[name] = {"baseColor": [1, 1, 1], "model": "lambert"} if args.lambert else \
                {"baseColor": [1, 1, 1], "specTrans": 1, "roughness": r, "ior": ior}
            if args.absorbing:
                c, d = ABSORBING[row]
                materials[name].update({"ior": 1.5, "attenuationColor": list(c), "attenuationDistance": d})
            c = [col - 1.0, 1.0 - row, 0.0]
            centres.append(c)
            shapes.append({"type": "sphere", "center": c, "radius": 0.4, "material": name})
    scene = {"camera": {"position": [0, 0, 6], "lookAt": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
             "environment": {"type": "uniform", "color": [1, 1, 1]} if env == "uniform" else {"type": "map", "file": env},
             "render": {"width": args.size, "height": args.size, "spp": args.spp, "maxDepth": 64},
             "materials": materials, "shapes": shapes}
    sj = os.path.join(args.out, "glass.json")
    with open(sj, "w") as f:
        json.dump(scene, f, indent=1)
    facet = []
    for seed in (1, 2):
        out = os.path.join(args.out, "glass.facet%d.pfm" % seed)
        subprocess.run([args.facet, "render", sj, "-o", out, "-s", str(seed), "-q", "-j", str(args.threads)], check=True)
        facet.append(read_pfm(out))
    walk = None
    if args.walk:
        out = os.path.join(args.out, "glass.walk.pfm")
        subprocess.run([args.facet, "render", sj, "-o", out, "-s", "3", "-q", "-j", str(args.threads), "--glass-walk",
                        "--light-sampling", "brdf", "--spp", str(args.walk_spp or 4 * args.spp)], check=True)
        walk = read_pfm(out)
    cycles, t_cycles = None, 0.0
    if not args.no_cycles:
        cy = os.path.join(args.out, "glass.cycles.pfm")
        cmd = [args.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "-P", os.path.join(HERE, "glass_cycles.py"),
               "--", "--env", env, "--size", str(args.size), "--spp", str(args.cycles_spp), "--threads", str(args.threads), "--out", cy]
        if args.lambert:
            cmd.append("--lambert")
        if args.absorbing:
            cmd.append("--absorbing")
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("compare_glass: Blender failed:\n%s" % (r.stdout + r.stderr)[-3000:])
        t_cycles = float(re.search(r"CYCLES_RENDER_SECONDS (\S+)", r.stdout).group(1))
        cycles = read_pfm(cy)
    masks = sphere_masks(args.size, 40.0, 6.0, centres, 0.4)
    cols = ["ior", "roughness", "facet mean"]
    if cycles is not None:
        cols += ["Cycles mean", "facet/Cycles − 1"]
    if walk is not None:
        cols += ["walk mean", "facet/walk − 1"] + (["Cycles/walk − 1"] if cycles is not None else [])
    cols += ["facet seed 1/seed 2 − 1"]
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for k, m in enumerate(masks):
        a, b = facet[0][m].mean(), facet[1][m].mean()
        label = "%g" % IORS[k // 3] if not args.absorbing else "1.5, c %s d %g" % ("/".join("%g" % x for x in ABSORBING[k // 3][0]), ABSORBING[k // 3][1])
        row = [label, "%g" % ROUGHNESS[k % 3], "%.4f" % a]
        if cycles is not None:
            c = cycles[m].mean()
            row += ["%.4f" % c, "%+.1f %%" % (100 * (a / c - 1))]
        if walk is not None:
            wm = walk[m].mean()
            row += ["%.4f" % wm, "%+.1f %%" % (100 * (a / wm - 1))]
            if cycles is not None:
                row += ["%+.1f %%" % (100 * (c / wm - 1))]
        row += ["%+.1f %%" % (100 * (a / b - 1))]
        print("| " + " | ".join(row) + " |")
    bg = ~np.any(masks, axis=0)
    print("\nbackground (outside the spheres): facet %.4f%s" % (facet[0][bg].mean(),
          "" if cycles is None else ", Cycles %.4f; Cycles render %.1f s" % (cycles[bg].mean(), t_cycles)))

if __name__ == "__main__":
    main()
