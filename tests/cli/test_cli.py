#!/usr/bin/env python3
"""End-to-end tests of the facet command line: help, exit codes, files, and bad input.

usage: test_cli.py FACET_BINARY
"""
import os
import subprocess
import sys
import tempfile

from cli_common import FACET, check, failures, one_line_error, run


tmp = tempfile.mkdtemp(prefix="facet-cli-")
good = os.path.join(tmp, "good.csv")
with open(good, "w") as f:
    f.write("roughness,metallic,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n")
    f.write("0.3,0,0,0.6,0.8,0,-0.6,0.8\n0.7,1,0.6,0,0.8,0,0,1\n")

# Help and usage.
r = run("--help")
check("--help exits 0 and shows examples", r.returncode == 0 and "Examples" in r.stdout, r.stdout + r.stderr)
for sub in (["brdf", "eval"], ["brdf", "sample"], ["brdf", "pdf"], ["verify"]):
    r = run(*sub, "--help")
    check(" ".join(sub) + " --help", r.returncode == 0 and "Example" in r.stdout, r.stdout + r.stderr)
check("--version", run("--version").stdout.startswith("facet "))
check("no command exits 2", run().returncode == 2)
check("unknown command exits 2", run("frobnicate").returncode == 2)
check("unknown option exits 2", run("verify", "--bogus").returncode == 2)

# Files in and out.
out = os.path.join(tmp, "out.csv")
r = run("brdf", "eval", "--in", good, "--out", out, "--model", "disney2012")
check("eval with files (--in, --out: the vocabulary of every subcommand)", r.returncode == 0 and os.path.exists(out), r.stderr)
h = run("brdf", "--help").stdout
check("brdf --help lists its own examples", "facet brdf sample" in h and "facet brdf tabulate" in h and "facet render" not in h, h)
# The old spellings --input/--output stay as hidden aliases (used below), out of --help.
h = run("brdf", "eval", "--help").stdout
check("brdf eval --help shows --in and --out, not the aliases", "--in" in h and "--out" in h and "--input" not in h and "--output" not in h, h)
rows = open(out).read().strip().split("\n")
check("eval output has a header and one row per input", rows[0] == "f_r,f_g,f_b" and len(rows) == 3, str(rows))
r2 = run("brdf", "eval", "--model", "disney2012", stdin=open(good).read())
check("stdin/stdout gives the same numbers", r2.stdout == open(out).read(), r2.stdout)
check("models differ", run("brdf", "eval", stdin=open(good).read()).stdout != r2.stdout)
check("--g-remap changes the values", run("brdf", "eval", "--model", "disney2012", "--g-remap",
                                         stdin=open(good).read()).stdout != r2.stdout)

# sample -> pdf -> eval consistency through the CLI.
r = run("brdf", "sample", stdin="roughness,wo_x,wo_y,wo_z,u1,u2,u3\n0.4,0.6,0,0.8,0.3,0.7,0.9\n")
wi_x, wi_y, wi_z, pdf, w_r, w_g, w_b = map(float, r.stdout.strip().split("\n")[1].split(","))
r = run("brdf", "pdf", stdin="roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.4,0.6,0,0.8,%.9g,%.9g,%.9g\n" % (wi_x, wi_y, wi_z))
pdf2 = float(r.stdout.strip().split("\n")[1])
check("sample's pdf equals pdf at the sampled direction", abs(pdf2 - pdf) <= 1e-5 * pdf, "%g vs %g" % (pdf, pdf2))

# Bad input: one line naming the place, exit 2, and no output file.
bad = os.path.join(tmp, "bad.csv")
with open(bad, "w") as f:
    f.write("roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0.3,0,0,1,0,0,1\n0.3,0,0,1,0,0,oops\n")
out_bad = os.path.join(tmp, "out_bad.csv")
r = run("brdf", "eval", "--input", bad, "--output", out_bad)
check("malformed row exits 2", r.returncode == 2, str(r.returncode))
check("malformed row: one line naming file, line and column",
      one_line_error(r) and (bad + ":3:7:") in r.stderr and "wi_z" in r.stderr, r.stderr)
check("malformed row: no output file", not os.path.exists(out_bad))
check("malformed row: nothing on stdout", run("brdf", "eval", "--input", bad).stdout == "")
# An existing output file is left untouched by a failed run.
with open(out_bad, "w") as f:
    f.write("previous\n")
run("brdf", "eval", "--input", bad, "--output", out_bad)
check("failed run keeps the previous output", open(out_bad).read() == "previous\n")
check("no temporary files left behind", sorted(os.listdir(tmp)) == ["bad.csv", "good.csv", "out.csv", "out_bad.csv"],
      str(os.listdir(tmp)))

r = run("brdf", "eval", "--input", os.path.join(tmp, "missing.csv"))
check("missing input file exits 2 naming it", r.returncode == 2 and one_line_error(r) and "missing.csv" in r.stderr, r.stderr)
r = run("brdf", "eval", "--input", good, "--output", os.path.join(tmp, "no", "such", "dir.csv"))
check("unwritable output exits 2 naming it", r.returncode == 2 and one_line_error(r) and "dir.csv" in r.stderr, r.stderr)
r = run("brdf", "eval", "--model", "phong", stdin=open(good).read())
check("unknown model exits 2", r.returncode == 2 and "phong" in r.stderr, r.stderr)
for text, what in [("roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\nnan,0,0,1,0,0,1\n", "NaN"),
                   ("roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n-0.1,0,0,1,0,0,1\n", "out of range"),
                   ("colour,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n", "unknown column"),
                   ("\x00\x01\x02binary", "binary garbage"),
                   ("", "empty input")]:
    r = run("brdf", "eval", stdin=text)
    check("bad input (%s) exits 2 with one line" % what, r.returncode == 2 and one_line_error(r), r.stderr)
r = run("brdf", "eval", stdin="roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n" + "0.5,0,0,1,0,0,1\n" * 100000)
check("100000 rows", r.returncode == 0 and r.stdout.count("\n") == 100001, r.stderr)

# plot: default output name, every view's help, CSV numbers equal `facet brdf eval`, errors.
for view in ("polar", "slice", "lobe", "albedo", "terms", "sphere"):
    r = run("plot", view, "--help")
    check("plot %s --help" % view, r.returncode == 0 and "--out" in r.stdout, r.stderr)
r = subprocess.run([FACET, "plot", "polar", "roughness=0.3"], cwd=tmp, capture_output=True, text=True)
check("plot polar with no options writes polar.png", r.returncode == 0 and os.path.exists(os.path.join(tmp, "polar.png")), r.stderr)
check("plot names what it wrote, as render and bake do", r.stderr.strip() == "facet plot polar: 1 material -> polar.png", r.stderr)
r2 = subprocess.run([FACET, "plot", "terms", "-q", "-o", "t.png"], cwd=tmp, capture_output=True, text=True)
check("plot -q says nothing", r2.returncode == 0 and r2.stderr == "" and os.path.exists(os.path.join(tmp, "t.png")), r2.stderr)
png = open(os.path.join(tmp, "polar.png"), "rb").read()
check("polar.png is a 900x560 PNG", png[:8] == b"\x89PNG\r\n\x1a\n" and int.from_bytes(png[16:20], "big") == 900
      and int.from_bytes(png[20:24], "big") == 560)
os.remove(os.path.join(tmp, "polar.png"))
csv_path = os.path.join(tmp, "polar.csv")
svg_path = os.path.join(tmp, "polar.svg")
mat = "roughness=0.35,metallic=0.4,sheen=0.5,clearcoat=0.3,anisotropic=0.2,model=disney2012"
r = run("plot", "polar", mat, "--theta-i", "35", "--phi-i", "30", "--out", svg_path, "--csv", csv_path)
check("plot polar --csv", r.returncode == 0 and os.path.exists(csv_path) and os.path.exists(svg_path), r.stderr)
lines = open(csv_path).read().strip().split("\n")
header = lines[0].split(",")
rows = []
for line in lines[1:]:
    # the material label is quoted (it holds commas)
    label, rest = line.rsplit('"', 1)
    rows.append(list(map(float, rest.strip(",").split(","))))
idx = {name: header.index(name) - 1 for name in header[1:]}
query = "roughness,metallic,sheen,clearcoat,anisotropic,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n" + "".join(
    "0.35,0.4,0.5,0.3,0.2,%s\n" % ",".join("%.9g" % row[idx[c]] for c in ("wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z"))
    for row in rows)
r = run("brdf", "eval", "--model", "disney2012", stdin=query)
evals = [list(map(float, l.split(","))) for l in r.stdout.strip().split("\n")[1:]]
worst = max(abs(e[c] - row[idx["f_" + "rgb"[c]]]) / max(1e-30, abs(e[c])) for e, row in zip(evals, rows) for c in range(3) if e[c] != 0)
check("plot polar CSV equals facet brdf eval (%d rows, worst rel %.1e)" % (len(rows), worst), len(evals) == len(rows) and worst < 2e-5)
square_pfm = os.path.join(tmp, "square.pfm")  # not an equirectangular map
with open(square_pfm, "wb") as f:
    f.write(b"PF\n4 4\n-1.0\n" + b"\x00\x00\x80\x3f" * 48)
for args, what in [(["plot", "polar", "--out", os.path.join(tmp, "x.jpg")], "unknown image type"),
                   (["plot", "polar", "roughnes=0.3"], "unknown key"),
                   (["plot", "slice", os.path.join(tmp, "missing.json")], "no such material file"),
                   (["plot", "albedo", "--measured", os.path.join(tmp, "x.binary")], "x.binary"),
                   (["plot", "terms", "--measured", os.path.join(tmp, "x.binary")], "--measured (see facet plot terms --help)"),
                   (["plot", "terms", "roughness=0.3"], "not expected: roughness=0.3"),
                   (["plot", "sphere", "--out", os.path.join(tmp, "no", "dir.png")], "cannot"),
                   (["plot", "sphere", "--env", os.path.join(tmp, "nope.hdr"), "--out", os.path.join(tmp, "s.png")], "no such image file"),
                   (["plot", "sphere", "--env", square_pfm, "--out", os.path.join(tmp, "s.png")], "is 2:1; this one is 4 x 4")]:
    r = run(*args)
    check("plot error: %s" % what, r.returncode == 2 and one_line_error(r) and what in r.stderr, r.stderr)
check("plot --width 5 is refused", run("plot", "polar", "--width", "5").returncode == 2)
for f in ("polar.csv", "polar.svg"):
    os.remove(os.path.join(tmp, f))

# render: a small image and its EXR; bad options exit 2 (tests/cli/test_render.py has the rest).
png_out = os.path.join(tmp, "r.png")
r = run("render", "--width", "32", "--height", "18", "--spp", "2", "--out", png_out)
check("render writes a PNG and an EXR", r.returncode == 0 and os.path.exists(png_out) and os.path.exists(os.path.join(tmp, "r.exr")), r.stderr)
data = open(png_out, "rb").read()
check("render PNG is 32x18", int.from_bytes(data[16:20], "big") == 32 and int.from_bytes(data[20:24], "big") == 18)
check("render --quiet prints nothing", run("render", "--width", "8", "--height", "8", "--spp", "1", "--quiet", "--out", png_out).stdout == "")
for args, what in [(["render", os.path.join(tmp, "scene.json")], "no such scene file"),
                   (["render", "--tonemap", "aces", "--out", png_out], "--tonemap"),
                   (["render", "--out", os.path.join(tmp, "x.jpg")], ".png"),
                   (["render", "--model", "phong", "--out", png_out], "phong")]:
    r = run(*args)
    check("render error: %s" % what, r.returncode == 2 and one_line_error(r) and what in r.stderr, r.stderr)
check("render --spp 0 is refused", run("render", "--spp", "0").returncode == 2)
# One wording: a folder is "not a regular file", as every reader says; a non-number is named as one,
# and a range's ends read as numbers (not "0.000000 to 89.900000").
for args, what in [(["render", tmp], "not a regular file (a scene file must be one)"),
                   (["render", "--spp", "abc"], "--spp: 'abc' is not a number (1 to 16777216)"),
                   (["plot", "polar", "--theta-i", "100"], "--theta-i: 100 is out of range 0 to 89.9")]:
    r = run(*args)
    check("error wording for %s" % " ".join(args[1:]), r.returncode == 2 and one_line_error(r) and what in r.stderr, r.stderr)
# Transmission and the KHR sheen layer reach the CSV door (issue 38, item 7): a transmissive row is
# the BSDF (wi below the surface transmits), and white clear glass reflects and transmits all it
# receives (albedo 1 within 4 standard errors; verify's furnace checks the same from its side).
r = run("brdf", "eval", stdin="specTrans,ior,roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n1,1.5,0.3,0,0,1,0,0,-1\n0,1.5,0.3,0,0,1,0,0,-1\n")
rows = [list(map(float, l.split(","))) for l in r.stdout.strip().split("\n")[1:]] if r.returncode == 0 else []
check("brdf eval: a specTrans row transmits, an opaque one does not", len(rows) == 2 and min(rows[0]) > 0 and max(rows[1]) == 0, r.stdout + r.stderr)
r = run("brdf", "albedo", "-n", "200000", stdin="specTrans,ior,roughness,baseColor_r,baseColor_g,baseColor_b,wo_x,wo_y,wo_z\n1,1.5,0.5,1,1,1,0.6,0,0.8\n")
vals = [list(map(float, l.split(","))) for l in r.stdout.strip().split("\n")[1:]] if r.returncode == 0 else []
check("brdf albedo: white clear glass keeps all the light", len(vals) == 1 and abs(vals[0][0] - 1) < 4 * vals[0][3] + 1e-4, r.stdout + r.stderr)
r = run("brdf", "eval", stdin="thin,diffTrans,khrSheenColor_r,khrSheenRoughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n1,0.7,0.5,0.3,0,0,1,0.3,0,-0.953939\n")
check("brdf eval: thin, diffTrans and the KHR sheen columns are read", r.returncode == 0 and min(map(float, r.stdout.split("\n")[1].split(","))) > 0, r.stdout + r.stderr)
for stdin, what in [("specTrans,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n1,0,0,1,0,0,-1\n", "need model principled"),
                    ("ior,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n5,0,0,1,0,0,-1\n", "ior = 5 is out of range [1, 3]")]:
    r = run("brdf", "eval", *(["--model", "disney2012"] if "principled" in what else []), stdin=stdin)
    check("brdf eval refuses: " + what, r.returncode == 2 and one_line_error(r) and what in r.stderr, r.stderr)

# Conflicting options are refused, not ignored (issue 38, item 4), and --time 0 is no budget.
SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
ward = os.path.join(SRC, "tests", "data", "brdf", "ward.brdf")
pair = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n0,0,1,0,0,1\n"
for args, what in [(["render", os.path.join(SRC, "scenes", "cornell.json"), "--builtin", "grid"], "--builtin: a scene file is given too"),
                   (["brdf", "eval", "--brdf", ward, "--model", "disney2012"], "--model applies to the Disney model, not to --brdf FILE"),
                   (["brdf", "eval", "--brdf", ward, "--g-remap"], "--g-remap applies to the Disney model"),
                   (["brdf", "eval", "--trilinear"], "--trilinear applies to a --measured MERL file"),
                   (["render", "--time", "0"], "--time: 0 is not a positive number of seconds")]:
    r = run(*args, stdin=pair)
    check("refused: %s" % " ".join(args[1:]), r.returncode == 2 and one_line_error(r) and what in r.stderr, r.stderr)
# One wording for an unwritable output (issue 38, item 3): plot says what render says.
for args in (["plot", "polar", "roughness=0.3", "-o", "/nonexistent/a.png"], ["render", "--spp", "1", "--width", "16", "--height", "16", "-o", "/nonexistent/a.png"]):
    r = run(*args)
    check("%s to a missing folder: 'cannot write: No such file or directory'" % args[0],
          r.returncode == 2 and one_line_error(r) and "/nonexistent/a.png: cannot write: No such file or directory" in r.stderr, r.stderr)
# Environment maps: a glTF given as one is named as not a map (with the formats that are); an 8-bit
# 2:1 PNG is read as sRGB-decoded radiance, and the render says so.
glb = os.path.join(tmp, "model.glb")
open(glb, "wb").write(b"glTF")
for args in (["render", "--env", glb, "--spp", "1", "--width", "16", "--height", "16", "-o", png_out], ["bake", glb, "--out", os.path.join(tmp, "bk")]):
    r = run(*args)
    check("%s: a .glb is not an environment map" % args[0], r.returncode == 2 and one_line_error(r)
          and "not an environment map: an equirectangular .hdr, .exr or .pfm" in r.stderr, r.stderr)
sky = os.path.join(tmp, "sky.png")
run("render", "--builtin", "grid", "--width", "64", "--height", "32", "--spp", "1", "--out", sky, "-q")
r = run("render", "--env", sky, "--spp", "1", "--width", "16", "--height", "16", "--out", png_out)
check("an 8-bit PNG environment: rendered, with a warning that it is read as sRGB 0 to 1",
      r.returncode == 0 and "warning: environment" in r.stderr and "sRGB-decoded radiance 0 to 1" in r.stderr, r.stderr)
r = run("render", "--builtin", "grid", "--width", "16", "--height", "16", "--spp", "1", "--out", png_out)
check("render --builtin grid", r.returncode == 0 and os.path.exists(png_out), r.stderr)
scene_json = os.path.join(tmp, "info.json")
with open(scene_json, "w") as f:
    f.write('{"shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]}')
r = run("render", "--info", scene_json)
check("render --info prints what was loaded and renders nothing",
      r.returncode == 0 and "geometry: 0 meshes, 0 instances, 0 triangles, 1 spheres" in r.stdout and "framed on the bounds" in r.stdout, r.stdout + r.stderr)
r = run("render", "--info")
check("render --info without a scene is refused", r.returncode == 2 and one_line_error(r) and "--info" in r.stderr, r.stderr)
r = run("render", "--builtin", "cornell", "--out", png_out)
check("render --builtin cornell is refused", r.returncode == 2 and one_line_error(r), r.stderr)
for f in ("r.png", "r.exr"):
    os.remove(os.path.join(tmp, f))

# verify: a reduced sweep passes; bad values are usage errors. `--only` keeps the rows it names
# (the full sweep is .ci/run's `facet verify`; these check the CLI around it).
r = run("verify", "--model", "disney2012", "--samples", "5000", "--random", "3", "--pairs", "500",
        "--only", "roughness=,metallic=,random#", "--furnace-samples", "20000")
check("verify disney2012 (reduced) passes and reports the gain",
      r.returncode == 0 and "result: PASS" in r.stdout and "known property" in r.stdout, r.stdout[-2000:] + r.stderr)
check("verify --only runs only the rows it names", "baseColor=" not in r.stdout and "roughness=1" in r.stdout
      and "metal roughness" not in r.stdout, r.stdout[-3000:])
r = run("verify", "--model", "openpbr", "--samples", "5000", "--random", "1", "--pairs", "500",
        "--only", "default,gold,velvet,soap,random#,white metal r 0.5,white diffuse under a dielectric with", "--furnace-samples", "20000", "-q")
check("verify --model openpbr (reduced) passes, reports reciprocity without claiming it, and runs the furnace list",
      r.returncode == 0 and "result: PASS" in r.stdout and "reported, not claimed" in r.stdout and "OpenPBR specification's list" in r.stdout
      and "white metal r 0.5" in r.stdout and "thin film" in r.stdout, r.stdout[-2500:] + r.stderr)
r = run("verify", "--model", "openpbr", "--only", "nosuchrow")
check("verify --model openpbr --only that matches nothing is a one-line error", r.returncode != 0 and one_line_error(r), r.stderr)
r = run("verify", "--model", "openpbr", "--g-remap")
check("verify --model openpbr --g-remap is refused", r.returncode != 0 and one_line_error(r) and "G remap" in r.stderr, r.stderr)
r = run("verify", "--only", "nosuchrow")
check("verify --only that matches nothing is a one-line error", r.returncode != 0 and one_line_error(r)
      and "nosuchrow" in r.stderr, r.stderr)
r = run("verify", "--samples", "10")
check("verify --samples 10 is refused", r.returncode == 2, r.stderr)
check("verify --seed abc is refused", run("verify", "--seed", "abc").returncode == 2)
# Progress on long work: not a terminal here, so a plain line at each tenth; nothing with --quiet.
r = run("verify", "--model", "disney2012", "--samples", "1000", "--random", "0", "--pairs", "100",
        "--only", "metal", "--furnace-samples", "20000")
check("verify prints its progress on stderr", r.returncode == 0 and "facet verify: " in r.stderr and "ETA" in r.stderr, r.stderr)
r = run("verify", "--model", "disney2012", "--samples", "1000", "--random", "0", "--pairs", "100",
        "--only", "metal", "--furnace-samples", "20000", "-q")
check("verify -q prints no progress", r.returncode == 0 and "ETA" not in r.stderr, r.stderr)

# One vocabulary: parser errors are one line in facet's format, with a suggestion for a near miss.
for args, hint in [(["render", "--outfile", "x.png"], "did you mean --out for --outfile?"),
                   (["render", "--nthreads", "2"], "did you mean --threads for --nthreads?"),
                   (["verify", "--sample", "5000"], "did you mean --samples for --sample?"),
                   (["plot", "polar", "--thetai", "30"], "did you mean --theta-i for --thetai?"),
                   (["fit", "x.binary", "--start", "3"], "did you mean --starts for --start?"),
                   # A transposition is one edit (Damerau-Levenshtein); a mistyped subcommand is named.
                   (["verify", "--modle", "x"], "did you mean --model for --modle?"),
                   (["plot", "polar", "--wdith", "3"], "did you mean --width for --wdith?"),
                   (["brdf", "eval", "--mdoel", "x"], "did you mean --model for --mdoel?"),
                   (["rendr"], "unknown subcommand 'rendr'; did you mean render for rendr?"),
                   (["plot", "polr"], "unknown subcommand 'polr'; did you mean polar for polr?"),
                   (["brdf", "evl"], "unknown subcommand 'evl'; did you mean eval for evl?"),
                   # An unknown option is reported before a missing required one.
                   (["bake", "--lveels", "2"], "did you mean --levels for --lveels?")]:
    r = run(*args)
    check("parse error for %s: one line with a suggestion" % " ".join(args), r.returncode == 2 and one_line_error(r)
          and r.stderr.startswith("facet: error: facet") and hint in r.stderr, r.stderr)
r = run("verify", "--zzzz")
check("no suggestion when nothing is close", r.returncode == 2 and one_line_error(r) and "did you mean" not in r.stderr, r.stderr)
for sub in (["brdf", "albedo"], ["plot", "albedo"], ["verify"], ["fit"], ["render"]):
    h = run(*sub, "--help").stdout
    check(" ".join(sub) + " spells the seed -s/--seed", "-s,--seed" in h, h)
for sub in (["verify"], ["fit"], ["render"]):
    h = run(*sub, "--help").stdout
    check(" ".join(sub) + " spells threads -j/--threads and quiet -q/--quiet", "-j,--threads" in h and "-q,--quiet" in h, h)
for sub in (["plot", "polar"], ["plot", "sphere"], ["verify"], ["fit"], ["render"], ["brdf", "eval"]):
    check(" ".join(sub) + " takes -m/--model", "-m,--model" in run(*sub, "--help").stdout)
# plot sphere: rows in parallel, the same picture for any thread count; progress on stderr.
s1, s2 = os.path.join(tmp, "s1.png"), os.path.join(tmp, "s2.png")
r = run("plot", "sphere", "metallic=1,roughness=0.3", "sheen=1", "--width", "200", "--height", "120", "-j", "1", "--out", s1)
r2 = run("plot", "sphere", "metallic=1,roughness=0.3", "sheen=1", "--width", "200", "--height", "120", "-j", "2", "-q", "--out", s2)
check("plot sphere -j 1 and -j 2 draw the same PNG", r.returncode == 0 and r2.returncode == 0 and open(s1, "rb").read() == open(s2, "rb").read())
check("plot sphere -q prints no progress", "ETA" not in r2.stderr, r2.stderr)
os.remove(s1), os.remove(s2)
# plot --model applies to materials that name no model; a material's own model key wins.
c1, c2 = os.path.join(tmp, "m1.csv"), os.path.join(tmp, "m2.csv")
run("plot", "polar", "roughness=1", "--model", "disney2012", "--out", os.path.join(tmp, "m.png"), "--csv", c1)
run("plot", "polar", "roughness=1,model=disney2012", "--out", os.path.join(tmp, "m.png"), "--csv", c2)
import csv
numbers = lambda path: [row[1:] for row in csv.reader(open(path))][1:]  # past the header and the label
check("plot --model disney2012 equals model=disney2012 in the material", numbers(c1) == numbers(c2))
run("plot", "polar", "roughness=1", "--out", os.path.join(tmp, "m.png"), "--csv", c2)
check("plot without --model is principled", numbers(c1) != numbers(c2))
for f in ("m1.csv", "m2.csv", "m.png"):
    os.remove(os.path.join(tmp, f))

print("cli: %d checks failed" % len(failures) if failures else "cli: all checks passed")
sys.exit(1 if failures else 0)
