#!/usr/bin/python3
"""The renderer benchmark: facet and Blender 3.4 Cycles on the same scenes, timed in the same run on
the same cores (issue 19).

    /usr/bin/python3 bench/render_bench.py [--scene grid|default|helmet|large ...] [--facet build/release/facet]
        [--blender blender] [--threads N] [--spp 64] [--ref-factor 16] [--repeats 3]
        [--pairing MODEL] [--no-scaling] [--out build/bench]

The scenes, each with its Cycles twin:
  grid     facet's `--builtin furnace` (5 x 5 spheres, metallic x roughness, a white furnace), 256 x 256;
           bench/grid_cycles.py
  default  facet's built-in default scene (21 spheres, glass, a floor, an emissive panel: triangle-light
           NEE, the procedural sky), 256 x 144; bench/default_cycles.py (its header says what differs)
  helmet   DamagedHelmet.glb under museum.exr (textures, normal maps, an importance-sampled map),
           192 x 192, facet's own framing; bench/gltf_cycles.py (skipped without ../shared/data)
  large    bench/make_large_scene.py's 6.7 M triangles drawn (5.1 M unique terrain triangles, a
           16 k-triangle sphere instanced 100 times) under museum.exr (a white furnace without it),
           192 x 192; bench/gltf_cycles.py. Also: load and setup (BVH) time, peak RSS per triangle,
           and bench/trace_bench's rays/s of facet's Accel against raw Embree rtcIntersect1.
Two like-for-like pairings on each (the same physics in both): facet `--model disney2012` against
Cycles' Principled "GGX" (single scattering), and facet `principled` against "MULTI_GGX" (multiple
scattering); the default scene has glass, which disney2012 does not model, so it has the second
only. For each: render time at equal samples per pixel (Cycles: the render call only, not
Blender's start or import; facet: the whole render including its BVH, not the file's load), the
speed ratio, each renderer's MSE against its own converged reference (the mean of two renders of
ref-factor x the samples, seeds 7 and 8), their ratio, and the efficiency ratio 1/(MSE x time),
facet over Cycles (the goal is 2). The reference's own noise adds the same 1/(2 ref-factor) to both
MSEs: the ratios do not depend on it. Beside each, the same from the references: the variance per
sample from their difference (E|A - B|^2 = 2 var / n), which rests on 2 x ref-factor times the
samples and so sees the rare fireflies of a heavy-tailed estimator that one timed image may miss
(Cycles' MULTI_GGX has them on the grid: docs/renderer.md).
Then facet's thread scaling: camera samples/s over the passes (setup excluded) with all threads
against one (the goal for two threads is 1.9). Needs Debian's blender and python3-numpy; prints a
one-line reason and exits 2 without them.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    sys.exit("render_bench: needs numpy (apt-get install python3-numpy; run it with /usr/bin/python3)")

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from compare_gltf import facet_camera, read_pfm  # noqa: E402  (the camera from --info; PFM, top row first)
from make_large_scene import CAMERA  # noqa: E402
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "data")
MUSEUM = os.path.join(SHARED, "env", "museum.exr")
HELMET = os.path.join(SHARED, "gltf", "DamagedHelmet.glb")


def mse(a, b):
    return float(np.mean((a - b) ** 2))


def run(cmd, what):
    """Runs cmd; returns (stdout, stderr)."""
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("render_bench: %s failed (exit %d): %s" % (what, r.returncode, (r.stderr.strip().splitlines() or ["?"])[-1]))
    return r.stdout, r.stderr


def facet_rss(cmd):
    """The peak resident set of one facet run (os.wait4 gives that process's own rusage)."""
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit("render_bench: %s failed" % " ".join(cmd))
    return usage.ru_maxrss * 1024


class Scene:
    """One benchmark scene: how facet and Cycles render it."""

    def __init__(self, name, width, height, facet_args, cycles_script, cycles_args, note="", glass=False):
        self.name, self.width, self.height, self.glass = name, width, height, glass
        self.facet_args, self.cycles_script, self.cycles_args, self.note = facet_args, cycles_script, cycles_args, note


def facet_camera_dict(facet, asset):
    """facet's own framing of asset (`facet render --info`), as a JSON scene's camera."""
    fov, pos, look, up = facet_camera(facet, asset)
    return {"fov": fov, "position": pos, "lookAt": look, "up": up}


def gltf_scene(args, name, asset, camera, env, size, note):
    """A facet JSON scene putting asset under env with camera, and the matching gltf_cycles.py arguments."""
    scene = {"camera": camera, "environment": {"type": "map", "file": env} if env != "uniform" else {"type": "uniform", "color": [1, 1, 1]},
             "shapes": [{"type": "gltf", "file": os.path.abspath(asset)}]}
    path = os.path.join(args.out, name + ".json")
    with open(path, "w") as f:
        json.dump(scene, f)
    cy = ["--gltf", os.path.abspath(asset), "--env", env, "--camera", *map(str, camera["position"] + camera["lookAt"] + camera["up"]),
          "--fov", str(camera["fov"]), "--width", str(size), "--height", str(size)]
    return Scene(name, size, size, [path], "gltf_cycles.py", cy, note)


def make_scenes(args):
    scenes = {
        "grid": Scene("grid", 256, 256, ["--builtin", "furnace"], "grid_cycles.py", ["--size", "256"]),
        "default": Scene("default", 256, 144, ["--builtin", "default"], "default_cycles.py", ["--width", "256", "--height", "144"],
                         "Cycles' subsurface sphere is diffuse (bench/default_cycles.py)", glass=True),
    }
    env = MUSEUM if os.path.exists(MUSEUM) else "uniform"
    if os.path.exists(HELMET) and os.path.exists(MUSEUM):
        scenes["helmet"] = gltf_scene(args, "helmet", HELMET, facet_camera_dict(args.facet, HELMET), MUSEUM, 192, "")
    if "large" in args.scene:
        glb = os.path.join(args.out, "large.glb")
        if not os.path.exists(glb):
            subprocess.run([sys.executable, os.path.join(HERE, "make_large_scene.py"), "--out", glb], check=True, stdout=subprocess.DEVNULL)
        scenes["large"] = gltf_scene(args, "large", glb, dict(CAMERA), env, 192, "under %s" % os.path.basename(env))
    return scenes


def run_facet(args, sc, spp, out, seed=1, model="principled", threads=None):
    cmd = [args.facet, "render", *sc.facet_args, "--width", str(sc.width), "--height", str(sc.height), "--spp", str(spp),
           "--max-depth", "64", "--filter", "box", "--seed", str(seed), "--model", model, "--out", out]
    threads = args.threads if threads is None else threads
    if threads:
        cmd += ["--threads", str(threads)]
    out_text, err = run(cmd, "facet on " + sc.name)
    m = re.search(r"in ([0-9.]+) s: ([0-9.e+]+) camera samples/s, ([0-9.e+]+) rays/s \(setup ([0-9.]+) s\)", out_text)
    load = re.search(r"loaded .* in ([0-9.]+) s", err)
    return {"time": float(m.group(1)), "cs": float(m.group(2)), "rays": float(m.group(3)), "setup": float(m.group(4)),
            "load": float(load.group(1)) if load else 0.0, "cmd": cmd}


def run_cycles(args, sc, spp, out, seed=1, distribution="GGX"):
    cmd = [args.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "-P", os.path.join(HERE, sc.cycles_script), "--",
           *sc.cycles_args, "--spp", str(spp), "--out", out, "--seed", str(seed), "--distribution", distribution]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    out_text, _ = run(cmd, "Blender on " + sc.name)
    return float(re.search(r"CYCLES_RENDER_SECONDS ([0-9.]+)", out_text).group(1))


# The like-for-like pairings (issue 19): the same physics in both renderers.
PAIRINGS = (("disney2012", "GGX", "single-scattering GGX"), ("principled", "MULTI_GGX", "multiple scattering"))


def bench_scene(args, sc):
    o = lambda name: os.path.join(args.out, "%s_%s" % (sc.name, name))
    pixels = sc.width * sc.height
    ref_spp = args.spp * args.ref_factor
    print("\n== %s: %dx%d, %d spp, max depth 64, box filter, %d threads; references %d spp%s"
          % (sc.name, sc.width, sc.height, args.spp, args.threads or os.cpu_count(), ref_spp, ("; " + sc.note) if sc.note else ""))
    rows = []
    for model, dist, what in PAIRINGS:
        if args.pairing and model not in args.pairing:
            continue
        if sc.glass and model == "disney2012":
            print("%s: n/a (the scene has glass; disney2012 has no transmission, a transmissive material is an error there)" % what)
            rows.append((sc.name, model, dist, None, None, None, None, None))
            continue
        ft, ct = [], []
        for _ in range(args.repeats):  # interleaved, so that both see the same machine; the best counts
            ft.append(run_facet(args, sc, args.spp, o("facet_%s.pfm" % model), model=model))
            ct.append(run_cycles(args, sc, args.spp, o("cycles_%s.pfm" % dist), distribution=dist))
        f = min(ft, key=lambda r: r["time"])
        c_time = min(ct)
        # Two independent references per renderer (seeds 7 and 8): their mean is the reference
        # the timed image is measured against, and their difference estimates the variance per
        # sample from 2 x ref_spp samples a pixel, E|A - B|^2 = 2 var / ref_spp, which a heavy tail
        # (rare fireflies a single 64-spp image seldom shows) cannot hide from as easily.
        refs = {}
        for who, render, name in (("facet", lambda spp, out, seed: run_facet(args, sc, spp, out, seed=seed, model=model), model),
                                  ("cycles", lambda spp, out, seed: run_cycles(args, sc, spp, out, seed=seed, distribution=dist), dist)):
            pair = []
            for seed in (7, 8):
                render(ref_spp, o("%s_%s_ref%d.pfm" % (who, name, seed)), seed)
                pair.append(read_pfm(o("%s_%s_ref%d.pfm" % (who, name, seed))))
            refs[who] = (0.5 * (pair[0] + pair[1]), ref_spp * mse(pair[0], pair[1]) / 2 / args.spp)
        (fr, var_f), (cr, var_c) = refs["facet"], refs["cycles"]
        mse_f = mse(read_pfm(o("facet_%s.pfm" % model)), fr)
        mse_c = mse(read_pfm(o("cycles_%s.pfm" % dist)), cr)
        eff = (mse_c * c_time) / (mse_f * f["time"])
        eff_var = (var_c * c_time) / (var_f * f["time"])
        print("%s: facet --model %s vs Cycles %s" % (what, model, dist))
        print("  facet : %.3f s (setup %.2f s)  %.3g camera samples/s  %.3g rays/s   MSE %.3g (from the references %.3g)   mean %.4f"
              % (f["time"], f["setup"], f["cs"], f["rays"], mse_f, var_f, float(np.mean(fr))))
        print("  Cycles: %.3f s              %.3g camera samples/s                 MSE %.3g (from the references %.3g)   mean %.4f"
              % (c_time, pixels * args.spp / c_time, mse_c, var_c, float(np.mean(cr))))
        print("  speed %.2fx; MSE at equal spp, facet / Cycles %.2f (from the references %.2f); efficiency facet / Cycles %.2fx "
              "(from the references %.2fx; goal >= 2)" % (c_time / f["time"], mse_f / mse_c, var_f / var_c, eff, eff_var))
        rows.append((sc.name, model, dist, c_time / f["time"], mse_f / mse_c, eff, var_f / var_c, eff_var))
        last = f
    scaling = None
    if not args.no_scaling:
        cores = args.threads or os.cpu_count()
        one = min((run_facet(args, sc, args.spp, o("scaling.pfm"), threads=1) for _ in range(2)), key=lambda r: r["time"])
        alln = min((run_facet(args, sc, args.spp, o("scaling.pfm"), threads=cores) for _ in range(2)), key=lambda r: r["time"])
        scaling = (cores, alln["cs"] / one["cs"], one["time"] / alln["time"])
        print("thread scaling (principled): %d threads / 1: %.2fx camera samples/s over the passes; whole render %.2fx (with setup)"
              % scaling)
    if sc.name == "large" and rows and rows[-1][3] is not None:
        rss = facet_rss(last["cmd"])
        tb = os.path.join(os.path.dirname(args.facet), "bench", "trace_bench")
        drawn = 0
        info = subprocess.run([args.facet, "render", "--info", sc.facet_args[0]], capture_output=True, text=True).stdout
        m = re.search(r"([0-9]+) triangles", info)
        if m:
            drawn = int(m.group(1))
        print("large: load %.2f s, setup (BVH, lights) %.2f s, peak RSS %.0f MB (%.0f bytes per triangle drawn: %s)"
              % (last["load"], last["setup"], rss / 2**20, rss / max(drawn, 1), drawn or "?"))
        if os.path.exists(tb):
            r = subprocess.run([tb, sc.facet_args[0], "--size", "256", "--spp", "4"], capture_output=True, text=True)
            print("  " + "\n  ".join(r.stdout.strip().splitlines()[:-1]))
            m = re.search(r"raw_rays_per_s (\S+)", r.stdout)
            if m:
                raw = float(m.group(1))
                one_rays = run_facet(args, sc, args.spp, o("scaling.pfm"), threads=1)["rays"]
                print("  facet's renderer, one thread: %.3g rays/s = %.0f %% of raw rtcIntersect1 (shading, sampling and film included)"
                      % (one_rays, 100 * one_rays / raw))
    return rows, scaling


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", action="append", choices=["grid", "default", "helmet", "large"], help="repeatable; default all")
    ap.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--threads", type=int, default=0, help="0: all cores (both renderers)")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-factor", type=int, default=16, help="reference renders use this many times --spp")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs of each renderer (the best counts)")
    ap.add_argument("--pairing", choices=[p[0] for p in PAIRINGS], action="append",
                    help="only this pairing (by facet's model; repeatable); default both")
    ap.add_argument("--no-scaling", action="store_true", help="skip the thread-scaling runs")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bench"))
    args = ap.parse_args()
    if not shutil.which(args.blender):
        print("render_bench: '%s' not found (install the Debian package blender)" % args.blender, file=sys.stderr)
        return 2
    if not os.path.exists(args.facet):
        print("render_bench: %s not found (scripts/build.sh release)" % args.facet, file=sys.stderr)
        return 2
    args.facet = os.path.abspath(args.facet)
    os.makedirs(args.out, exist_ok=True)
    args.scene = args.scene or ["grid", "default", "helmet", "large"]
    scenes = make_scenes(args)
    rows, scal = [], []
    for name in args.scene:
        if name not in scenes:
            print("\n== %s: skipped (../shared/data absent)" % name)
            continue
        r, s = bench_scene(args, scenes[name])
        rows += r
        if s:
            scal.append((name, s))
    print("\n| scene | pairing (same physics) | speed at equal spp | MSE at equal spp, facet / Cycles: image (references) "
          "| efficiency facet / Cycles: image (references) |")
    print("|---|---|---|---|---|")
    for name, model, dist, sp, mr, eff, vr, ev in rows:
        if sp is None:
            print("| %s | facet `%s` vs Cycles %s | n/a (glass) | | |" % (name, model, dist))
        else:
            print("| %s | facet `%s` vs Cycles %s | %.2fx | %.2f (%.2f) | %.2fx (%.2fx) |" % (name, model, dist, sp, mr, vr, eff, ev))
    if scal:
        print("\n| scene | threads | camera samples/s vs 1 thread (passes) | whole render vs 1 thread |")
        print("|---|---|---|---|")
        for name, (n, cs, whole) in scal:
            print("| %s | %d | %.2fx | %.2fx |" % (name, n, cs, whole))
    return 0


if __name__ == "__main__":
    sys.exit(main())
