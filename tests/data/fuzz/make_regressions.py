#!/usr/bin/python3
"""Writes the hostile-input regression files of tests/data/fuzz/ (the findings of issue 18 and
of facet's own fuzzing), each listed in expected.txt with the one-line error it must get.
Deterministic; run from this folder: /usr/bin/python3 make_regressions.py
"""
import base64, json, struct, zlib


def w(name, data):
    with open(name, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def chunk(t, b):
    return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b) & 0xffffffff)


TRI = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
       "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
       "accessors": [{"componentType": 5126, "count": 3, "type": "VEC3"}]}

# glTF: `extras` nested 20 000 deep (tinygltf's recursive value parser overflowed the stack).
w("gltf_deep_extras.gltf", '{"asset": {"version": "2.0"}, "extras": ' + "[" * 20000 + "]" * 20000 + "}")
# glTF: an accessor of 3·2^23 elements with no buffer view (1.5 GB of zeros).
g = json.loads(json.dumps(TRI)); g["accessors"][0]["count"] = 3 * 2 ** 23
w("gltf_accessor_huge.gltf", json.dumps(g))
# glTF: a node graph shared at every level, depth 30 (2^30 instances).
g = json.loads(json.dumps(TRI)); g["nodes"] = [{"children": [i + 1, i + 1]} for i in range(30)] + [{"mesh": 0}]
w("gltf_node_dag.gltf", json.dumps(g))
# glTF: a PNG whose header claims 16384 × 16384 (5 GB of texels).
big = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 16384, 16384, 8, 2, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(b"\0" * 100)) + chunk(b"IEND", b"")
g = json.loads(json.dumps(TRI))
g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(big).decode()}]
g["textures"] = [{"source": 0}]
g["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
g["meshes"][0]["primitives"][0]["material"] = 0
w("gltf_image_huge.gltf", json.dumps(g))
# A truncated PNG (IHDR then nothing) and a JPEG whose Huffman table counts sum past 256 (stb_image
# wrote out of bounds on this).
w("png_truncated.png", b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 8, 2, 0, 0, 0)))
dht = b"\x00" + bytes([255] * 16)  # class 0, id 0; 16 counts of 255 = 4080 codes
w("jpeg_bad_huffman.jpg", b"\xff\xd8" + b"\xff\xc4" + struct.pack(">H", 2 + len(dht)) + dht + b"\xff\xd9")
# Camera: finite components whose squared length overflows float.
w("camera_1e19.json", json.dumps({"camera": {"position": [1.9e19, 0, 0], "lookAt": [0, 0, 0]},
                                  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]}))
# PFM and HDR headers claiming 16384² and 8192² over a few bytes.
w("pfm_huge.pfm", b"PF\n16384 16384\n-1.0\n" + b"\0" * 24)
w("hdr_huge.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 8192\n" + b"\2\2\x20\0" + b"\x80\x01")
# HDR: a resolution line with control bytes (the message quoted them raw, over several lines).
w("hdr_control_chars.hdr", b"#?RADIANCE\n\n\rY 3 +X\x0f\x006\n" + b"\0" * 40)
# EXR: a string attribute declaring 2 GiB in a tiny file.
exr = b"\x76\x2f\x31\x01\x02\x00\x00\x00" + b"comments\0string\0" + struct.pack("<i", 0x7fffffff) + b"abc"
w("exr_huge_string.exr", exr)
# OBJ: exponents that overflow (signed overflow in tinyobjloader), and a joint id of 1e30 (a
# float → int conversion out of range); facet's reader refuses the first and ignores vw lines.
w("obj_huge_exponent.obj", "v 1e99999999999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
w("obj_joint_id.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvw 1 1e30 0.5\n")
w("obj_index_overflow.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -99999999999999999999\n")
# EXR: a channel list declaring 52 bytes that takes 55 (OpenEXR reads by type, so its walk and the
# declared sizes part ways; a later string then allocated 1.7 GB: a 14 s timeout in fuzzing).
chl = b"".join(c + b"\0" + struct.pack("<iBBBBii", 1, 0, 0, 0, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
w("exr_chlist_mismatch.exr", b"\x76\x2f\x31\x01\x02\x00\x00\x00" + b"channels\0chlist\0" + struct.pack("<i", 52) + chl +
  b"comments\0string\0" + struct.pack("<i", 0x653f0001) + b"x" * 64)
# PNG: a valid header claiming 8192 × 8192 (within the pixel limit) over a few hundred bytes: deflate
# cannot expand that far (1032:1), so it is refused before 200 MB are allocated and zero-filled.
w("png_short_8192.png", b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 8192, 8192, 8, 2, 0, 0, 0)) +
  chunk(b"IDAT", zlib.compress(b"\0" * 1000)) + chunk(b"IEND", b""))


# EXR: a complete scanline header with a data window of 8192 × 8192 (ZIP, 512 chunks of 16 lines)
# and its offset table, the chunks themselves missing: refused before the 512 MB frame buffer.
def attr(name, kind, value):
    return name + b"\0" + kind + b"\0" + struct.pack("<i", len(value)) + value


chl = b"".join(c + b"\0" + struct.pack("<iBBBBii", 1, 0, 0, 0, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
head = (attr(b"channels", b"chlist", chl) + attr(b"compression", b"compression", b"\3") +
        attr(b"dataWindow", b"box2i", struct.pack("<iiii", 0, 0, 8191, 8191)) +
        attr(b"displayWindow", b"box2i", struct.pack("<iiii", 0, 0, 8191, 8191)) + attr(b"lineOrder", b"lineOrder", b"\0") +
        attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1)) + attr(b"screenWindowCenter", b"v2f", struct.pack("<ff", 0, 0)) +
        attr(b"screenWindowWidth", b"float", struct.pack("<f", 1)) + b"\0")
start = 8 + len(head) + 512 * 8
w("exr_short_8192.exr", b"\x76\x2f\x31\x01\x02\x00\x00\x00" + head + b"".join(struct.pack("<Q", start + 16 * i) for i in range(512)))

# EXR (found by the fuzz campaign): a data window 11 075 588 pixels wide and 4 high (ZIP): OpenEXR's
# decompressor allocated 2 GB for 16 such lines in RgbaInputFile's constructor, before the size
# check after it. The header walk checks the window's size now, before OpenEXR sees the file.
wide = (attr(b"channels", b"chlist", chl) + attr(b"compression", b"compression", b"\3") +
        attr(b"dataWindow", b"box2i", struct.pack("<iiii", 2, 0, 11075589, 3)) +
        attr(b"displayWindow", b"box2i", struct.pack("<iiii", 0, 0, 7, 3)) + attr(b"lineOrder", b"lineOrder", b"\0") +
        attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1)) + attr(b"screenWindowCenter", b"v2f", struct.pack("<ff", 0, 0)) +
        attr(b"screenWindowWidth", b"float", struct.pack("<f", 1)) + b"\0")
w("exr_wide_window.exr", b"\x76\x2f\x31\x01\x02\x00\x00\x00" + wide + struct.pack("<Q", 8 + len(wide) + 8))

# PNG (found by the fuzz campaign): after a valid header, a tEXt chunk declaring 1.86 GB in a file
# of 80 bytes; libpng allocated the declared length before reading it.
w("png_huge_chunk.png", b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1024, 1024, 8, 6, 0, 0, 0)) +
  struct.pack(">I", 0x6f000019) + b"tEXtSoftware\0" + b"x" * 16)

# PNG (found by the fuzz campaign, in facet's own chunk walk above): the last chunk's CRC cut off,
# so the walk's position passed the end of the file; it read past the buffer (ASan) until fixed.
w("png_cut_crc.png", (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 0, 0, 0, 0)))[:-2])

# GLB (found by the gltf campaign): an image's bufferView ends past its buffer's byteLength (the
# BIN chunk is longer). tinygltf passed the view's bytes to the image decoder unchecked, and the
# PNG chunk walk read past the allocation (ASan) until load_gltf checked the view first.
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 0, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(b"\0\0")) + chunk(b"IEND", b"")
png += b"\0" * (-len(png) % 4)
g = json.loads(json.dumps(TRI))
g["buffers"] = [{"byteLength": 8}]
g["bufferViews"] = [{"buffer": 0, "byteOffset": 0, "byteLength": len(png)}]
g["images"] = [{"bufferView": 0, "mimeType": "image/png"}]
g["textures"] = [{"source": 0}]
g["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
g["meshes"][0]["primitives"][0]["material"] = 0
js = json.dumps(g).encode(); js += b" " * (-len(js) % 4)
body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(png), 0x004E4942) + png
w("glb_image_view_outside_buffer.glb", b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body)
