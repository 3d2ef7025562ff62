#!/usr/bin/env python3
"""RGL measured BRDFs (`.bsdf`, bsdf/rgl.h) through the command line's doors: brdf eval / sample /
pdf / albedo --measured, verify --measured (one row: the criteria reported), plot --measured, fit
FILE.bsdf (Disney, and a .brdf file's parameters), a scene's {"measured": FILE.bsdf} — rendered in a white furnace, where a sphere's centre
shows its albedo at normal view — and a broken file's one-line error. Skips (exit 77) without
../shared/data/rgl.

usage: test_rgl.py FACET_BINARY SOURCE_DIR
"""
import json
import math
import os
import struct
import sys
import tempfile

from cli_common import check, failures, one_line_error, run

SRC = os.path.abspath(sys.argv[2])
RGL = os.path.join(SRC, "..", "shared", "data", "rgl")
if not os.path.isdir(RGL):
    print(f"SKIP: {RGL} is absent")
    sys.exit(77)
tmp = tempfile.mkdtemp(prefix="facet-rgl-")
paper, gold = os.path.join(RGL, "paper_white_rgb.bsdf"), os.path.join(RGL, "vch_golden_yellow_rgb.bsdf")

# sample, then pdf and eval at the sampled direction: the same density and f.
r = run("brdf", "sample", "--measured", gold, stdin="wo_x,wo_y,wo_z,u1,u2,u3\n0.6,0,0.8,0.3,0.7,0.9\n0.2,0.1,0.974679,0.6,0.2,0.5\n")
rows = [list(map(float, l.split(","))) for l in r.stdout.strip().split("\n")[1:]] if r.returncode == 0 else []
check("brdf sample --measured FILE.bsdf", len(rows) == 2 and all(row[3] > 0 for row in rows), r.stdout + r.stderr)
pairs = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n" + "".join(f"{wo},{row[0]:.9g},{row[1]:.9g},{row[2]:.9g}\n"
                                                   for wo, row in zip(("0.6,0,0.8", "0.2,0.1,0.974679"), rows))
p = run("brdf", "pdf", "--measured", gold, stdin=pairs)
pdfs = [float(l) for l in p.stdout.strip().split("\n")[1:]] if p.returncode == 0 else []
check("brdf pdf --measured at the sampled wi is the sample's pdf", len(pdfs) == 2
      and all(abs(a - row[3]) <= 1e-3 * row[3] for a, row in zip(pdfs, rows)), p.stdout + p.stderr)
r = run("brdf", "eval", "--measured", gold, "--trilinear", stdin=pairs)
check("--trilinear with an RGL file: one line, exit 2", r.returncode == 2 and one_line_error(r) and "MERL" in r.stderr, r.stderr)
r = run("brdf", "eval", "--measured", gold, stdin="roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.5,0,0,1,0,0,1\n")
check("material columns with an RGL file: exit 2", r.returncode == 2 and one_line_error(r), r.stderr)

# albedo at three views (reported); the paper reflects most of what arrives, the paint less.
albedo = {}
for name, path in (("paper", paper), ("gold", gold)):
    r = run("brdf", "albedo", "--measured", path, "-n", "200000", stdin="wo_x,wo_y,wo_z\n0,0,1\n0.707107,0,0.707107\n0.939693,0,0.342020\n")
    albedo[name] = [list(map(float, l.split(","))) for l in r.stdout.strip().split("\n")[1:]] if r.returncode == 0 else []
    print(f"{name}: albedo at 0, 45, 70 deg: " + ", ".join(f"{row[1]:.4f} +- {row[4]:.4f}" for row in albedo[name]))
check("paper's albedo is 0.7-0.95 at every view", len(albedo["paper"]) == 3 and all(0.7 < row[1] < 0.95 for row in albedo["paper"]), str(albedo))
check("the paint's albedo is below the paper's", len(albedo["gold"]) == 3 and albedo["gold"][0][1] < albedo["paper"][0][1], str(albedo))

# verify: one row, the criteria reported, exit 0 (the sampler passes).
r = run("verify", "--measured", gold, "-n", "100000", "--pairs", "2000")
row = [l for l in r.stdout.split("\n") if l.startswith("vch_golden_yellow_rgb") and "criteria" not in l and "f>=0" in l]
check("verify --measured FILE.bsdf: one row, exit 0", r.returncode == 0 and len(row) == 1, r.stdout[-800:] + r.stderr)
print("verify: " + (row[0] if row else "?"))

# plot: the file beside a material; polar's numbers are brdf eval's.
png, csv = os.path.join(tmp, "polar.png"), os.path.join(tmp, "polar.csv")
r = run("plot", "polar", "roughness=0.3", "--measured", gold, "--out", png, "--csv", csv)
labels = {l.split(",")[0] for l in open(csv).read().strip().split("\n")[1:]} if r.returncode == 0 else set()
check("plot polar --measured FILE.bsdf", r.returncode == 0 and "vch_golden_yellow_rgb.bsdf" in labels, r.stderr + str(labels))

# fit: the Disney parameters for each (printed with the residual).
fit_roughness = {}
for name, path in (("paper", paper), ("gold", gold)):
    r = run("fit", path, "--bins", "1000", "-q")
    fitted = json.loads(r.stdout) if r.returncode == 0 else {}
    check(f"fit {name}.bsdf prints a material", "roughness" in fitted, r.stdout + r.stderr)
    print(f"fit {name}: " + r.stderr.strip().split("\n")[-1] + " " + json.dumps({k: fitted.get(k) for k in ("baseColor", "metallic", "roughness", "specular")}))
    if name == "paper":
        # Near-diffuse with a forward-scattering rise at grazing: rough (a white rough metal and a
        # white diffuse are both near it; which the fit picks is the data's, not checked).
        check("the paper fits as rough", fitted.get("roughness", 0) > 0.5, str(fitted))
        fit_roughness[name] = fitted.get("roughness", 0)
    else:
        check("the paint fits as glossier than the paper", fitted.get("roughness", 1) < fit_roughness["paper"] - 0.3, str(fitted))
    fit_roughness[name] = fitted.get("roughness", 0)

# fit a .brdf file's parameters to the paint (ward.brdf, anisotropic Ward): the data are isotropic
# and glossy, so the two widths come out alike and small.
r = run("fit", gold, "--brdf", os.path.join(SRC, "tests", "data", "brdf", "ward.brdf"), "--bins", "300", "--starts", "8", "-q")
ward = json.loads(r.stdout).get("params", {}) if r.returncode == 0 else {}
ax, ay = ward.get("alpha_x", 1), ward.get("alpha_y", 0)
check("fit FILE.bsdf --brdf ward.brdf: isotropic, glossy widths", ax < 0.3 and ay < 0.3 and abs(ax - ay) < 0.1 * max(ax, ay), r.stdout + r.stderr)
print(f"fit gold --brdf ward.brdf: {json.dumps(ward)}; " + r.stderr.strip().split("\n")[-1])

# A furnace: a white environment of radiance 1, one bounce; the sphere's centre faces the camera,
# so its pixels show the albedo at normal view (the centre 2 x 2 of 64 x 64 pixels: views within
# 2 deg; the paper's albedo dips from 0.8334 at 0 deg to 0.829 at 12 deg, so wider would be lower).
scene = {
    "camera": {"position": [0, 0, 40], "lookAt": [0, 0, 0], "fov": 3},
    "render": {"width": 64, "height": 64, "spp": 1024, "maxDepth": 1},
    "environment": {"type": "uniform", "color": [1, 1, 1]},
    "materials": {"paper": {"measured": paper}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "paper"}],
}
sp, pfm = os.path.join(tmp, "furnace.json"), os.path.join(tmp, "furnace.pfm")
json.dump(scene, open(sp, "w"))
r = run("render", sp, "--out", pfm, "-q")
ok = r.returncode == 0 and os.path.exists(pfm)
centre = None
if ok:
    data = open(pfm, "rb").read()
    header = data.split(b"\n", 3)
    w, h = map(int, header[1].split())
    scale = float(header[2])
    pixels = struct.unpack(("<" if scale < 0 else ">") + "f" * (3 * w * h), header[3][:12 * w * h])
    vals = [pixels[3 * (y * w + x) + 1] for y in range(h // 2 - 1, h // 2 + 1) for x in range(w // 2 - 1, w // 2 + 1)]
    centre = sum(vals) / len(vals)
    spread = math.sqrt(sum((v - centre) ** 2 for v in vals) / (len(vals) - 1) / len(vals))
    a0, se0 = albedo["paper"][0][1], albedo["paper"][0][4]  # green
    print(f"furnace: the paper sphere's centre {centre:.4f} +- {spread:.4f} (4 pixels x 1024 spp); brdf albedo at normal view {a0:.4f} +- {se0:.4f}")
    ok = abs(centre - a0) < 4 * math.hypot(spread, se0) + 1e-3
check("a furnace render of an RGL sphere shows its albedo", ok, r.stderr)

# tabulate: the RGL model at MERL's bin centres; the table reads back (nearest lookup) as f at a
# bin centre, which for a smooth lobe is close to the model anywhere near it.
binary = os.path.join(tmp, "paper.binary")
r = run("brdf", "tabulate", paper, "--out", binary)
check("brdf tabulate FILE.bsdf writes a MERL table", r.returncode == 0 and os.path.getsize(binary) > 30_000_000, r.stderr)
q = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.3,0.1,0.948683,-0.5,0.2,0.842615\n0,0,1,0.6,0,0.8\n"
m = run("brdf", "eval", "--measured", binary, "--trilinear", stdin=q)
g = run("brdf", "eval", "--measured", paper, stdin=q)
mv = [list(map(float, l.split(","))) for l in m.stdout.strip().split("\n")[1:]] if m.returncode == 0 else []
gv = [list(map(float, l.split(","))) for l in g.stdout.strip().split("\n")[1:]] if g.returncode == 0 else []
check("the tabulated paper matches the RGL file (trilinear, within 3 %)", len(mv) == 2 and len(gv) == 2
      and all(abs(a - b) <= 0.03 * b for ra, rb in zip(mv, gv) for a, b in zip(ra, rb)), m.stdout + g.stdout + m.stderr)

# A broken file: one line naming the file and the field, exit 2.
bad = os.path.join(tmp, "bad.bsdf")
with open(paper, "rb") as f:
    open(bad, "wb").write(f.read()[:300000])
r = run("brdf", "eval", "--measured", bad, stdin="wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0,0,1,0,0,1\n")
check("a truncated .bsdf: one line naming the file and the field, exit 2",
      r.returncode == 2 and one_line_error(r) and "bad.bsdf" in r.stderr and "field 'vndf'" in r.stderr, r.stderr)

print("rgl: %d checks failed" % len(failures) if failures else "rgl: all checks passed")
sys.exit(1 if failures else 0)
