#!/usr/bin/python3
"""facet.eval's throughput from Python against the C++ call and the CSV route (issue: `import facet`).

For the two materials of bench_brdf (the Disney defaults, and every lobe at once) under the
principled model: ns per row of facet.eval on 10^6 rows (one material broadcast, cosine-distributed
random directions, float32 N x 3 arrays) on 1 and on 2 threads (best of 5); bench_brdf's ns per
eval call (BM_eval, one core); and the CSV route — `facet brdf eval` in a subprocess on 10^5 rows,
written and parsed back by numpy — per row.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_eval.py [--rows 1000000]
"""

import argparse
import io
import json
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "release", "python"))
import facet  # noqa: E402

FULL = dict(metallic=0.3, subsurface=0.5, roughness=0.35, specularTint=0.4, anisotropic=0.6, sheen=0.8,
            clearcoat=1.0, clearcoatGloss=0.6)


def cosine_directions(rng, n):
    u1, u2 = rng.random(n), rng.random(n)
    r, phi = np.sqrt(u1), 2 * np.pi * u2
    return np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(np.maximum(0, 1 - u1))], axis=1).astype(np.float32)


def best(fn, repeats=5):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def bench_brdf_ns(binary):
    out = subprocess.run([binary, "--benchmark_filter=BM_eval/1/", "--benchmark_format=json"], capture_output=True,
                         text=True, check=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        res[b["name"]] = b["cpu_time"]
    return res["BM_eval/1/0"], res["BM_eval/1/1"]


def csv_route_ns(cli, params, wo, wi):
    n = len(wo)
    buf = io.StringIO()
    cols = list(params)
    buf.write(",".join(cols + ["wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z"]) + "\n")
    prefix = ",".join(repr(float(params[c])) for c in cols)
    block = np.hstack([wo, wi])
    t = time.perf_counter()
    lines = [(prefix + "," if prefix else "") + ",".join(f"{x:.9g}" for x in row) for row in block]
    text = buf.getvalue() + "\n".join(lines) + "\n"
    out = subprocess.run([cli, "brdf", "eval"], input=text, capture_output=True, text=True, check=True).stdout
    f = np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1, dtype=np.float32)
    elapsed = time.perf_counter() - t
    assert f.shape == (n, 3)
    return elapsed / n * 1e9


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--csv-rows", type=int, default=100_000)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    a = ap.parse_args()
    rng = np.random.default_rng(1)
    wo, wi = cosine_directions(rng, a.rows), cosine_directions(rng, a.rows)
    cpp = bench_brdf_ns(os.path.join(a.build, "bench", "bench_brdf"))
    print(f"{a.rows} rows, one material broadcast, principled; cores on this machine: {os.cpu_count()}")
    print("| material | C++ eval (bench_brdf), ns/call | facet.eval 1 thread, ns/row | 2 threads, ns/row | speed-up | CSV route, ns/row |")
    print("|---|---|---|---|---|---|")
    for k, (label, params) in enumerate((("defaults", {}), ("all lobes", FULL))):
        m = facet.Material(**params)
        facet.eval(m, wo[:1000], wi[:1000])
        t1 = best(lambda: facet.eval(m, wo, wi, threads=1)) / a.rows * 1e9
        t2 = best(lambda: facet.eval(m, wo, wi, threads=2)) / a.rows * 1e9
        c = csv_route_ns(os.path.join(a.build, "facet"), params, wo[:a.csv_rows], wi[:a.csv_rows])
        print(f"| {label} | {cpp[k]:.1f} | {t1:.1f} | {t2:.1f} | {t1 / t2:.2f}x | {c:.0f} |")


if __name__ == "__main__":
    main()
