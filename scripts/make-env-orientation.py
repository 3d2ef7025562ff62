#!/usr/bin/python3
"""docs/images/env-orientation.png: where an equirectangular map faces in facet, and what
--env-rotation does. A labelled compass map (made here) is shown flat, then rendered by facet as the
background of the default camera's view (at +z looking down -z, y up) with a mirror ball, at
--env-rotation 0 and 90 (90 is Blender's default orientation, tests/scene/load_test.cpp
Environment.OrientationIsAsDocumented). Needs Debian's python3-numpy and python3-pil.

usage: scripts/make-env-orientation.py [FACET]   (default build/release/facet)
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image, ImageDraw, ImageFont

facet = sys.argv[1] if len(sys.argv) > 1 else "build/release/facet"
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
bold = ImageFont.truetype("/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf", 22)
small = ImageFont.truetype("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", 15)
W, H = 1024, 512
# The compass map: u = 0.5 is facet's -z (ahead of the default camera), 0.25 is -x, 0.75 +x, 0 and
# 1 are +z (Environment::to_uv). Four hues, the sky lighter than the ground, a label at each.
names = [(0.0, "+z  behind", (0.55, 0.35, 0.75)), (0.25, "-x  left", (0.25, 0.6, 0.3)), (0.5, "-z  ahead", (0.8, 0.3, 0.25)),
         (0.75, "+x  right", (0.25, 0.4, 0.8)), (1.0, "+z  behind", (0.55, 0.35, 0.75))]
u = (np.arange(W) + 0.5) / W
v = (np.arange(H) + 0.5) / H
hue = np.zeros((W, 3))
for k in range(4):
    a, b = names[k][0], names[k + 1][0]
    t = np.clip((u - a) / (b - a), 0, 1)[:, None]
    inside = ((u >= a) & (u < b))[:, None]
    hue += inside * ((1 - t) * np.array(names[k][2]) + t * np.array(names[k + 1][2]))
sky = np.where(v < 0.5, 1.0, 0.35)[:, None, None]
linear = (sky * hue[None, :, :]).astype(np.float32)
srgb = np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(linear, 1 / 2.4) - 0.055)
img = Image.fromarray((np.clip(srgb, 0, 1) * 255 + 0.5).astype(np.uint8))
d = ImageDraw.Draw(img)
for x in range(0, W, W // 8):
    d.line([(x, 0), (x, H)], fill=(255, 255, 255), width=1)
d.line([(0, H // 2), (W, H // 2)], fill=(255, 255, 255), width=2)
for uu, name, _ in names:
    x = min(W - 4, max(4, uu * W))
    anchor = "mm" if 0 < uu < 1 else ("lm" if uu == 0 else "rm")
    d.text((x + (8 if uu == 0 else -8 if uu == 1 else 0), H // 4), name, font=bold, fill=(255, 255, 255), anchor=anchor)
    d.text((x + (8 if uu == 0 else -8 if uu == 1 else 0), H // 4 + 28), f"u = {uu:g}", font=small, fill=(255, 255, 255), anchor=anchor)
d.text((W // 2, 12), "+y  up (v = 0)", font=small, fill=(255, 255, 255), anchor="mt")
d.text((W // 2, H - 12), "-y  down (v = 1)", font=small, fill=(255, 255, 255), anchor="mb")
tmp = tempfile.mkdtemp(prefix="facet-envo-")
# The map as facet reads it: linear radiance, from the labelled sRGB picture.
back = np.asarray(img).astype(np.float32) / 255
lin = np.where(back <= 0.04045, back / 12.92, np.power((back + 0.055) / 1.055, 2.4)).astype("<f4")
with open(os.path.join(tmp, "compass.pfm"), "wb") as f:
    f.write(b"PF\n%d %d\n-1.0\n" % (W, H))
    f.write(lin[::-1].tobytes())  # PFM rows run bottom-up
scene = {"camera": {"position": [0, 0, 3], "lookAt": [0, 0, 0], "fov": 80},
         "environment": {"type": "map", "file": os.path.join(tmp, "compass.pfm")},
         "materials": {"mirror": {"baseColor": [0.95, 0.95, 0.95], "metallic": 1, "roughness": 0}},
         "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.9, "material": "mirror"}]}
with open(os.path.join(tmp, "scene.json"), "w") as f:
    json.dump(scene, f)
renders = []
for rot in (0, 90):
    out = os.path.join(tmp, f"r{rot}.png")
    subprocess.run([facet, "render", os.path.join(tmp, "scene.json"), "--env-rotation", str(rot), "--width", "500", "--height", "320",
                    "--spp", "16", "--quiet", "--out", out], check=True)
    renders.append(Image.open(out).convert("RGB"))
pad = 16
sheet = Image.new("RGB", (W + 2 * pad, H + 320 + 3 * pad + 120), (41, 41, 41))
sd = ImageDraw.Draw(sheet)
sd.text((pad, 6), "The equirectangular map as stored (u across, v down)", font=small, fill=(235, 235, 240))
sheet.paste(img, (pad, pad + 14))
y = pad + 14 + H + pad + 22
captions = ["--env-rotation 0: the map's centre (u = 0.5) is -z, ahead of the default camera",
            "--env-rotation 90: what was at -x (left) comes ahead: Blender's default"]
for k, r in enumerate(renders):
    x = pad + k * (500 + (W - 1000))
    sheet.paste(r, (x, y))
    sd.text((x, y - 20), captions[k].split(": ")[0], font=bold.font_variant(size=16), fill=(235, 235, 240))
    sd.text((x, y + 326), captions[k].split(": ", 1)[1], font=small, fill=(200, 200, 205))
sd.text((pad, y + 352), "A positive rotation turns the map clockwise seen from above (+y): the view of a camera turned that many degrees to its left.",
        font=small, fill=(200, 200, 205))
sheet = sheet.crop((0, 0, sheet.width, y + 380))
dest = os.path.join(root, "docs", "images", "env-orientation.png")
sheet.save(dest)
print("wrote", dest)
