#!/usr/bin/env python3
"""End-to-end tests of `facet bake`: the folder and its manifest, a 16-bit DFG PNG, replacing a
bake, bad input (exit 2, one line naming the file or option, nothing written, an existing bake
left whole), --check's table, and shaders/facet_ibl.glsl compiling as GLSL ES 3.00 (a broken copy
must not).

usage: test_bake.py FACET_BINARY SOURCE_DIR
"""
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

from cli_common import check, failures, one_line_error, run

SOURCE = os.path.abspath(sys.argv[2])


def write_pfm(path, w, h, fn):
    rows = []
    for y in range(h):  # PFM stores the bottom row first
        for x in range(w):
            rows.append(fn(x, h - 1 - y))
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        for r, g, b in rows:
            f.write(struct.pack("<fff", r, g, b))


def parse_ktx2(path):
    """The KTX 2.0 file's header, DFD and levels, read by the specification (not by facet's
    reader): asserts its structure and returns (header dict, level data as bytes, smallest first)."""
    data = open(path, "rb").read()
    assert data[:12] == bytes([0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A]), "identifier"
    fmt_, type_size, w, h, depth, layers, faces, levels, scheme = struct.unpack_from("<9I", data, 12)
    dfd_off, dfd_len, kvd_off, kvd_len = struct.unpack_from("<4I", data, 48)
    sgd_off, sgd_len = struct.unpack_from("<2Q", data, 64)
    index = [struct.unpack_from("<3Q", data, 80 + 24 * l) for l in range(levels)]
    assert fmt_ == 97 and type_size == 2 and depth == 0 and layers == 0 and scheme == 0 and sgd_len == 0
    total, = struct.unpack_from("<I", data, dfd_off)
    assert total == dfd_len == 4 + 24 + 16 * 4
    vendor_type, version_size, model_word, dims, planes0, planes1 = struct.unpack_from("<6I", data, dfd_off + 4)
    assert vendor_type == 0 and version_size & 0xFFFF == 2 and version_size >> 16 == 24 + 64
    assert model_word & 0xFF == 1 and (model_word >> 8) & 0xFF == 1 and (model_word >> 16) & 0xFF == 1  # RGBSDA, BT709, linear
    assert dims == 0 and planes0 == 8 and planes1 == 0
    for c, channel in enumerate((0, 1, 2, 15)):
        word, pos, lower, upper = struct.unpack_from("<4I", data, dfd_off + 28 + 16 * c)
        assert word & 0xFFFF == 16 * c and (word >> 16) & 0xFF == 15 and word >> 24 == (channel | 0xC0) and lower == 0xBF800000 and upper == 0x3F800000
    key_len, = struct.unpack_from("<I", data, kvd_off)
    assert data[kvd_off + 4:kvd_off + 4 + key_len].split(b"\0")[0] == b"KTXwriter"
    previous_end = kvd_off + kvd_len
    for l in reversed(range(levels)):  # the smallest level first in the file
        off, length, unc = index[l]
        side_w, side_h = max(1, w >> l), max(1, h >> l)
        assert off % 8 == 0 and off >= previous_end and length == unc == side_w * side_h * 8 * faces, (l, index[l])
        previous_end = off + length
    assert previous_end == len(data)
    return {"width": w, "height": h, "faces": faces, "levels": levels}, [data[o:o + n] for o, n, _ in index]


def main():
    tmp = tempfile.mkdtemp(prefix="facet-bake-test-")
    env = os.path.join(tmp, "env.pfm")
    write_pfm(env, 64, 32, lambda x, y: (0.2 + y / 32.0, 0.5, 1.0 if x < 8 else 0.1))
    out = os.path.join(tmp, "ibl")
    small = ["--size", "16", "--levels", "3", "--samples", "32", "--lut-size", "16", "-q"]

    r = run("bake", env, "--out", out, *small)
    check("bake exits 0", r.returncode == 0, r.stderr)
    files = sorted(os.listdir(out)) if os.path.isdir(out) else []
    check("bake writes 24 files (no irradiance cube: the shader reads the SH)", len(files) == 24 and "irradiance.ktx2" not in files, str(files))
    with open(os.path.join(out, "manifest.json")) as f:
        m = json.load(f)
    levels = m["specular"]["levels"]
    check("manifest: three levels, roughness 0, 0.5, 1", [l["roughness"] for l in levels] == [0, 0.5, 1], str(levels))
    check("manifest: level sizes halve", [l["size"] for l in levels] == [16, 8, 4], str(levels))
    check("manifest: every named face exists",
          all(os.path.isfile(os.path.join(out, n)) for l in levels for n in l["faces"]) and "not baked" in m["irradiance"])
    # KTX2: the cube with its mips and the DFG table, half float, as the specification lays them out.
    try:
        spec, spec_levels = parse_ktx2(os.path.join(out, m["ktx2"]["specular"]))
        dfg, _ = parse_ktx2(os.path.join(out, m["ktx2"]["dfg"]))
        ok = spec == {"width": 16, "height": 16, "faces": 6, "levels": 3} and dfg == {"width": 16, "height": 16, "faces": 1, "levels": 1}
        halves = struct.unpack("<%de" % (len(spec_levels[2]) // 2), spec_levels[2])
        ok = ok and all(v == v and v >= 0 for v in halves) and all(halves[k] == 1.0 for k in range(3, len(halves), 4))
        check("KTX2: specular.ktx2 a 16-px cube with 3 mips, dfg.ktx2 16 x 16, by the KTX 2.0 layout", ok, f"{spec} {dfg}")
    except AssertionError as e:
        check("KTX2: specular.ktx2 and dfg.ktx2 by the KTX 2.0 layout", False, repr(e))
    shader = open(os.path.join(out, m["shader"])).read()
    check("the shader is in the bake folder, as the repository's", shader == open(os.path.join(SOURCE, "shaders", "facet_ibl.glsl")).read())
    r0 = run("bake", env, "--out", out + "-irr", *small, "--irradiance-size", "4")
    check("--irradiance-size without --irradiance-cube is one line, exit 2, nothing written", r0.returncode == 2
          and "--irradiance-size applies to --irradiance-cube" in r0.stderr and not os.path.exists(out + "-irr"), r0.stderr)
    r = run("bake", env, "--out", out + "-irr", *small, "--irradiance-cube", "--irradiance-size", "4")
    with open(os.path.join(out + "-irr", "manifest.json")) as f:
        mi = json.load(f)
    check("--irradiance-cube bakes the cube (EXR faces and KTX2)", r.returncode == 0 and len(mi["irradiance"]["faces"]) == 6
          and parse_ktx2(os.path.join(out + "-irr", "irradiance.ktx2"))[0]["faces"] == 6, r.stderr)
    check("manifest: nine SH coefficients", len(m["sh"]["coefficients"]) == 9 and all(len(c) == 3 for c in m["sh"]["coefficients"]))
    with open(os.path.join(out, "dfg.png"), "rb") as f:
        png = f.read(32)
    check("dfg.png is 16-bit RGB 16 x 16", png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (16, 16)
          and png[24] == 16 and png[25] == 2, png[:32].hex())
    check("no temporary folder left", not any(n.startswith(".ibl.facet-") for n in os.listdir(tmp)), str(os.listdir(tmp)))

    # Replacing a bake: the new one in place, whole.
    r = run("bake", env, "--out", out, "--size", "8", "--levels", "2", "--samples", "16", "--lut-size", "8", "-q")
    with open(os.path.join(out, "manifest.json")) as f:
        m2 = json.load(f)
    check("a second bake replaces the first", r.returncode == 0 and len(m2["specular"]["levels"]) == 2
          and not os.path.exists(os.path.join(out, "specular_l2_px.exr")), r.stderr)

    # Bad input: one line, exit 2, nothing written, the existing bake untouched.
    before = sorted(os.listdir(out))
    truncated = os.path.join(tmp, "truncated.hdr")
    with open(truncated, "wb") as f:
        f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 32 +X 64\n" + b"\x02\x02\x00\x40" + b"\x01" * 50)
    not_2_1 = os.path.join(tmp, "square.pfm")
    write_pfm(not_2_1, 32, 32, lambda x, y: (1.0, 1.0, 1.0))
    nan_map = os.path.join(tmp, "nan.pfm")
    write_pfm(nan_map, 8, 4, lambda x, y: (float("nan") if (x, y) == (3, 2) else 1.0, 1.0, 1.0))
    cases = [
        ("missing file", [os.path.join(tmp, "nope.hdr"), "--out", out], "nope.hdr"),
        ("truncated HDR", [truncated, "--out", out], "truncated.hdr"),
        ("map not 2:1", [not_2_1, "--out", out], "2:1"),
        ("NaN texel", [nan_map, "--out", out], "NaN"),
        ("--size 0", [env, "--out", out, "--size", "0"], "--size"),
        ("--levels past the size", [env, "--out", out, "--size", "4", "--levels", "5"], "--levels"),
        ("--out a file", [env, "--out", env], "not a folder"),
        ("--out in a missing folder", [env, "--out", os.path.join(tmp, "no", "such")], "no such folder"),
    ]
    for name, args, word in cases:
        r = run("bake", *args, "-q")
        check(f"bad input ({name}): exit 2, one line naming it", r.returncode == 2 and one_line_error(r) and word in r.stderr,
              f"rc {r.returncode}: {r.stderr!r}")
    check("bad input leaves the existing bake whole", sorted(os.listdir(out)) == before)
    check("bad input leaves no temporary folder", not any(".facet-" in n for n in os.listdir(tmp)), str(os.listdir(tmp)))

    # --check: a row per sphere, the CSV and the picture.
    r = run("bake", env, "--out", out, *small, "--check", "--check-spp", "16", "--check-tile", "16", timeout=600)
    rows = [l for l in r.stdout.splitlines()[1:] if l.strip()]
    check("--check prints ten rows", r.returncode == 0 and len(rows) == 10, r.stdout + r.stderr)
    check("--check writes check.csv and check.png",
          os.path.isfile(os.path.join(out, "check.csv")) and os.path.isfile(os.path.join(out, "check.png")))

    # The shader compiles as a GLSL ES 3.00 fragment shader; a broken copy does not (the check can fail).
    validator = shutil.which("glslangValidator")
    shader = os.path.join(SOURCE, "shaders", "facet_ibl.glsl")
    if validator:
        ok = subprocess.run([validator, "-S", "frag", shader], capture_output=True, text=True)
        check("facet_ibl.glsl compiles (glslangValidator)", ok.returncode == 0, ok.stdout + ok.stderr)
        broken = os.path.join(tmp, "broken.frag")
        with open(shader) as f, open(broken, "w") as g:
            g.write(f.read().replace("textureLod(", "textureLodd("))
        bad = subprocess.run([validator, "-S", "frag", broken], capture_output=True, text=True)
        check("a broken shader fails the validator", bad.returncode != 0, bad.stdout)
    else:
        print("skip facet_ibl.glsl compile: glslangValidator not installed (scripts/setup.sh installs glslang-tools)")

    shutil.rmtree(tmp, ignore_errors=True)
    print(f"{len(failures)} failures" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
