#!/usr/bin/env python3
"""End-to-end tests of BRDF Explorer .brdf files through every door of the command line:
verify's table, brdf eval/sample/pdf/albedo, plot, fit, and a scene. Skips (exit 77) where no OpenGL
4.3 context can be had, and the shared-file checks where ../shared/data is absent.

usage: test_brdf_files.py FACET_BINARY SOURCE_DIR
"""
import json
import math
import os
import re
import sys
import tempfile

from cli_common import check, failures, one_line_error, run

SRC = os.path.abspath(sys.argv[2])
SHARED = os.path.join(SRC, "..", "shared", "data", "brdf-explorer")
OWN = os.path.join(SRC, "tests", "data", "brdf")
tmp = tempfile.mkdtemp(prefix="facet-brdf-files-")

probe = run("brdf", "eval", "--brdf", os.path.join(OWN, "ward.brdf"), stdin="wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0,0,1,0,0,1\n")
if probe.returncode != 0 and "OpenGL" in probe.stderr:
    print("skipped: " + probe.stderr.strip())
    sys.exit(77)
check("brdf eval --brdf ward.brdf", probe.returncode == 0, probe.stderr)

# eval: the GLSL's own value. Ward at wo = wi = N: rho_d/pi + rho_s/(4 pi ax ay).
rows = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0,0,1,0,0,1\n0.6,0,0.8,0,0.6,0.8\n"
r = run("brdf", "eval", "--brdf", os.path.join(OWN, "ward.brdf"), "--param", "rho_d=0.3", "--param", "alpha_x=0.5", stdin=rows)
lines = r.stdout.strip().split("\n")
f = float(lines[1].split(",")[0]) if r.returncode == 0 else -1
check("eval is the GLSL's value (Ward at normal incidence)", abs(f - (0.3 / math.pi + 0.2 / (4 * math.pi * 0.5 * 0.2))) < 1e-6 * f,
      r.stdout + r.stderr)
r = run("brdf", "eval", "--brdf", os.path.join(OWN, "ward.brdf"), "--param", "alpha_x=5", stdin=rows)
check("a parameter out of its range: one line naming the file, exit 2",
      r.returncode == 2 and one_line_error(r) and "ward.brdf" in r.stderr and "[0.01, 1]" in r.stderr, r.stderr)
r = run("brdf", "eval", "--brdf", os.path.join(OWN, "ward.brdf"), "--param", "beta=1", stdin=rows)
check("an unknown parameter: one line, exit 2", r.returncode == 2 and one_line_error(r) and "beta" in r.stderr, r.stderr)
r = run("brdf", "eval", "--brdf", os.path.join(OWN, "ward.brdf"), stdin="roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.5,0,0,1,0,0,1\n")
check("material columns are refused with --brdf", r.returncode == 2 and "roughness" in r.stderr, r.stderr)

# sample -> pdf consistency, and the weight is f cos / pdf with the GLSL's f.
r = run("brdf", "sample", "--brdf", os.path.join(OWN, "ward.brdf"), stdin="wo_x,wo_y,wo_z,u1,u2,u3\n0.6,0,0.8,0.3,0.7,0.9\n")
wi_x, wi_y, wi_z, pdf, w_r, w_g, w_b = map(float, r.stdout.strip().split("\n")[1].split(","))
r = run("brdf", "pdf", "--brdf", os.path.join(OWN, "ward.brdf"), stdin="wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.6,0,0.8,%.9g,%.9g,%.9g\n" % (wi_x, wi_y, wi_z))
pdf2 = float(r.stdout.strip().split("\n")[1])
check("sample's pdf equals pdf at the sampled direction", abs(pdf2 - pdf) <= 1e-4 * pdf, "%g vs %g" % (pdf, pdf2))
r = run("brdf", "eval", "--brdf", os.path.join(OWN, "ward.brdf"), stdin="wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.6,0,0.8,%.9g,%.9g,%.9g\n" % (wi_x, wi_y, wi_z))
fr = float(r.stdout.strip().split("\n")[1].split(",")[0])
check("sample's weight is the GLSL's f cos / pdf", abs(w_r - fr * wi_z / pdf) <= 1e-4 * w_r, "%g vs %g" % (w_r, fr * wi_z / pdf))

# Malformed files and GLSL errors: one line naming the file and its line, exit 2, no output.
bad = os.path.join(tmp, "bad.brdf")
open(bad, "w").write("analytic\n::begin parameters\nfloat a 1 0 0.5\n::end parameters\n::begin shader\nvec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) { return vec3(a); }\n::end shader\n")
out = os.path.join(tmp, "out.csv")
r = run("brdf", "eval", "--brdf", bad, "--out", out, stdin=rows)
check("malformed .brdf: one line with file:line, exit 2, no output", r.returncode == 2 and one_line_error(r) and bad + ":3:" in r.stderr
      and not os.path.exists(out), r.stderr)
glsl = os.path.join(tmp, "glsl.brdf")
open(glsl, "w").write("analytic\n::begin shader\nvec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) {\n  return vec3(nope);\n}\n::end shader\n")
r = run("verify", glsl)
check("a GLSL error: one line on the .brdf file's own line, exit 2", r.returncode == 2 and one_line_error(r) and glsl + ":4: GLSL:" in r.stderr, r.stderr)
r = run("verify", os.path.join(tmp, "missing.brdf"))
check("a missing file: one line naming it, exit 2", r.returncode == 2 and one_line_error(r) and "missing.brdf" in r.stderr, r.stderr)

# A scene with a .brdf material renders; an anisotropic one is refused with its reason.
scene = {
    "camera": {"position": [0, 0, 4], "lookAt": [0, 0, 0], "fov": 30},
    "render": {"width": 32, "height": 24, "spp": 4},
    "environment": {"type": "uniform", "color": [1, 1, 1]},
    "materials": {"ward": {"brdf": os.path.join(OWN, "ward.brdf"), "params": {"rho_d": 0.5, "alpha_x": 0.3, "alpha_y": 0.3}}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "ward"}],
}
sp = os.path.join(tmp, "scene.json")
json.dump(scene, open(sp, "w"))
png = os.path.join(tmp, "scene.png")
r = run("render", sp, "--out", png, "-q")
check("a scene with a .brdf material renders", r.returncode == 0 and os.path.exists(png), r.stderr)
scene["materials"]["ward"]["params"]["alpha_y"] = 0.05
json.dump(scene, open(sp, "w"))
r = run("render", sp, "--out", os.path.join(tmp, "aniso.png"), "-q")
check("an anisotropic .brdf in a scene: one line, exit 2", r.returncode == 2 and one_line_error(r) and "anisotropic" in r.stderr
      and "/materials/ward/brdf" in r.stderr, r.stderr)
scene["materials"]["ward"]["params"] = {"rho_d": "x"}
json.dump(scene, open(sp, "w"))
r = run("render", sp, "--out", os.path.join(tmp, "x.png"), "-q")
check("a non-number parameter in a scene: one line naming its place", r.returncode == 2 and "/materials/ward/params/rho_d" in r.stderr, r.stderr)

# tabulate: the file's GLSL at MERL's bin centres; the table reads back as a measured BRDF whose
# value at a bin centre is the GLSL's there (nearest lookup: exactly the stored value).
binary = os.path.join(tmp, "ward.binary")
r = run("brdf", "tabulate", os.path.join(OWN, "ward.brdf"), "--param", "alpha_x=0.3", "--param", "alpha_y=0.3", "--out", binary)
check("brdf tabulate FILE.brdf writes a MERL file", r.returncode == 0 and os.path.getsize(binary) == 34992012, r.stdout + r.stderr)
pair = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0,0,1,0,0,1\n"
m = run("brdf", "eval", "--measured", binary, stdin=pair)
g = run("brdf", "eval", "--brdf", os.path.join(OWN, "ward.brdf"), "--param", "alpha_x=0.3", "--param", "alpha_y=0.3",
        stdin="wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.00872654,0,0.999962,-0.00872654,0,0.999962\n")
fm, fg = (float(x.stdout.strip().split("\n")[1].split(",")[0]) if x.returncode == 0 else -1 for x in (m, g))
check("the tabulated file reads the GLSL near the specular peak (within MERL's float64 scale)", abs(fm - fg) < 2e-3 * fg, "%g vs %g" % (fm, fg))

# A file's own sampler (isFunc): verify checks that f cos/pdf at its samples is unbiased; a pdf 10 %
# too large on one side fails the file.
own = [os.path.join(OWN, n + ".brdf") for n in ("lambert_sampled", "phong_sampled")]
r = run("verify", *own, "-n", "20000", "--pairs", "1000", "-q")
check("verify: the files' own samplers are unbiased", r.returncode == 0 and r.stdout.count(" unbiased: worst |z|") == 2, r.stdout[-1500:])
biased = os.path.join(tmp, "phong_biased.brdf")
with open(biased, "w") as fh:
    fh.write(open(own[1]).read().replace("    pdf = phongPdf(wi, normal);", "    pdf = phongPdf(wi, normal) * (wi.y > 0 ? 1.1 : 1.0);"))
r = run("verify", biased, "-n", "20000", "--pairs", "1000", "-q")
check("verify: a biased own sampler fails the file, exit 1", r.returncode == 1 and "BIASED" in r.stdout and "FAIL (own sampler)" in r.stdout,
      r.stdout[-1500:])

# fit: a .brdf file's parameters to another .brdf (Ward at other values: recovered), to a facet
# material and to measured data; printed as a scene material that renders.
ward = os.path.join(OWN, "ward.brdf")
fit_json = os.path.join(tmp, "fit.json")
r = run("fit", ward, "--target-param", "rho_d=0.3", "--target-param", "alpha_x=0.35", "--target-param", "alpha_y=0.35",
        "--brdf", ward, "--starts", "3", "--bins", "600", "-q", "--out", fit_json)
fitted = json.loads(r.stdout) if r.returncode == 0 else {}
p = fitted.get("params", {})
check("fit ward.brdf to Ward at other values recovers them", r.returncode == 0 and fitted.get("brdf") == ward
      and abs(p.get("rho_d", 0) - 0.3) < 2e-3 and abs(p.get("alpha_x", 0) - 0.35) < 2e-3 and abs(p.get("alpha_y", 0) - 0.35) < 2e-3
      and abs(p.get("rho_s", 0) - 0.2) < 2e-3 and "RMS log error" in r.stderr, r.stdout + r.stderr)
scene = os.path.join(tmp, "fitted.json")
with open(scene, "w") as fh:
    json.dump({"materials": {"fit": {k: v for k, v in fitted.items() if k != "name"}},
               "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "fit"}]}, fh)
r = run("render", scene, "--width", "16", "--height", "16", "--spp", "1", "-q", "--out", os.path.join(tmp, "fitted.png"))
check("the fitted material renders as printed", r.returncode == 0, r.stderr)
r = run("fit", "roughness=0.3,metallic=1,baseColor=0.9/0.6/0.3", "--brdf", ward, "--fix", "rho_d=0", "--starts", "3", "--bins", "600", "-q")
fitted = json.loads(r.stdout) if r.returncode == 0 else {}
m = re.search(r"RMS log error ([0-9.e+-]+) \(at the start ([0-9.e+-]+)\)", r.stderr)
check("fit ward.brdf to a facet metal: rho_d held at 0, a better error than the start", r.returncode == 0
      and fitted.get("params", {}).get("rho_d") == 0 and m and float(m.group(1)) < float(m.group(2)), r.stdout + r.stderr)
for args, word in [(["--fix", "nosuch"], "nosuch"), (["--param", "alpha_x=7"], "alpha_x"), (["--compare", os.path.join(tmp, "c.png")], "--compare")]:
    r = run("fit", "roughness=0.3", "--brdf", ward, "--starts", "1", "--bins", "100", "-q", *args)
    check(f"fit --brdf with bad {args[0]}: one line naming it, exit 2", r.returncode == 2 and one_line_error(r) and word in r.stderr, r.stderr)
r = run("fit", "roughness=0.3", "--param", "rho_d=0.2", "-q")
check("fit --param without --brdf is refused", r.returncode == 2 and one_line_error(r) and "--brdf" in r.stderr, r.stderr)
merl = os.path.join(tmp, "copper.binary")
r = run("brdf", "tabulate", "roughness=0.3,metallic=1,baseColor=0.95/0.64/0.54", "--out", merl)
r = run("fit", merl, "--brdf", ward, "--starts", "2", "--bins", "400", "-q", "--compare", os.path.join(tmp, "ward-vs-copper.png"))
check("fit ward.brdf to measured data, with its comparison picture", r.returncode == 0 and json.loads(r.stdout).get("params")
      and os.path.getsize(os.path.join(tmp, "ward-vs-copper.png")) > 1000, r.stdout[-500:] + r.stderr)

if os.path.isdir(SHARED):
    files = [os.path.join(SHARED, n + ".brdf") for n in ("lambert", "phong", "walter")]
    r = run("verify", *files, "-n", "20000", "--pairs", "2000")
    table = {}
    for l in r.stdout.split("where the criteria fail:")[0].split("\n"):  # the table's rows, not the notes below it
        if l.split() and l.split()[0] in ("lambert", "phong", "walter"):
            table[l.split()[0]] = l
    check("verify FILES: one table, exit 0 (the criteria are reported)", r.returncode == 0 and len(table) == 3, r.stdout + r.stderr)
    check("lambert holds every criterion", "f>=0 yes recip yes E<=1 yes" in table.get("lambert", ""), table.get("lambert", ""))
    check("phong (divided by N.L) is not reciprocal", "recip NO" in table.get("phong", ""), table.get("phong", ""))
    check("verify says where phong's reciprocity fails", "phong" in r.stdout.split("where the criteria fail:")[-1], r.stdout)
    r = run("verify", files[1], "-n", "20000", "--pairs", "2000", "--require", "reciprocity")  # phong alone: the same row
    check("--require reciprocity fails phong: exit 1", r.returncode == 1 and "FAIL (required)" in r.stdout, r.stdout[-400:])
    r = run("brdf", "albedo", "--brdf", os.path.join(SHARED, "lambert.brdf"), "--param", "reflectance=0.6", "-n", "40000",
            stdin="wo_x,wo_y,wo_z\n0,0,1\n0.8,0,0.6\n")
    vals = [list(map(float, l.split(","))) for l in r.stdout.strip().split("\n")[1:]]
    check("brdf albedo --brdf lambert.brdf reads its reflectance",
          r.returncode == 0 and all(abs(v[0] - 0.6) < 5 * v[3] + 1e-4 for v in vals), r.stdout + r.stderr)
    png = os.path.join(tmp, "polar.png")
    r = run("plot", "polar", os.path.join(SHARED, "walter.brdf"), "roughness=0.3", "--brdf", os.path.join(SHARED, "cooktorrance.brdf"),
            "--out", png, "--csv", os.path.join(tmp, "polar.csv"))
    labels = [l.split(",")[0] for l in open(os.path.join(tmp, "polar.csv")).read().split("\n")[1:] if l] if r.returncode == 0 else []
    check("plot polar overlays .brdf files on a Disney material", r.returncode == 0 and os.path.exists(png)
          and {"walter", "cooktorrance"} <= set(labels), r.stderr + str(set(labels)))

print("brdf files: %d checks failed" % len(failures) if failures else "brdf files: all checks passed")
sys.exit(1 if failures else 0)
