#!/usr/bin/env python3
"""The renderer benchmark: the grid scene (facet's `--builtin grid`, the renderer issue's
benchmark) in facet and in Blender 3.4 Cycles, timed in the same run on the same cores.

    python3 bench/render_bench.py [--facet build/release/facet] [--blender blender] [--threads N]
                                  [--spp 64] [--ref-factor 16] [--out bench/out]

Reports, for facet and Cycles: render time at equal samples per pixel (Cycles: the render call
only, not Blender's start; facet: the whole render including its BVH), camera samples/s (and
rays/s for facet), the speed ratio, and the error at equal time: each renderer's RMSE against its
own converged reference (ref-factor x the samples), facet at the spp that fits Cycles' time.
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


def run_facet(args, spp, out, seed=1):
    cmd = [args.facet, "render", "--builtin", "grid", "--width", "256", "--height", "256", "--spp", str(spp),
           "--max-depth", "64", "--filter", "box", "--seed", str(seed), "--out", out]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    m = re.search(r"in ([0-9.]+) s: ([0-9.e+]+) camera samples/s, ([0-9.e+]+) rays/s", r.stdout)
    return float(m.group(1)), float(m.group(2)), float(m.group(3))


def run_cycles(args, spp, out, seed=1):
    cmd = [args.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "-P",
           os.path.join(HERE, "grid_cycles.py"), "--", "--spp", str(spp), "--out", out, "--seed", str(seed)]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    m = re.search(r"CYCLES_RENDER_SECONDS ([0-9.]+)", r.stdout)
    if r.returncode != 0 or not m:
        sys.exit("render_bench: Blender failed: " + (r.stderr.strip().splitlines() or ["?"])[-1])
    return float(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--threads", type=int, default=0, help="0: all cores (both renderers)")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-factor", type=int, default=16, help="reference renders use this many times --spp")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs of each renderer (the best counts)")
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

    # Equal samples: the best of a few runs each, interleaved so that both see the same machine.
    ft, ct = [], []
    for _ in range(args.repeats):
        ft.append(run_facet(args, args.spp, o("facet.pfm")))
        ct.append(run_cycles(args, args.spp, o("cycles.pfm")))
    f_time, f_cs, f_rays = min(ft)
    c_time = min(ct)
    pixels = 256 * 256
    print("grid scene, 256x256, %d spp, max depth 64, box filter, %d threads" % (args.spp, cores))
    print("  facet : %.3f s  %.3g camera samples/s  %.3g rays/s" % (f_time, f_cs, f_rays))
    print("  Cycles: %.3f s  %.3g camera samples/s" % (c_time, pixels * args.spp / c_time))
    print("  speed ratio (Cycles time / facet time): %.2f  (goal >= 1.5)" % (c_time / f_time))

    # Equal time: facet with as many samples as fit in Cycles' time, each against its own reference.
    ref_spp = args.spp * args.ref_factor
    run_facet(args, ref_spp, o("facet_ref.pfm"), seed=7)
    run_cycles(args, ref_spp, o("cycles_ref.pfm"), seed=7)
    eq_spp = max(1, int(args.spp * c_time / f_time))
    eq_time = run_facet(args, eq_spp, o("facet_eq.pfm"))[0]
    for _ in range(3):  # equal time means no more time than Cycles: fewer samples if it ran over
        if eq_time <= c_time or eq_spp == 1:
            break
        eq_spp = max(1, int(eq_spp * c_time / eq_time))
        eq_time = run_facet(args, eq_spp, o("facet_eq.pfm"))[0]
    _, _, fr = read_pfm(o("facet_ref.pfm"))
    _, _, cr = read_pfm(o("cycles_ref.pfm"))
    _, _, fe = read_pfm(o("facet_eq.pfm"))
    _, _, cc = read_pfm(o("cycles.pfm"))
    e_f, e_c = rmse(fe, fr), rmse(cc, cr)
    print("  equal time: facet %d spp in %.3f s, RMSE %.5f vs its %d-spp reference; Cycles %d spp in %.3f s, RMSE %.5f vs its own"
          % (eq_spp, eq_time, e_f, ref_spp, args.spp, c_time, e_c))
    print("  error ratio (Cycles / facet) at equal time: %.2f  (goal > 1)" % (e_c / e_f))
    r_f, r_c = rel_rmse(fe, fr), rel_rmse(cc, cr)
    print("  relative RMSE at equal time: facet %.5f, Cycles %.5f, ratio (Cycles / facet) %.2f" % (r_f, r_c, r_c / r_f))

    w, h, _ = read_pfm(o("facet_ref.pfm"))
    mf, mc = sphere_means(w, h, fr), sphere_means(w, h, cr)
    print("  per-sphere mean radiance (references), facet / Cycles; rows metallic 0..1, columns roughness .1...9:")
    for row in range(5):
        print("   " + "  ".join("%.3f/%.3f" % (mf[row * 5 + c], mc[row * 5 + c]) for c in range(5)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
