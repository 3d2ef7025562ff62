#!/usr/bin/python3
"""bench/trace_bench against a small copy of the large benchmark scene: facet's Accel and the raw
Embree scenes built beside it (a unique mesh in the top level or behind an instance, a repeated
one through instances) must find the same nearest hit for every ray (trace_bench exits 1 when
more than 0.1 % differ), and the stream must be a real one (hits and misses both).

    /usr/bin/python3 tests/bench/test_trace_bench.py TRACE_BENCH FACET SOURCE_DIR WORK_DIR
"""
import json
import os
import re
import subprocess
import sys


def main():
    trace_bench, facet, src, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    glb = os.path.join(work, "small_large.glb")
    subprocess.run(["/usr/bin/python3", os.path.join(src, "bench", "make_large_scene.py"), "--n", "96", "--out", glb], check=True,
                   stdout=subprocess.DEVNULL)
    sys.path.insert(0, os.path.join(src, "bench"))
    from make_large_scene import CAMERA
    scene = os.path.join(work, "small_large.json")
    with open(scene, "w") as f:
        json.dump({"camera": CAMERA, "environment": {"type": "uniform", "color": [1, 1, 1]},
                   "shapes": [{"type": "gltf", "file": glb}]}, f)
    r = subprocess.run([trace_bench, scene, "--size", "48", "--spp", "2"], capture_output=True, text=True)
    print(r.stdout + r.stderr)
    if r.returncode != 0:
        sys.exit("FAIL: trace_bench exit %d" % r.returncode)
    m = re.search(r"rays: ([0-9]+) .*?, ([0-9]+) hit; ([0-9]+) nearest hits differ", r.stdout)
    rays, hits, differ = map(int, m.groups())
    # 48 x 48 x 2 camera rays, and a bounce from each that hit.
    if not (48 * 48 * 2 < rays < 2 * 48 * 48 * 2 and 0 < hits < rays):
        sys.exit("FAIL: a degenerate ray stream (%d rays, %d hit)" % (rays, hits))
    if differ != 0:
        sys.exit("FAIL: %d of %d nearest hits differ between facet's Accel and raw Embree" % (differ, rays))
    if "101 instances" not in subprocess.run([facet, "render", "--info", scene], capture_output=True, text=True).stdout:
        sys.exit("FAIL: the scene is not the instanced one (facet render --info)")
    print("ok: %d rays, %d hit, all nearest hits agree" % (rays, hits))


if __name__ == "__main__":
    main()
