#!/usr/bin/env python3
"""End-to-end tests of `facet render`: scene files of every kind, outputs and their metadata,
Ctrl-C (SIGINT) partial output, the film memory limit, progress output, and bad input (exit 2,
one line naming the file, no output file).

usage: test_render.py FACET_BINARY SOURCE_DIR
"""
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time

from cli_common import FACET, check, failures, one_line_error, run

SOURCE = os.path.abspath(sys.argv[2])
SHARED = os.path.join(SOURCE, "..", "shared", "data")


def exr_attributes(path, types=None):
    """The string, int and float attributes of an OpenEXR header (name → value as text); `types`,
    if given, receives each attribute's type name."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:4] == b"\x76\x2f\x31\x01", "not an EXR"
    pos, attrs = 8, {}
    while data[pos] != 0:
        name_end = data.index(b"\0", pos)
        type_end = data.index(b"\0", name_end + 1)
        name, typ = data[pos:name_end].decode(), data[name_end + 1:type_end].decode()
        size = struct.unpack("<i", data[type_end + 1:type_end + 5])[0]
        value = data[type_end + 5:type_end + 5 + size]
        if typ == "string":
            attrs[name] = value.decode()
        elif typ == "int":
            attrs[name] = str(struct.unpack("<i", value)[0])
        elif typ == "float":
            attrs[name] = "%.6g" % struct.unpack("<f", value)[0]
        elif typ == "chromaticities":
            attrs[name] = ",".join("%.4f" % v for v in struct.unpack("<8f", value))
        if types is not None:
            types[name] = typ
        pos = type_end + 5 + size
    return attrs


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        n = w * h * 3
        return w, h, struct.unpack(("<" if scale < 0 else ">") + "f" * n, f.read(4 * n))


tmp = tempfile.mkdtemp(prefix="facet-render-")
out = lambda name: os.path.join(tmp, name)

# The example scenes render (small), with the scene's own settings overridden.
for scene in ("cornell.json", "lights.json", "openpbr.json"):
    png = out(scene.replace(".json", ".png"))
    r = run("render", os.path.join(SOURCE, "scenes", scene), "--width", "48", "--height", "32", "--spp", "4", "--out", png)
    check("scenes/%s renders" % scene, r.returncode == 0 and os.path.exists(png) and os.path.exists(png[:-4] + ".exr"), r.stderr)

# An openpbr material the BRDF does not express yet, or with a key of the Disney model, is one line
# naming the file and the material; nothing is written.
for material, expect in (('{"model": "openpbr", "transmission_weight": 1}', "transmission_weight > 0"),
                         ('{"model": "openpbr", "roughness": 0.3}', 'kin of it is "specular_roughness"'),
                         ('{"model": "openpbr", "coat_wieght": 0.3}', 'did you mean "coat_weight"'),
                         ('{"model": "openpbr", "coat_ior": -1}', "coat_ior = -1 is out of range (0, ∞)"),
                         ('{"model": "openpbr", "base_color": [1, 1, 1], "baseColorTexture": "x.png"}', "constant parameters")):
    with open(out("bad-openpbr.json"), "w") as f:
        f.write('{"materials": {"m": %s}, "shapes": [{"type": "sphere", "material": "m"}]}' % material)
    r = run("render", out("bad-openpbr.json"), "--spp", "1", "--width", "8", "--height", "8", "--out", out("bad-openpbr.png"))
    check("openpbr: %s is refused" % expect, r.returncode != 0 and expect in r.stderr and "bad-openpbr.json" in r.stderr
          and r.stderr.count("\n") == 1 and not os.path.exists(out("bad-openpbr.png")), r.stderr)

# EXR metadata; PFM output; the same seed gives the same image for any thread count.
r = run("render", "--width", "24", "--height", "16", "--spp", "3", "--seed", "5", "--out", out("meta.png"))
types = {}
attrs = exr_attributes(out("meta.exr"), types) if r.returncode == 0 else {}
check("EXR: counts are ints, times floats, text is text", types.get("facet:spp") == "int" and types.get("facet:maxDepth") == "int"
      and types.get("facet:renderTimeSeconds") == "float" and types.get("facet:scene") == "string", str(types))
check("EXR: the standard chromaticities attribute says Rec. 709 primaries, D65 white",
      attrs.get("chromaticities") == "0.6400,0.3300,0.3000,0.6000,0.1500,0.0600,0.3127,0.3290", attrs.get("chromaticities"))
check("EXR metadata: spp, seed, time, version", attrs.get("facet:spp") == "3" and attrs.get("facet:seed") == "5"
      and "facet:renderTimeSeconds" in attrs and attrs.get("facet:version", "") != "" and attrs.get("facet:interrupted") == "false", str(attrs))
a = run("render", "--width", "40", "--height", "24", "--spp", "2", "--threads", "1", "--out", out("t1.pfm"), "-q")
b = run("render", "--width", "40", "--height", "24", "--spp", "2", "--threads", "2", "--out", out("t2.pfm"), "-q")
check("PFM output is bit-identical for 1 and 2 threads", a.returncode == 0 and b.returncode == 0
      and open(out("t1.pfm"), "rb").read() == open(out("t2.pfm"), "rb").read())
w, h, px = read_pfm(out("t1.pfm"))
check("PFM has the asked size and finite values", w == 40 and h == 24 and all(v == v and abs(v) < 1e30 for v in px))
# A thin lens: the scene's camera.apertureRadius/focusDistance and --aperture-radius/--focus-distance
# are one camera (bit-identical); a lens blurs what a pinhole draws sharp; bad values are one line.
import json as _json
cornell = _json.load(open(os.path.join(SOURCE, "scenes", "cornell.json")))
cornell["camera"].update({"apertureRadius": 0.12, "focusDistance": 2.9})
open(out("lens.json"), "w").write(_json.dumps(cornell))
small = ["--width", "40", "--height", "40", "--spp", "4", "-q"]
a = run("render", out("lens.json"), *small, "--out", out("lens.pfm"))
b = run("render", os.path.join(SOURCE, "scenes", "cornell.json"), *small, "--aperture-radius", "0.12", "--focus-distance", "2.9", "--out", out("lens-cli.pfm"))
c = run("render", os.path.join(SOURCE, "scenes", "cornell.json"), *small, "--out", out("pinhole.pfm"))
check("thin lens: the scene's apertureRadius/focusDistance = --aperture-radius/--focus-distance, bit for bit; a pinhole differs",
      a.returncode == 0 and b.returncode == 0 and c.returncode == 0
      and open(out("lens.pfm"), "rb").read() == open(out("lens-cli.pfm"), "rb").read()
      and open(out("lens.pfm"), "rb").read() != open(out("pinhole.pfm"), "rb").read(), a.stderr + b.stderr)
r = run("render", "--aperture-radius", "-1", "--out", out("bad.png"))
check("--aperture-radius -1 is one line, exit 2", r.returncode == 2 and one_line_error(r) and "--aperture-radius" in r.stderr
      and not os.path.exists(out("bad.png")), r.stderr)
r = run("render", "--focus-distance", "0", "--out", out("bad.png"))
check("--focus-distance 0 is one line, exit 2", r.returncode == 2 and "--focus-distance" in r.stderr, r.stderr)
# Shadow caustics: the scene's render.shadowCaustics and --shadow-caustics are one setting (bit for
# bit), in the EXR's metadata; off leaves a point light's caustic out; bad values are one line.
caustics = _json.load(open(os.path.join(SOURCE, "scenes", "caustics.json")))
caustics["render"]["shadowCaustics"] = "off"
open(out("caustics-off.json"), "w").write(_json.dumps(caustics))
a = run("render", out("caustics-off.json"), *small, "--out", out("c-off.exr"))
b = run("render", os.path.join(SOURCE, "scenes", "caustics.json"), *small, "--shadow-caustics", "off", "--out", out("c-off-cli.exr"))
c = run("render", os.path.join(SOURCE, "scenes", "caustics.json"), *small, "--out", out("c-delta.pfm"))
d = run("render", out("caustics-off.json"), *small, "--out", out("c-off.pfm"))
check("shadow caustics: render.shadowCaustics off = --shadow-caustics off (metadata off), and the default (all) adds the caustic",
      a.returncode == 0 and b.returncode == 0 and c.returncode == 0 and d.returncode == 0
      and exr_attributes(out("c-off.exr")).get("facet:shadowCaustics") == "off"
      and exr_attributes(out("c-off-cli.exr")).get("facet:shadowCaustics") == "off"
      and sum(read_pfm(out("c-delta.pfm"))[2]) > sum(read_pfm(out("c-off.pfm"))[2]), a.stderr + b.stderr + c.stderr)
r = run("render", "--shadow-caustics", "on", "--out", out("bad.png"))
check("--shadow-caustics on is one line, exit 2", r.returncode == 2 and one_line_error(r) and "off, delta or all" in r.stderr
      and not os.path.exists(out("bad.png")), r.stderr)
caustics["render"]["shadowCaustics"] = True
open(out("caustics-bad.json"), "w").write(_json.dumps(caustics))
r = run("render", out("caustics-bad.json"), "--out", out("bad.png"))
check("render.shadowCaustics true is one line naming the file and the key", r.returncode == 2 and one_line_error(r)
      and "caustics-bad.json" in r.stderr and "/render/shadowCaustics" in r.stderr, r.stderr)
caustics["render"]["shadowCaustics"] = "all"
caustics["materials"]["floor"]["receivesCaustics"] = "yes"
open(out("caustics-bad.json"), "w").write(_json.dumps(caustics))
r = run("render", out("caustics-bad.json"), "--out", out("bad.png"))
check("a material's receivesCaustics \"yes\" is one line naming the key", r.returncode == 2 and one_line_error(r)
      and "receivesCaustics" in r.stderr and "true or false" in r.stderr, r.stderr)
r = run("render", "--width", "16", "--height", "16", "--spp", "1", "--filter", "gaussian", "--out", out("g.exr"))
check("--filter gaussian and .exr output", r.returncode == 0 and exr_attributes(out("g.exr")).get("facet:filter") == "gaussian", r.stderr)
for strategy in ("mis", "light", "brdf"):
    r = run("render", "--width", "8", "--height", "8", "--spp", "1", "--light-sampling", strategy, "--env-sampling", "uniform", "--out", out("s.png"), "-q")
    check("--light-sampling %s" % strategy, r.returncode == 0, r.stderr)

# Progress: plain lines when stderr is not a terminal; nothing with --quiet.
r = run("render", "--width", "320", "--height", "180", "--spp", "48", "--out", out("p.png"))
check("progress lines when not a terminal", "% after" in r.stderr and "ETA" in r.stderr and "camera samples/s" in r.stdout, r.stderr)
r = run("render", "--width", "160", "--height", "90", "--spp", "16", "--out", out("p.png"), "--quiet")
check("--quiet prints nothing", r.stdout == "" and r.stderr == "", r.stdout + r.stderr)

# Ctrl-C: the image so far, with its true spp.
# A pass is 2^18 camera samples; on a loaded machine or in the sanitizer build the first one can
# take longer than the first wait, and a signal before it ends leaves nothing to write (which the
# renderer says, exit 130): then wait longer.
png = out("interrupted.png")
for wait in (2.0, 8.0, 30.0):
    p = subprocess.Popen([FACET, "render", "--width", "320", "--height", "180", "--spp", "100000", "--out", png],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(wait)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    if not (p.returncode == 130 and "before the first pass completed" in stderr):
        break
    check("SIGINT before the first pass: nothing written, said so", not os.path.exists(png) and "nothing written" in stderr, stderr)
attrs = exr_attributes(out("interrupted.exr")) if os.path.exists(out("interrupted.exr")) else {}
spp = int(attrs.get("facet:spp", "0"))
check("SIGINT: exit 130, PNG and EXR written", p.returncode == 130 and os.path.exists(png), "rc %s %s" % (p.returncode, stderr))
check("SIGINT: the EXR says how many samples it holds", 0 < spp < 100000 and attrs.get("facet:interrupted") == "true"
      and attrs.get("facet:sppRequested") == "100000", str(attrs))
check("SIGINT: the statistics say so", "interrupted" in stdout, stdout)
check("SIGINT: no temporary files left", not [f for f in os.listdir(tmp) if ".tmp-" in f], str(os.listdir(tmp)))

# Loading a scene file is announced, and timed.
r = run("render", os.path.join(SOURCE, "scenes", "cornell.json"), "--width", "16", "--height", "16", "--spp", "1", "--out", out("c.png"))
check("render says how long loading the scene file took (the 'loading' line is for terminals only)", r.returncode == 0
      and "loaded" in r.stderr and "cornell.json in" in r.stderr and "loading" not in r.stderr, r.stderr)

# A time budget: passes until it is spent, the true spp in the metadata, exit 0; --stats says where
# the time went.
png = out("budget.png")
t = time.time()
r = run("render", "--width", "160", "--height", "90", "--time", "1.5", "--stats", "--quiet", "--out", png)
elapsed = time.time() - t
attrs = exr_attributes(out("budget.exr")) if os.path.exists(out("budget.exr")) else {}
check("--time 1.5: exit 0, stopped by the budget, true spp recorded", r.returncode == 0 and attrs.get("facet:timeLimited") == "true"
      and int(attrs.get("facet:spp", "0")) > 1 and attrs.get("facet:interrupted") == "false", r.stderr + str(attrs))
check("--time 1.5 takes about 1.5 s (under 30 s here)", elapsed < 30, "%.1f s" % elapsed)
check("--stats prints the breakdown", "set-up (BVH, lights, materials)" in r.stdout and "stopped by --time" in r.stdout, r.stdout)
r = run("render", "--time", "-1", "--out", png)
check("--time -1 is refused", r.returncode == 2 and one_line_error(r), r.stderr)

# AOV layers for denoisers in the EXR; a PFM cannot hold them; unknown names are refused.
def exr_channels(path):
    with open(path, "rb") as f:
        data = f.read()
    at = data.index(b"channels\0chlist\0")
    pos = at + len(b"channels\0chlist\0") + 4
    names = []
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        names.append(data[pos:end].decode())
        pos = end + 1 + 16
    return names
r = run("render", "--width", "24", "--height", "16", "--spp", "2", "--aov", "albedo,normal,depth", "--out", out("aov.exr"))
check("--aov albedo,normal,depth adds the layers", r.returncode == 0 and
      sorted(exr_channels(out("aov.exr"))) == ["B", "G", "N.X", "N.Y", "N.Z", "R", "Z", "albedo.B", "albedo.G", "albedo.R"],
      r.stderr + str(exr_channels(out("aov.exr")) if os.path.exists(out("aov.exr")) else ""))
r = run("render", "--width", "24", "--height", "16", "--spp", "2", "--aov", "depth", "--out", out("aov.pfm"))
check("--aov with a PFM is refused", r.returncode == 2 and one_line_error(r) and "PFM" in r.stderr and not os.path.exists(out("aov.pfm")), r.stderr)
r = run("render", "--width", "24", "--height", "16", "--spp", "2", "--aov", "motion", "--out", out("aov.exr"))
check("--aov motion is refused", r.returncode == 2 and one_line_error(r) and "motion" in r.stderr, r.stderr)

# The film memory limit.
r = run("render", "--width", "60000", "--height", "60000", "--out", out("huge.png"))
check("a 60000x60000 film is refused", r.returncode == 2 and one_line_error(r) and "GiB" in r.stderr and not os.path.exists(out("huge.png")), r.stderr)
r = run("render", "--width", "64", "--height", "64", "--spp", "1", "--film-limit-gb", "0.0001", "--out", out("lim.png"))
check("--film-limit-gb is enforced", r.returncode == 2 and "limit" in r.stderr, r.stderr)
r = run("render", "--width", "64", "--height", "64", "--spp", "1", "--film-limit-gb", "0.0001", "--force", "--out", out("lim.png"), "-q")
check("--force renders past the limit", r.returncode == 0 and os.path.exists(out("lim.png")), r.stderr)

# Bad input: exit 2, one line that names the file, and no output file.
bad = {
    "truncated.json": '{"shapes": [{"type": "sphere", "radius": 1',
    "unknown.json": '{"shapes": [], "lihgts": []}',
    "nan.json": '{"shapes": [{"type": "sphere", "radius": NaN}]}',
    "negative.json": '{"shapes": [{"type": "sphere", "radius": -2}]}',
    "huge.json": '{"render": {"width": 99999999}, "shapes": [{"type": "sphere"}]}',
    "missing_env.json": '{"environment": {"type": "map", "file": "nowhere.hdr"}, "shapes": [{"type": "sphere"}]}',
    "truncated.gltf": '{"asset": {"version": "2.0"}, "meshes": [',
    "garbage.glb": "glTF\x02\x00\x00\x00\xff\xff\xff\xff",
    "bad.obj": "v 0 0 0\nv 1 0 0\nf 1 2 5\n",
    "broken_env.hdr": "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 4\n\x01\x02",
}
for name, text in bad.items():
    path = out(name)
    with open(path, "w", encoding="latin-1") as f:
        f.write(text)
    dest = out("bad-" + name + ".png")
    args = ["render", "--env", path, "--out", dest] if name.endswith(".hdr") else ["render", path, "--out", dest]
    r = run(*args)
    check("bad input %s: exit 2, one line naming it, no output" % name,
          r.returncode == 2 and one_line_error(r) and name in r.stderr and not os.path.exists(dest) and not os.path.exists(dest[:-4] + ".exr"),
          "rc %d: %s" % (r.returncode, r.stderr))
for args, what in [(["render", out("nothing.json")], "no such scene file"), (["render", out("x.txt")], "no such scene file"),
                   (["render", "--env", out("nowhere.exr")], "nowhere.exr"), (["render", "--filter", "tent"], "--filter"),
                   (["render", "--light-sampling", "none"], "--light-sampling"), (["render", "--env-strength", "nan"], "")]:
    r = run(*args, "--out", out("never.png"))
    check("bad option %s" % " ".join(args[1:]), r.returncode == 2 and what in r.stderr and not os.path.exists(out("never.png")), r.stderr)

# The real glTF models and HDR environments, where ../shared/data is present.
if os.path.isdir(SHARED):
    for model, env in (("DamagedHelmet.glb", "museum.exr"), ("MetalRoughSpheresNoTextures.glb", "hall_1024x512.hdr")):
        png = out(model + ".png")
        r = run("render", os.path.join(SHARED, "gltf", model), "--env", os.path.join(SHARED, "env", env),
                "--width", "64", "--height", "64", "--spp", "4", "--out", png)
        check("shared %s under %s renders" % (model, env), r.returncode == 0 and os.path.exists(png), r.stderr)
else:
    print("skip shared glTF models: ../shared/data is absent")

# Measured BRDFs: tabulate, query, verify, render; malformed files exit 2.
merl = out("copper.binary")
r = run("brdf", "tabulate", "roughness=0.3,metallic=1,baseColor=0.95/0.64/0.54", "--out", merl)
check("brdf tabulate writes a 34,992,012-byte MERL file", r.returncode == 0 and os.path.getsize(merl) == 34992012, r.stderr)
q = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0,0.6,0.8,0,-0.6,0.8\n0.6,0,0.8,0,0,1\n"
a = subprocess.run([FACET, "brdf", "eval", "--measured", merl], input=q, capture_output=True, text=True)
b = subprocess.run([FACET, "brdf", "eval", "roughness=0.3"], input=q, capture_output=True, text=True)
d = subprocess.run([FACET, "brdf", "eval"], input="roughness,metallic,baseColor_r,baseColor_g,baseColor_b," + q.replace("\n0", "\n0.3,1,0.95,0.64,0.54,0"), capture_output=True, text=True)
rows_m = [list(map(float, l.split(","))) for l in a.stdout.strip().split("\n")[1:]] if a.returncode == 0 else []
rows_d = [list(map(float, l.split(","))) for l in d.stdout.strip().split("\n")[1:]] if d.returncode == 0 else []
check("brdf eval --measured matches the analytic material within the table's resolution",
      len(rows_m) == 2 and len(rows_d) == 2 and all(abs(x - y) <= 0.05 * max(y, 0.05) for rm, rd in zip(rows_m, rows_d) for x, y in zip(rm, rd)),
      a.stdout + a.stderr + d.stdout + d.stderr)
for sub, cols in (("sample", "wo_x,wo_y,wo_z,u1,u2,u3\n0,0.6,0.8,0.3,0.7,0.5\n"), ("pdf", q)):
    r = subprocess.run([FACET, "brdf", sub, "--measured", merl, "--trilinear"], input=cols, capture_output=True, text=True)
    check("brdf %s --measured --trilinear" % sub, r.returncode == 0 and len(r.stdout.strip().split("\n")) == cols.count("\n"), r.stderr)
r = subprocess.run([FACET, "brdf", "eval", "--measured", merl], input="roughness," + q.replace("\n0", "\n0.5,0"), capture_output=True, text=True)
check("brdf eval --measured refuses material columns", r.returncode == 2 and one_line_error(r) and "roughness" in r.stderr, r.stderr)
# The measured file through every plot view, beside an analytic material; polar's numbers are
# the measured BRDF's own (facet brdf eval --measured on the same directions).
for view in ("polar", "slice", "lobe", "albedo", "sphere"):
    png, csv = out("measured-%s.png" % view), out("measured-%s.csv" % view)
    extra = ["--samples", "2000"] if view == "albedo" else []
    r = run("plot", view, "roughness=0.3,metallic=1,baseColor=0.95/0.64/0.54,name=analytic", "--measured", merl,
            "--out", png, "--csv", csv, "--width", "320", "--height", "240", *extra)
    names = set(l.split(",")[0] for l in open(csv).read().strip().split("\n")[1:]) if r.returncode == 0 and os.path.exists(csv) else set()
    check("plot %s --measured draws the measured file beside the material" % view,
          r.returncode == 0 and os.path.getsize(png) > 1000 and ("copper.binary" in names or view in ("slice", "lobe", "sphere")), r.stderr)
lines = open(out("measured-polar.csv")).read().strip().split("\n")
hdr = lines[0].split(",")
mrows = [l.split(",") for l in lines[1:] if l.startswith("copper.binary")][::40]
q = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n" + "".join(",".join(r[hdr.index(k)] for k in ("wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z")) + "\n" for r in mrows)
e = subprocess.run([FACET, "brdf", "eval", "--measured", merl], input=q, capture_output=True, text=True)
evals = [list(map(float, l.split(","))) for l in e.stdout.strip().split("\n")[1:]] if e.returncode == 0 else []
check("plot polar --measured values equal brdf eval --measured (%d rows)" % len(mrows),
      len(evals) == len(mrows) > 3 and all(abs(float(r[hdr.index("f_r")]) - v[0]) <= 1e-6 * max(1.0, v[0]) for r, v in zip(mrows, evals)), e.stderr)
r = run("verify", "--measured", merl, "-n", "50000", "--pairs", "2000")
check("verify --measured passes a tabulated material", r.returncode == 0 and "PASS" in r.stdout, r.stdout[-400:] + r.stderr)
with open(out("measured.json"), "w") as f:
    f.write('{"environment": {"type": "sky"}, "materials": {"cu": {"measured": "copper.binary", "lookup": "trilinear"}},'
            ' "shapes": [{"type": "sphere", "radius": 1, "material": "cu"}]}')
r = run("render", out("measured.json"), "--width", "32", "--height", "32", "--spp", "4", "--out", out("measured.png"))
check("a scene with a measured material renders", r.returncode == 0 and os.path.exists(out("measured.png")), r.stderr)
import json
r = run("fit", merl, "--bins", "400", "--compare", out("fit.png"), "--out", out("fit.json"), "--fix", "subsurface=0")
fitted = json.loads(r.stdout) if r.returncode == 0 else {}
check("fit prints the material as JSON, recovers it, writes the comparison", r.returncode == 0 and abs(fitted.get("roughness", 9) - 0.3) < 0.02
      and abs(fitted.get("metallic", 9) - 1) < 0.05 and fitted.get("subsurface") == 0 and "RMS log error" in r.stderr
      and os.path.exists(out("fit.png")) and json.load(open(out("fit.json"))) == fitted, r.stdout + r.stderr)
with open(out("fitted-scene.json"), "w") as f:
    json.dump({"materials": {"fit": fitted}, "shapes": [{"type": "sphere", "material": "fit"}]}, f)
r = run("render", out("fitted-scene.json"), "--width", "16", "--height", "16", "--spp", "1", "--out", out("fitted.png"))
check("the fitted material is usable directly in a scene", r.returncode == 0, r.stderr)
for bad in (["--fix", "roughnes=0.3"], ["--fix", "roughness=2"], ["--fix", "roughness=abc"], ["--model", "phong"]):
    r = run("fit", merl, "--bins", "100", *bad)
    check("fit %s is refused" % " ".join(bad), r.returncode == 2 and one_line_error(r), r.stderr)
with open(merl, "r+b") as f:
    f.truncate(34992012 - 8)
for args in (["brdf", "eval", "--measured", merl], ["verify", "--measured", merl], ["render", out("measured.json"), "--out", out("m2.png")], ["fit", merl]):
    r = subprocess.run([FACET, *args], input=q, capture_output=True, text=True)
    check("truncated MERL file: %s exits 2 naming it" % args[0], r.returncode == 2 and one_line_error(r) and "copper.binary" in r.stderr
          and "truncated" in r.stderr and not os.path.exists(out("m2.png")), r.stderr)
os.remove(merl)

print("render cli: %d checks failed" % len(failures))
sys.exit(1 if failures else 0)
