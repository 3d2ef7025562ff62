#!/usr/bin/python3
"""facet against Blender 3.4 Cycles on glTF assets: the same camera, the same environment map.

    /usr/bin/python3 bench/compare_gltf.py [--facet build/release/facet] [--blender blender]
        [--env ../shared/data/env/museum.exr] [--size 192] [--spp 64] [--cycles-spp 128]
        [--out build/compare_gltf] [ASSET ...]

For each asset (default: the models in ../shared/data/gltf), facet frames it (`facet render
--info` prints the camera to full precision), a facet JSON scene puts the asset under the map
with that camera, and facet renders it with seeds 1 and 2; bench/gltf_cycles.py renders the same
in Cycles (its header says what is matched and how Blender 3.4's importer is worked around). After
a 1 px blur (a 3 x 3 box, which takes out most of the per-pixel noise), it reports each image's
mean and the relative RMSE sqrt(mean((a - b)^2)) / mean(b) of facet against Cycles, beside the
noise floor: the same for facet's two seeds. `--background` first renders an empty scene (only the
environment) in both, which checks the camera and the map's orientation: it must agree to the
map's interpolation. Regions: for NormalTangentMirrorTest the right half (the normal-mapped gold
tiles) is reported too. Prints a Markdown table; writes the images under --out.
Needs Debian's blender and python3-numpy (`apt-get install blender python3-numpy`).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "data")
DEFAULT_ASSETS = [
    "DamagedHelmet.glb", "MetalRoughSpheresNoTextures.glb", "TextureSettingsTest.glb",
    "NormalTangentMirrorTest/NormalTangentMirrorTest.gltf", "TextureTransformTest/TextureTransformTest.gltf",
    "AlphaBlendModeTest/AlphaBlendModeTest.glb", "VertexColorTest/VertexColorTest.gltf", "MultiUVTest/MultiUVTest.gltf",
    "TwoSidedPlane/TwoSidedPlane.gltf", "UnlitTest/UnlitTest.gltf", "TransmissionTest/TransmissionTest.gltf",
]


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    img = data.reshape(h, w, 3 if kind == b"PF" else 1)
    return img[::-1].astype(np.float64)  # top row first


def blur(img):  # a 3 x 3 box, edges clamped
    p = np.pad(img, ((1, 1), (1, 1), (0, 0)), mode="edge")
    h, w = img.shape[:2]
    return sum(p[dy:dy + h, dx:dx + w] for dy in range(3) for dx in range(3)) / 9.0


def rel_rmse(a, b):
    a, b = blur(a), blur(b)
    return float(np.sqrt(np.mean((a - b) ** 2)) / max(1e-12, np.mean(b)))


def facet_camera(facet, asset):
    out = subprocess.run([facet, "render", "--info", asset], capture_output=True, text=True, check=True).stdout
    m = re.search(r"camera: perspective, fov (\S+) \(.*?\), position (\S+) (\S+) (\S+), lookAt (\S+) (\S+) (\S+), up (\S+) (\S+) (\S+)", out)
    if not m:
        sys.exit("compare_gltf: no perspective camera in `facet render --info %s`:\n%s" % (asset, out))
    v = [float(x) for x in m.groups()]
    return v[0], v[1:4], v[4:7], v[7:10]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("assets", nargs="*")
    ap.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--env", default=os.path.join(SHARED, "env", "museum.exr"))
    ap.add_argument("--size", type=int, default=192)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--cycles-spp", type=int, default=128)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--background", action="store_true", help="first compare an empty scene (camera and map orientation)")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "compare_gltf"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    env = os.path.abspath(args.env)
    assets = [a if os.path.isabs(a) else os.path.join(SHARED, "gltf", a) for a in (args.assets or DEFAULT_ASSETS)]
    rows = []

    def run_pair(name, asset, fov, pos, look, up):
        scene = {"camera": {"position": pos, "lookAt": look, "up": up, "fov": fov},
                 "environment": {"type": "map", "file": env},
                 "render": {"width": args.size, "height": args.size, "spp": args.spp, "maxDepth": 64}}
        scene["shapes"] = [{"type": "gltf", "file": os.path.abspath(asset)}] if asset else [
            {"type": "sphere", "center": [1e6, 1e6, 1e6], "radius": 1}]  # out of view: the map alone
        sj = os.path.join(args.out, name + ".json")
        with open(sj, "w") as f:
            json.dump(scene, f)
        imgs = []
        t_facet = 0.0
        for seed in (1, 2):
            out = os.path.join(args.out, "%s.facet%d.pfm" % (name, seed))
            t0 = time.perf_counter()
            subprocess.run([args.facet, "render", sj, "-o", out, "-s", str(seed), "-q", "-j", str(args.threads)], check=True)
            t_facet = time.perf_counter() - t0
            imgs.append(read_pfm(out))
        cy = os.path.join(args.out, name + ".cycles.pfm")
        cmd = [args.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "-P", os.path.join(HERE, "gltf_cycles.py"), "--",
               "--env", env, "--camera", *map(str, pos + look + up), "--fov", str(fov), "--width", str(args.size), "--height", str(args.size),
               "--spp", str(args.cycles_spp), "--threads", str(args.threads), "--out", cy]
        if asset:
            cmd += ["--gltf", os.path.abspath(asset)]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("compare_gltf: Blender failed on %s:\n%s" % (name, (r.stdout + r.stderr)[-3000:]))
        t_cycles = float(re.search(r"CYCLES_RENDER_SECONDS (\S+)", r.stdout).group(1))
        c = read_pfm(cy)
        regions = [("whole", np.s_[:, :])]
        if "NormalTangentMirrorTest" in name:
            regions.append(("gold (right half)", np.s_[:, args.size // 2:]))
        for label, sl in regions:
            a, b, cc = imgs[0][sl], imgs[1][sl], c[sl]
            rows.append((name, label, float(np.mean(a)), float(np.mean(cc)), float(np.mean(a) / max(1e-12, np.mean(cc)) - 1),
                         rel_rmse(a, cc), rel_rmse(a, b), t_facet, t_cycles))

    if args.background:
        fov, pos, look, up = 40.0, [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]
        run_pair("background", None, fov, pos, look, up)
    for asset in assets:
        if not os.path.exists(asset):
            print("skipped (absent): %s" % asset, file=sys.stderr)
            continue
        name = os.path.splitext(os.path.basename(asset))[0]
        run_pair(name, asset, *facet_camera(args.facet, asset))

    print("| asset | region | facet mean | Cycles mean | facet/Cycles - 1 | rel. RMSE vs Cycles | noise floor (2 facet seeds) | facet s | Cycles s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n, label, fm, cm, d, e, floor, tf, tc in rows:
        print("| %s | %s | %.4f | %.4f | %+.1f %% | %.3f | %.3f | %.1f | %.1f |" % (n, label, fm, cm, 100 * d, e, floor, tf, tc))


if __name__ == "__main__":
    main()
