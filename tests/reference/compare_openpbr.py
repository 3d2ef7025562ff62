#!/usr/bin/python3
"""`facet brdf eval --model openpbr` against the independent numpy implementation of the OpenPBR
specification (openpbr_reference.py), on seeded random materials and directions.

The two differ by construction only in how they integrate the albedos the layering reads (facet:
tables of 32 nodes in √μ, integrated in the VNDF's square; the reference: half-vector quadrature
at the exact direction), which is ≤ 1.5e-3 in an albedo (tests/bsdf/openpbr_test.cpp), and in
how they read a thin film's reflectance (facet: a table of 256 nodes in the film's inner cosine;
the reference: the closed form on 8193 nodes in cos θd). The relative tolerance below covers that (the
reference's own quadrature error at 70–80° is a third of it); a formula written differently on either side (a Fresnel,
a layer's weight, the darkening, the fuzz lobe) differs by far more. Directions stay within 80°
of the normal and roughnesses ≥ 0.12, where the reference's quadrature resolves every lobe.

usage: compare_openpbr.py FACET_BINARY [--materials N] [--pairs K] [--seed S]
"""
import argparse
import math
import os
import random
import subprocess
import sys

# Small matrices: BLAS's threads cost more than they give (and contend with ctest's other jobs).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
import numpy as np  # noqa: E402

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import openpbr_reference as ref  # noqa: E402

SCALARS = ["base_weight", "base_metalness", "base_diffuse_roughness", "specular_weight", "specular_roughness",
           "specular_roughness_anisotropy", "specular_ior", "subsurface_weight", "coat_weight", "coat_roughness",
           "coat_roughness_anisotropy", "coat_ior", "coat_darkening", "fuzz_weight", "fuzz_roughness",
           "thin_film_weight", "thin_film_thickness", "thin_film_ior"]
COLOURS = ["base_color", "specular_color", "subsurface_color", "coat_color", "fuzz_color"]
# Relative tolerance on each channel of f, with an absolute floor for the near-zero values.
REL_TOL, ABS_TOL = 5e-3, 5e-5


def f32(x):
    return float(np.float32(x))


def random_material(rng):
    m = {}
    for k in SCALARS:
        m[k] = f32(rng.random())
    m["specular_weight"] = f32(1.5 * rng.random())
    m["specular_ior"] = f32(1 + 2 * rng.random())
    m["coat_ior"] = f32(1 + 2 * rng.random())
    m["thin_film_weight"] = f32(rng.random()) if rng.random() < 0.3 else 0.0
    m["thin_film_ior"] = f32(1 + 2 * rng.random())
    m["specular_roughness"] = f32(0.12 + 0.88 * rng.random())
    m["coat_roughness"] = f32(0.12 + 0.88 * rng.random())
    m["specular_roughness_anisotropy"] = f32(0.9 * rng.random()) if rng.random() < 0.5 else 0.0
    m["coat_roughness_anisotropy"] = f32(0.9 * rng.random()) if rng.random() < 0.5 else 0.0
    for k in COLOURS:
        m[k] = tuple(f32(rng.random()) for _ in range(3))
    return m


def random_direction(rng):
    z = math.cos(math.radians(80)) + (1 - math.cos(math.radians(80))) * rng.random()
    phi = 2 * math.pi * rng.random()
    r = math.sqrt(max(0.0, 1 - z * z))
    return [f32(r * math.cos(phi)), f32(r * math.sin(phi)), f32(z)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("facet")
    ap.add_argument("--materials", type=int, default=12)
    ap.add_argument("--pairs", type=int, default=8)
    ap.add_argument("--seed", type=int, default=36)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    rows = []
    for _ in range(args.materials):
        m = random_material(rng)
        for _ in range(args.pairs):
            rows.append((m, random_direction(rng), random_direction(rng)))
    header = SCALARS + [f"{c}_{ch}" for c in COLOURS for ch in "rgb"] + ["wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z"]
    lines = [",".join(header)]
    for m, wo, wi in rows:
        values = [m[k] for k in SCALARS] + [v for c in COLOURS for v in m[c]] + wo + wi
        lines.append(",".join("%.9g" % v for v in values))
    out = subprocess.run([args.facet, "brdf", "eval", "--model", "openpbr"], input="\n".join(lines) + "\n",
                         capture_output=True, text=True, check=True).stdout.strip().splitlines()
    got = np.array([[float(x) for x in line.split(",")] for line in out[1:]])
    worst, worst_row, errors = 0.0, None, []
    models = {}
    for i, (m, wo, wi) in enumerate(rows):
        key = id(m)
        if key not in models:
            models[key] = ref.OpenPbr(m)
        want = models[key].eval(np.array(wo), np.array(wi))
        err = np.max(np.abs(got[i] - want) / (REL_TOL * np.abs(want) + ABS_TOL))
        rel = np.max(np.abs(got[i] - want) / np.maximum(np.abs(want), 1e-30))
        errors.append(rel)
        if err > worst:
            worst, worst_row = err, (i, got[i], want)
    errors = np.array(errors)
    films = len({id(m) for m, _, _ in rows if m["thin_film_weight"] > 0})
    print(f"compare_openpbr: {len(rows)} rows ({args.materials} materials, {films} with a thin film, x {args.pairs} pairs, seed {args.seed}); "
          f"relative error median {np.median(errors):.2e}, 90th percentile {np.percentile(errors, 90):.2e}, max {errors.max():.2e}; "
          f"worst in units of the tolerance ({REL_TOL:g} relative + {ABS_TOL:g}) {worst:.2f}")
    if worst > 1:
        i, g, w = worst_row
        print(f"FAIL: row {i}: facet {g} reference {w}; material {rows[i][0]}, wo {rows[i][1]}, wi {rows[i][2]}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
