#!/usr/bin/env python3
"""The renderer benchmark: the grid scene (facet's `--builtin grid`, the renderer issue's
benchmark) in facet and in Blender 3.4 Cycles, timed in the same run on the same cores.

    python3 bench/render_bench.py [--facet build/release/facet] [--blender blender] [--threads N]
                                  [--spp 64] [--ref-factor 16] [--repeats 3] [--pairing MODEL] [--out bench/out]

Two like-for-like pairings (the same physics in both): facet `--model disney2012` against Cycles'
Principled "GGX" (single scattering), and facet `principled` against "MULTI_GGX" (multiple
scattering). For each: render time at equal samples per pixel (Cycles: the render call only, not
Blender's start; facet: the whole render including its BVH), camera samples/s (and rays/s for
facet), the speed ratio, each renderer's MSE against its own converged reference (ref-factor x the
samples), their ratio, and the efficiency ratio 1/(MSE x time), facet over Cycles (the goal is 2).
Also each sphere's mean radiance in both, as a check that the two scenes agree. Needs the
Debian package `blender`; prints a one-line reason and exits 2 without it.
"""
import argparse
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF", path
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        n = w * h * 3
        data = struct.unpack(("<" if scale < 0 else ">") + "f" * n, f.read(4 * n))
    return w, h, data  # rows bottom-up


def rmse(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))


def rel_rmse(a, ref):
    """RMSE relative to the reference value (+0.01 against division by black pixels): the noise
    as a fraction of the signal, which does not favour the renderer whose image is darker."""
    return math.sqrt(sum(((x - r) / (abs(r) + 0.01)) ** 2 for x, r in zip(a, ref)) / len(a))


def sphere_means(w, h, px):
    """Mean green radiance inside each sphere's projected disk (shrunk to 90 %), top row first."""
    f = 1.0 / math.tan(math.radians(15))  # the camera at z = 10, 30 degree vertical field of view
    out = []
    for row in range(5):
        for col in range(5):
            cx, cy = col - 2.0, 2.0 - row
            # Project the centre; the disk radius is approximately 0.4 f / 10 in NDC.
            u, v = cx * f / 10.0, cy * f / 10.0
            r = 0.9 * 0.4 * f / math.sqrt(100 - 0.16)
            s, n = 0.0, 0
            for y in range(h):
                ny = (y + 0.5) / h * 2 - 1  # PFM rows run bottom-up
                for x in range(w):
                    nx = (x + 0.5) / w * 2 - 1
                    if (nx - u) ** 2 + (ny - v) ** 2 < r * r:
                        s += px[(y * w + x) * 3 + 1]
                        n += 1
            out.append(s / max(n, 1))
    return out


def run_facet(args, spp, out, seed=1, model="principled"):
    cmd = [args.facet, "render", "--builtin", "grid", "--width", "256", "--height", "256", "--spp", str(spp),
           "--max-depth", "64", "--filter", "box", "--seed", str(seed), "--model", model, "--out", out]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    m = re.search(r"in ([0-9.]+) s: ([0-9.e+]+) camera samples/s, ([0-9.e+]+) rays/s", r.stdout)
    return float(m.group(1)), float(m.group(2)), float(m.group(3))


def run_cycles(args, spp, out, seed=1, distribution="GGX"):
    cmd = [args.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "-P",
           os.path.join(HERE, "grid_cycles.py"), "--", "--spp", str(spp), "--out", out, "--seed", str(seed),
           "--distribution", distribution]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    m = re.search(r"CYCLES_RENDER_SECONDS ([0-9.]+)", r.stdout)
    if r.returncode != 0 or not m:
        sys.exit("render_bench: Blender failed: " + (r.stderr.strip().splitlines() or ["?"])[-1])
    return float(m.group(1))


# The like-for-like pairings (issue 19): the same physics in both renderers.
PAIRINGS = (("disney2012", "GGX", "single-scattering GGX"), ("principled", "MULTI_GGX", "multiple scattering"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--threads", type=int, default=0, help="0: all cores (both renderers)")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-factor", type=int, default=16, help="reference renders use this many times --spp")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs of each renderer (the best counts)")
    ap.add_argument("--pairing", choices=[p[0] for p in PAIRINGS], action="append",
                    help="only this pairing (by facet's model; repeatable); default both")
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    args = ap.parse_args()
    if not shutil.which(args.blender):
        print("render_bench: '%s' not found (install the Debian package blender)" % args.blender, file=sys.stderr)
        return 2
    if not os.path.exists(args.facet):
        print("render_bench: %s not found (scripts/build.sh release)" % args.facet, file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    o = lambda name: os.path.join(args.out, name)
    cores = args.threads or os.cpu_count()
    pixels = 256 * 256
    ref_spp = args.spp * args.ref_factor
    print("grid scene, 256x256, %d spp, max depth 64, box filter, %d threads; each renderer against its own %d-spp reference"
          % (args.spp, cores, ref_spp))
    rows = []
    for model, dist, what in PAIRINGS:
        if args.pairing and model not in args.pairing:
            continue
        # Equal samples: the best of a few runs each, interleaved so that both see the same machine.
        ft, ct = [], []
        for _ in range(args.repeats):
            ft.append(run_facet(args, args.spp, o("facet_%s.pfm" % model), model=model))
            ct.append(run_cycles(args, args.spp, o("cycles_%s.pfm" % dist), distribution=dist))
        f_time, f_cs, f_rays = min(ft)
        c_time = min(ct)
        run_facet(args, ref_spp, o("facet_%s_ref.pfm" % model), seed=7, model=model)
        run_cycles(args, ref_spp, o("cycles_%s_ref.pfm" % dist), seed=7, distribution=dist)
        _, _, fr = read_pfm(o("facet_%s_ref.pfm" % model))
        _, _, cr = read_pfm(o("cycles_%s_ref.pfm" % dist))
        _, _, fe = read_pfm(o("facet_%s.pfm" % model))
        _, _, ce = read_pfm(o("cycles_%s.pfm" % dist))
        # The reference's own noise is 1/ref_factor of a render's: MSE = E|render − ref|² overstates
        # the render's by that factor, the same for both renderers.
        mse_f, mse_c = rmse(fe, fr) ** 2, rmse(ce, cr) ** 2
        eff = (mse_c * c_time) / (mse_f * f_time)  # efficiency 1/(MSE x time), facet over Cycles
        print("\n%s: facet --model %s vs Cycles Principled %s" % (what, model, dist))
        print("  facet : %.3f s  %.3g camera samples/s  %.3g rays/s   MSE %.3g" % (f_time, f_cs, f_rays, mse_f))
        print("  Cycles: %.3f s  %.3g camera samples/s                 MSE %.3g" % (c_time, pixels * args.spp / c_time, mse_c))
        print("  speed (Cycles time / facet time) %.2f; MSE at equal spp, facet / Cycles %.2f; efficiency facet / Cycles %.2f (goal >= 2)"
              % (c_time / f_time, mse_f / mse_c, eff))
        w, h, _ = read_pfm(o("facet_%s_ref.pfm" % model))
        mf, mc = sphere_means(w, h, fr), sphere_means(w, h, cr)
        print("  per-sphere mean radiance (references), facet / Cycles; rows metallic 0..1, columns roughness .1...9:")
        for row in range(5):
            print("   " + "  ".join("%.3f/%.3f" % (mf[row * 5 + c], mc[row * 5 + c]) for c in range(5)))
        rows.append((what, model, dist, c_time / f_time, mse_f / mse_c, eff))
    print("\n| pairing (same physics) | speed at equal spp | MSE at equal spp, facet / Cycles | efficiency facet / Cycles |")
    print("|---|---|---|---|")
    for what, model, dist, sp, mr, eff in rows:
        print("| facet `%s` vs Cycles %s | %.2fx | %.2f | %.2fx |" % (model, dist, sp, mr, eff))
    return 0

if __name__ == "__main__":
    sys.exit(main())
