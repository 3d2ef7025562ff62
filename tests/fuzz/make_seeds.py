#!/usr/bin/python3
"""Writes the generated seed corpora of the fuzz harnesses (tests/fuzz/README.md).

usage: make_seeds.py OUT_DIR        (one folder per harness: OUT_DIR/<name>/)

Small, valid files of every kind a parser accepts, so that mutation starts inside the format:
PNG (grey, grey+alpha, RGB, RGBA, palette with tRNS, 16 bit, Adam7), Radiance HDR (flat and
run-length), PFM, glTF with data URIs (a textured triangle, a camera, lights, a sampler), GLB,
OBJ + MTL, JSON scenes, CSV batches, material specs and a MERL header. Deterministic.
"""
import base64, json, os, struct, sys, zlib


def out(d, name, data):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def png(w, h, colour_type, depth, rows, palette=None, trns=None, interlace=0):
    def chunk(t, b):
        return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b) & 0xffffffff)
    raw = b"".join(b"\0" + r for r in rows)
    s = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour_type, 0, 0, interlace))
    if palette: s += chunk(b"PLTE", palette)
    if trns: s += chunk(b"tRNS", trns)
    return s + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def pngs():
    w = h = 4
    yield "grey.png", png(w, h, 0, 8, [bytes((x * 60 + y) & 255 for x in range(w)) for y in range(h)])
    yield "grey_alpha.png", png(w, h, 4, 8, [bytes((x * 60 + y * c) & 255 for x in range(w) for c in (1, 3)) for y in range(h)])
    yield "rgb.png", png(w, h, 2, 8, [bytes((x * 50 + y * 20 + c * 70) & 255 for x in range(w) for c in range(3)) for y in range(h)])
    yield "rgba.png", png(w, h, 6, 8, [bytes((x * 50 + y * 20 + c * 70) & 255 for x in range(w) for c in range(4)) for y in range(h)])
    yield "palette.png", png(w, h, 3, 8, [bytes((x + y) % 3 for x in range(w)) for y in range(h)],
                             palette=bytes([255, 0, 0, 0, 255, 0, 0, 0, 255]), trns=bytes([255, 128]))
    yield "rgb16.png", png(w, h, 2, 16, [b"".join(struct.pack(">H", (x * 9000 + y * 3000 + c) & 0xffff) for x in range(w) for c in range(3)) for y in range(h)])
    yield "adam7.png", png(8, 8, 2, 8, [bytes((x * 30 + y * 7 + c * 50) & 255 for x in range(8) for c in range(3)) for y in range(8)], interlace=1)


def hdr_flat(w, h):
    px = b"".join(bytes([(x * 40) & 255, (y * 40) & 255, 128, 128]) for y in range(h) for x in range(w))
    return b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (h, w) + px


def hdr_rle(w, h):
    s = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1\n\n-Y %d +X %d\n" % (h, w)
    for y in range(h):
        s += bytes([2, 2, w >> 8, w & 255])
        for c in range(4):
            s += bytes([128 + w // 2, (y * 30 + c) & 255])           # a run
            s += bytes([w - w // 2]) + bytes((x * 11 + c) & 255 for x in range(w - w // 2))  # literals
    return s


def pfm(w, h):
    return b"PF\n%d %d\n-1.0\n" % (w, h) + b"".join(struct.pack("<3f", x * 0.25, y * 0.5, 1.0) for y in range(h) for x in range(w))


def gltf_triangle(texture=True):
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    nrm = struct.pack("<9f", 0, 0, 1, 0, 0, 1, 0, 0, 1)
    uv = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    idx = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    buf = pos + nrm + uv + idx
    g = {
        "asset": {"version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [{"mesh": 0, "rotation": [0, 0, 0.3826834, 0.9238795]},
                  {"camera": 0, "translation": [0.3, 0.3, 3]},
                  {"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [0, 2, 2]}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01}}],
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 20, "color": [1, 0.9, 0.8]}]}},
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.5, 0.3, 1], "metallicFactor": 0.2, "roughnessFactor": 0.4},
                       "emissiveFactor": [0.1, 0, 0], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}}}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 72, "byteLength": 24}, {"buffer": 0, "byteOffset": 96, "byteLength": 6}],
        "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
    }
    if texture:
        image = dict(pngs())["rgb.png"]
        g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(image).decode()}]
        g["samplers"] = [{"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}]
        g["textures"] = [{"source": 0, "sampler": 0}]
        g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
        g["materials"][0]["normalTexture"] = {"index": 0, "scale": 0.5}
    return g, buf


def glb(g, buf):
    g = json.loads(json.dumps(g))
    del g["buffers"][0]["uri"]
    j = json.dumps(g).encode()
    j += b" " * (-len(j) % 4)
    b = buf + b"\0" * (-len(buf) % 4)
    body = struct.pack("<I4s", len(j), b"JSON") + j + struct.pack("<I4s", len(b), b"BIN\0") + b
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


OBJ = """# a quad and a triangle, two materials
mtllib m.mtl
o quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0.5 0.5 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
vn 0 -0.7 0.7
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
usemtl shiny
f -5//2 -4//2 -1//2
f 1 2 5
"""
MTL = """newmtl red
Kd 0.8 0.1 0.1
Ks 0.04 0.04 0.04
Ns 50
newmtl shiny
Kd 0.9 0.9 0.9
Pr 0.3
Pm 1
Ke 0 0 0
d 1
"""


def main():
    root = sys.argv[1]
    for name, data in pngs():
        out(os.path.join(root, "image"), name, data)
    out(os.path.join(root, "hdr"), "flat.hdr", hdr_flat(4, 3))
    out(os.path.join(root, "hdr"), "rle.hdr", hdr_rle(16, 3))
    out(os.path.join(root, "pfm"), "small.pfm", pfm(4, 3))
    g, buf = gltf_triangle()
    out(os.path.join(root, "gltf"), "triangle.gltf", json.dumps(g))
    out(os.path.join(root, "gltf"), "triangle.glb", glb(g, buf))
    g2, _ = gltf_triangle(texture=False)
    out(os.path.join(root, "gltf"), "plain.gltf", json.dumps(g2, indent=1))
    out(os.path.join(root, "obj"), "quad.obj", OBJ + "\n#MTL\n" + MTL)
    out(os.path.join(root, "obj"), "bare.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    scene = {"camera": {"position": [0, 1, 3], "lookAt": [0, 0.5, 0], "fov": 40},
             "render": {"width": 8, "height": 8, "spp": 1},
             "environment": {"type": "sky"},
             "materials": {"a": {"baseColor": [0.8, 0.2, 0.1], "roughness": 0.4, "clearcoat": 1, "anisotropic": 0.5},
                           "m": {"model": "lambert", "baseColor": 0.5}},
             "shapes": [{"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "a"},
                        {"type": "rectangle", "center": [0, 0, 0], "u": [2, 0, 0], "v": [0, 0, -2], "material": "m"},
                        {"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "indices": [0, 1, 2], "material": "a"}],
             "lights": [{"type": "point", "position": [1, 2, 1], "intensity": [5, 5, 5]},
                        {"type": "directional", "direction": [0, -1, 0], "intensity": 1}]}
    for d in ("scene_json", "render"):
        out(os.path.join(root, d), "generated.json", json.dumps(scene, indent=1))
    out(os.path.join(root, "csv"), "eval.csv", "\x00wo_x,wo_y,wo_z,wi_x,wi_y,wi_z,roughness,metallic\n0.3,0,0.95,-0.3,0.1,0.9,0.5,1\n0,0,1,0,0,1,0.1,0\n")
    out(os.path.join(root, "csv"), "sample.csv", "\x01wo_x,wo_y,wo_z,u1,u2,u3,anisotropic,clearcoat\n0.3,0,0.95,0.2,0.7,0.5,0.8,1\n")
    out(os.path.join(root, "csv"), "pdf.csv", "\x06wo_x,wo_y,wo_z,wi_x,wi_y,wi_z,baseColor_r,sheen\n0.3,0,0.95,-0.3,0.1,0.9,0.2,1\n")
    out(os.path.join(root, "csv"), "openpbr.csv", "\x08wo_x,wo_y,wo_z,wi_x,wi_y,wi_z,base_color_r,coat_weight,thin_film_weight\n0.3,0,0.95,-0.3,0.1,0.9,0.2,1,0.5\n")
    out(os.path.join(root, "material"), "inline.txt", "metallic=1,roughness=0.3,anisotropic=0.5")
    out(os.path.join(root, "material"), "material.json", json.dumps({"model": "principled", "baseColor": [0.9, 0.6, 0.2], "sheen": 1, "clearcoatGloss": 0.3}))
    out(os.path.join(root, "material"), "openpbr.json", json.dumps({"model": "openpbr", "base_color": [0.9, 0.6, 0.2], "coat_weight": 0.5,
                                                                    "fuzz_weight": 0.3, "thin_film_weight": 1, "geometry_thin_walled": False}))
    out(os.path.join(root, "material"), "openpbr_inline.txt", "model=openpbr,base_metalness=1,specular_color=0.9/0.8/0.7,thin_film_weight=0.5")
    out(os.path.join(root, "merl"), "header.bin", struct.pack("<3iI", 90, 90, 180, 1000) + struct.pack("<4d", 0.5, -1, 1e300, 2))
    out(os.path.join(root, "merl"), "overlay.bin", struct.pack("<3i", 90, 90, 180) + b"M\x10\0\0" + struct.pack("<3d", 0.5, -1, 3))
    out(os.path.join(root, "rgl"), "small_rgb.bsdf", rgl_tensor())
    out(os.path.join(root, "rgl"), "small_spec.bsdf", rgl_tensor(spectral=True))


def rgl_tensor(spectral=False):
    """A small valid RGL tensor file: isotropic, 2 view nodes, 3 x 3 grids (bsdf/rgl.h); RGB, or
    spectral at 4 wavelengths."""
    fields = []
    def f32(name, shape, values):
        fields.append((name, 10, shape, struct.pack("<%df" % len(values), *values)))
    fields.append(("description", 1, (5,), b"small"))
    f32("theta_i", (2,), [0.0, 1.5707964])
    f32("phi_i", (1,), [0.0])
    f32("sigma", (2, 3), [1.0] * 6)
    f32("ndf", (2, 3), [0.3, 0.2, 0.1] * 2)
    f32("vndf", (1, 2, 3, 3), [0.0, 0.5, 1.0] * 6)
    f32("luminance", (1, 2, 3, 3), [1.0, 2.0, 1.0] * 6)
    if spectral:
        f32("wavelengths", (4,), [400.0, 500.0, 600.0, 700.0])
        f32("spectra", (1, 2, 4, 3, 3), [0.2, 0.3, 0.4] * 24)
    else:
        f32("rgb", (1, 2, 3, 3, 3), [0.2, 0.3, 0.4] * 18)
    fields.append(("jacobian", 1, (1,), b"\x01"))
    header = b"tensor_file\0" + bytes([1, 0]) + struct.pack("<I", len(fields))
    table_size = sum(2 + len(n) + 2 + 1 + 8 + 8 * len(shape) for n, _, shape, _ in fields)
    offset, table, data = len(header) + table_size, b"", b""
    for name, dtype, shape, payload in fields:
        table += struct.pack("<H", len(name)) + name.encode() + struct.pack("<HBQ", len(shape), dtype, offset + len(data))
        table += struct.pack("<%dQ" % len(shape), *shape)
        data += payload
    return header + table + data


if __name__ == "__main__":
    main()
