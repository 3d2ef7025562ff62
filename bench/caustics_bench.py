#!/usr/bin/python3
"""Shadow caustics' efficiency (docs/renderer.md, "Shadow caustics"): each scene rendered with
--shadow-caustics off and with the mode that joins its lights (delta for a point light, all for an
area light), two seeds each; σ² from the two seeds' difference (E|A − B|² = 2σ², no reference
whose own noise would count), the render time (the best of --repeats), and the efficiency
1/(σ²·t) of the mode against off. Scenes: scenes/caustics.json (a point light: off renders its
caustic only where next-event estimation at the glass's α 0.001 lobe meets the light — rare,
enormous samples), the same balls under a 0.4-wide square light of the same power, and the
built-in default scene.

  /usr/bin/python3 bench/caustics_bench.py [--facet build/release/facet] [--spp 64] [--repeats 1] [--cycles]

--cycles adds Blender 3.4 Cycles' shadow caustics (MNEE) off and on for the default scene at
256 x 144 (bench/default_cycles.py --area-light: Cycles joins light objects only, so the panel is
an Area light there, in both runs), beside facet's off and all at the same size.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4").reshape(h, w, 3)
    return data[::-1].astype(np.float64)


def render(args, scene, mode, seed, out):
    cmd = [args.facet, "render", *scene, "--shadow-caustics", mode, "--seed", str(seed), "--spp", str(args.spp), "--out", out, "-q"]
    best = None
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True)
        t = time.perf_counter() - t0
        best = t if best is None else min(best, t)
    return read_pfm(out), best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--cycles", action="store_true", help="also Blender Cycles' shadow caustics on the default scene")
    ap.add_argument("--blender", default="blender")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="facet-caustics-")
    point = os.path.join(ROOT, "scenes", "caustics.json")
    area = json.load(open(point))
    light = area.pop("lights")[0]
    h = 0.2  # half the side of the square (the rectangle's u and v are half-extents)
    radiance = [4 * c / (2 * (2 * h) ** 2) for c in light["intensity"]]  # two-sided: 2πLA = 4πI
    area["materials"]["light"] = {"baseColor": [0, 0, 0], "specular": 0, "emission": radiance}
    area["shapes"].append({"type": "rectangle", "center": light["position"], "u": [h, 0, 0], "v": [0, 0, h], "material": "light"})
    area_path = os.path.join(tmp, "caustics-area.json")
    json.dump(area, open(area_path, "w"))
    scenes = [("caustics.json (point light)", [point], "delta"), ("caustics.json, a square light", [area_path], "all"),
              ("default scene (400 x 225)", ["--builtin", "default", "--width", "400", "--height", "225"], "all")]
    print("| scene | mode | σ² off | σ² mode | time off | time mode | efficiency mode/off |")
    print("|---|---|---|---|---|---|---|")
    for name, scene, mode in scenes:
        res = {}
        for m in ("off", mode):
            a, ta = render(args, scene, m, 1, os.path.join(tmp, "a.pfm"))
            b, tb = render(args, scene, m, 2, os.path.join(tmp, "b.pfm"))
            res[m] = (float(((a - b) ** 2).mean() / 2), 0.5 * (ta + tb))
        (v0, t0), (v1, t1) = res["off"], res[mode]
        print("| %s | %s | %.4g | %.4g | %.2f s | %.2f s | %.2fx |" % (name, mode, v0, v1, t0, t1, (v0 * t0) / (v1 * t1)))
    if args.cycles:
        small = ["--builtin", "default", "--width", "256", "--height", "144"]
        res = {}
        for m in ("off", "all"):
            a, ta = render(args, small, m, 1, os.path.join(tmp, "a.pfm"))
            b, tb = render(args, small, m, 2, os.path.join(tmp, "b.pfm"))
            res[m] = (float(((a - b) ** 2).mean() / 2), 0.5 * (ta + tb))
        (v0, t0), (v1, t1) = res["off"], res["all"]
        print("| default scene, 256 x 144: facet | all | %.4g | %.4g | %.2f s | %.2f s | %.2fx |" % (v0, v1, t0, t1, (v0 * t0) / (v1 * t1)))
        cres = {}
        for on in (False, True):
            imgs, times = [], []
            for seed in (1, 2):
                out = os.path.join(tmp, "cycles-%d.pfm" % seed)
                cmd = [args.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "-P",
                       os.path.join(ROOT, "bench", "default_cycles.py"), "--", "--width", "256", "--height", "144", "--spp", str(args.spp),
                       "--seed", str(seed), "--distribution", "GGX", "--area-light", "--out", out] + (["--shadow-caustics"] if on else [])
                t0 = time.perf_counter()
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                times.append(time.perf_counter() - t0)
                imgs.append(read_pfm(out))
            cres[on] = (float(((imgs[0] - imgs[1]) ** 2).mean() / 2), sum(times) / 2)
        (v0, t0), (v1, t1) = cres[False], cres[True]
        print("| default scene, 256 x 144: Cycles (panel as an area light; time includes Blender's start) | shadow caustics on | "
              "%.4g | %.4g | %.2f s | %.2f s | %.2fx |" % (v0, v1, t0, t1, (v0 * t0) / (v1 * t1)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
