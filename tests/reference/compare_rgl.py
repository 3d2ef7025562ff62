#!/usr/bin/python3
"""`facet brdf eval --measured FILE.bsdf` against the independent numpy evaluation of the paper's
model (rgl_reference.py), on seeded random direction pairs of both shared RGL files.

facet computes in float, the reference in double from the same float tables; they agree to float
rounding except where a pair sits on a table cell's edge or the half vector's azimuth wraps, where
a last-bit difference picks the neighbouring cell: the bound is on the 99th percentile and on the
largest difference, both stated below. Exit 77 (skipped) without ../shared/data/rgl.

usage: compare_rgl.py FACET_BINARY SOURCE_DIR [--pairs N]
"""
import argparse
import math
import os
import random
import struct
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rgl_reference as ref  # noqa: E402

# float32 inputs and tables, bilinear lookups and a few transcendentals: ~1e-5 relative; 99 % of
# the values within 1e-4, every value within 1e-2 (a neighbouring cell's value).
P99_TOL, MAX_TOL = 1e-4, 1e-2


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def direction(rng):
    z = rng.uniform(0.02, 1.0)
    phi = rng.uniform(-math.pi, math.pi)
    r = math.sqrt(1 - z * z)
    return [f32(r * math.cos(phi)), f32(r * math.sin(phi)), f32(z)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("facet")
    ap.add_argument("source")
    ap.add_argument("--pairs", type=int, default=400)
    args = ap.parse_args()
    folder = os.path.join(os.path.abspath(args.source), "..", "shared", "data", "rgl")
    if not os.path.isdir(folder):
        print(f"SKIP: {folder} is absent")
        sys.exit(77)
    failures = 0
    for name in ("paper_white_rgb.bsdf", "vch_golden_yellow_rgb.bsdf"):
        path = os.path.join(folder, name)
        fields = ref.read_tensor(path)
        rng = random.Random(2018)
        pairs = [(direction(rng), direction(rng)) for _ in range(args.pairs)]
        # A third of the pairs near the mirror direction, where the glossy lobe is.
        for k in range(0, len(pairs), 3):
            wo = pairs[k][0]
            wi = [-wo[0] + rng.uniform(-0.05, 0.05), -wo[1] + rng.uniform(-0.05, 0.05), wo[2]]
            n = math.sqrt(sum(c * c for c in wi))
            pairs[k] = (wo, [f32(c / n) for c in wi])
        csv = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n" + "".join(",".join(f"{c:.9g}" for c in wo + wi) + "\n" for wo, wi in pairs)
        r = subprocess.run([args.facet, "brdf", "eval", "--measured", path], input=csv, capture_output=True, text=True)
        if r.returncode != 0:
            print(f"{name}: facet failed: {r.stderr.strip()}")
            failures += 1
            continue
        rows = [list(map(float, l.split(","))) for l in r.stdout.strip().split("\n")[1:]]
        errors, peak = [], 0.0
        for (wo, wi), got in zip(pairs, rows):
            want = ref.evaluate(fields, wo, wi)
            for a, b in zip(want, got):
                errors.append(abs(a - b) / max(abs(a), 1e-3))
                peak = max(peak, abs(a))
        errors.sort()
        p99, worst = errors[int(0.99 * (len(errors) - 1))], errors[-1]
        ok = p99 <= P99_TOL and worst <= MAX_TOL
        failures += not ok
        print(f"{name}: {len(pairs)} pairs x 3 channels, largest f {peak:.3g}: relative difference median "
              f"{errors[len(errors) // 2]:.1e}, 99th percentile {p99:.1e}, max {worst:.1e} -> {'OK' if ok else 'FAIL'}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
