#!/usr/bin/python3
"""Writes the large-mesh benchmark scene as one binary glTF (issue 19): a height-field terrain of
(n - 1)^2 * 2 triangles, every one unique (n = 1600: 5.11 M), and a UV sphere of 16 128 triangles
placed 100 times by glTF nodes that share one mesh (1.61 M triangles drawn, one BVH for them all
in both renderers: facet's Scene::instances, Blender's linked duplicates).

    /usr/bin/python3 bench/make_large_scene.py [--n 1600] [--out build/bench/large.glb]

Needs python3-numpy. The terrain is a sum of sines, y = h(x, z) over [-20, 20]^2, with its exact
normals; a rough grey dielectric. The spheres (radius 0.8) stand on it in a 10 x 10 grid, a
gold-coloured metal of roughness 0.3. Both double-sided: a single-sided glTF material makes facet
filter every candidate hit (back faces pass), which raw Embree, the tracing baseline, does not do
(bench/trace_bench.cpp). The camera (position, look-at) the benchmark renders it with
is CAMERA below.
"""
import argparse
import json
import os
import struct

import numpy as np

CAMERA = {"position": [0.0, 9.0, 26.0], "lookAt": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0], "fov": 40.0}
EXTENT = 20.0


def height(x, z):
    h = 0.9 * np.sin(0.31 * x) * np.cos(0.27 * z) + 0.35 * np.sin(1.7 * x + 0.6 * z) + 0.12 * np.cos(4.1 * z - 2.3 * x)
    dx = 0.9 * 0.31 * np.cos(0.31 * x) * np.cos(0.27 * z) + 0.35 * 1.7 * np.cos(1.7 * x + 0.6 * z) + 0.12 * 2.3 * np.sin(4.1 * z - 2.3 * x)
    dz = -0.9 * 0.27 * np.sin(0.31 * x) * np.sin(0.27 * z) + 0.35 * 0.6 * np.cos(1.7 * x + 0.6 * z) - 0.12 * 4.1 * np.sin(4.1 * z - 2.3 * x)
    return h, dx, dz


def terrain(n):
    s = np.linspace(-EXTENT, EXTENT, n)
    x, z = np.meshgrid(s, s)
    y, dx, dz = height(x, z)
    pos = np.stack([x, y, z], -1).reshape(-1, 3).astype(np.float32)
    nrm = np.stack([-dx, np.ones_like(x), -dz], -1)
    nrm = (nrm / np.linalg.norm(nrm, axis=-1, keepdims=True)).reshape(-1, 3).astype(np.float32)
    i = np.arange(n - 1)
    a = (i[:, None] * n + i[None, :]).reshape(-1)  # the lower-left corner of each cell
    b, c, d = a + 1, a + n, a + n + 1
    # Counter-clockwise seen from above (+y): a, c, b and b, c, d.
    idx = np.stack([a, c, b, b, c, d], -1).reshape(-1).astype(np.uint32)
    return pos, nrm, idx


def uv_sphere(segments=128, rings=64):
    th = np.linspace(0, np.pi, rings + 1)
    ph = np.linspace(0, 2 * np.pi, segments + 1)
    t, p = np.meshgrid(th, ph, indexing="ij")
    nrm = np.stack([np.sin(t) * np.sin(p), np.cos(t), np.sin(t) * np.cos(p)], -1).reshape(-1, 3).astype(np.float32)
    tris = []
    for r in range(rings):
        for s in range(segments):
            a, b = r * (segments + 1) + s, r * (segments + 1) + s + 1
            c, d = a + segments + 1, b + segments + 1
            if r > 0:
                tris.append((a, c, b))
            if r < rings - 1:
                tris.append((b, c, d))
    return nrm.copy(), nrm, np.array(tris, dtype=np.uint32).reshape(-1)


def write_glb(path, meshes, nodes, materials):
    blob = bytearray()
    views, accessors = [], []

    def add(arr, target, kind):
        nonlocal blob
        while len(blob) % 4:
            blob += b"\0"
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": arr.nbytes, "target": target})
        blob += arr.tobytes()
        acc = {"bufferView": len(views) - 1, "count": int(arr.shape[0] if kind == "VEC3" else arr.size),
               "componentType": 5126 if arr.dtype == np.float32 else 5125, "type": kind}
        if kind == "VEC3":
            acc["min"] = [float(v) for v in arr.min(0)]
            acc["max"] = [float(v) for v in arr.max(0)]
        accessors.append(acc)
        return len(accessors) - 1

    gl_meshes = []
    for pos, nrm, idx, mat in meshes:
        p, q, i = add(pos, 34962, "VEC3"), add(nrm, 34962, "VEC3"), add(idx, 34963, "SCALAR")
        gl_meshes.append({"primitives": [{"attributes": {"POSITION": p, "NORMAL": q}, "indices": i, "material": mat}]})
    while len(blob) % 4:
        blob += b"\0"
    doc = {"asset": {"version": "2.0", "generator": "facet bench/make_large_scene.py"},
           "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": gl_meshes,
           "materials": materials, "accessors": accessors, "bufferViews": views, "buffers": [{"byteLength": len(blob)}]}
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    tmp = path + ".part"
    with open(tmp, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(blob)))
        f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
        f.write(struct.pack("<II", len(blob), 0x004E4942) + bytes(blob))
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=1600, help="terrain vertices per side")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "bench", "large.glb"))
    args = ap.parse_args()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    tp, tn, ti = terrain(args.n)
    sp, sn, si = uv_sphere()
    materials = [{"name": "terrain", "pbrMetallicRoughness": {"baseColorFactor": [0.45, 0.42, 0.38, 1], "metallicFactor": 0, "roughnessFactor": 0.8}, "doubleSided": True},
                 {"name": "gold", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.71, 0.29, 1], "metallicFactor": 1, "roughnessFactor": 0.3}, "doubleSided": True}]
    nodes = [{"mesh": 0, "name": "terrain"}]
    r = 0.8
    for i in range(10):
        for j in range(10):
            x, z = -15.0 + i * 10.0 / 3.0, -15.0 + j * 10.0 / 3.0
            y = float(height(np.array(x), np.array(z))[0]) + r
            nodes.append({"mesh": 1, "name": "sphere %d %d" % (i, j), "translation": [x, y, z], "scale": [r, r, r]})
    write_glb(args.out, [(tp, tn, ti, 0), (sp, sn, si, 1)], nodes, materials)
    unique = ti.size // 3 + si.size // 3
    drawn = ti.size // 3 + 100 * (si.size // 3)
    print("%s: %d triangles drawn (%d unique: terrain %d, sphere %d x 100 instances)" % (args.out, drawn, unique, ti.size // 3, si.size // 3))


if __name__ == "__main__":
    main()
