#!/usr/bin/python3
"""The explorer's bundled environment maps: small equirectangular Radiance .hdr files, made here
from closed forms, so that they are facet's own (no third-party image is copied into the site).

  studio.hdr   a dark studio: a large soft box above the front, a strip light on the right, a
               dim floor; radiance 0.02–8
  sunset.hdr   a sky gradient with a small sun 6° above the horizon (radiance 2 000, 0.5° wide),
               the sharpest highlight a glossy ball can show

The parameterisation is the renderer's (scene/environment.cpp, Environment::to_uv): u = ½ + atan2(x,
−z)/(2π), v = acos(y)/π; u = ½ looks down −z. Pixels are the average of 4 × 4 sub-samples.

  make_environments.py OUT_DIR
"""
import math
import os
import sys

W, H = 256, 128


def direction(u, v):
    phi, theta = (u - 0.5) * 2 * math.pi, v * math.pi
    s = math.sin(theta)
    return s * math.sin(phi), math.cos(theta), -s * math.cos(phi)


def studio(d):
    x, y, z = d
    if y < 0:
        return (0.02, 0.02, 0.022)
    L = (0.03 + 0.04 * y, 0.03 + 0.04 * y, 0.035 + 0.045 * y)
    # The soft box: above the viewer's side (+z), 25°–70° up, 70° wide.
    elev = math.degrees(math.asin(y))
    az = math.degrees(math.atan2(x, z))
    if 25 < elev < 70 and abs(az) < 35:
        return (8.0, 7.8, 7.4)
    # A strip light on the right (+x), upright, 8° wide, up to 60°.
    az_r = math.degrees(math.atan2(z, x))
    if abs(az_r) < 4 and 0 < elev < 60:
        return (3.0, 3.4, 4.0)
    return L


def sunset(d):
    x, y, z = d
    sun = (math.cos(math.radians(6)) * math.sin(math.radians(-50)), math.sin(math.radians(6)),
           -math.cos(math.radians(6)) * math.cos(math.radians(-50)))
    cos_sun = x * sun[0] + y * sun[1] + z * sun[2]
    if cos_sun > math.cos(math.radians(0.5)):  # a bigger disc than the real sun's 0.27°: one texel here
        return (2000.0, 1500.0, 900.0)
    if y < 0:
        g = max(0.0, 1 + 8 * y)
        return (0.08 + 0.3 * g, 0.06 + 0.2 * g, 0.05 + 0.1 * g)
    t = math.sqrt(y)
    glow = 0.6 * max(0.0, cos_sun) ** 8
    return ((1 - t) * 1.2 + t * 0.25 + glow, (1 - t) * 0.6 + t * 0.35 + 0.6 * glow, (1 - t) * 0.35 + t * 0.8 + 0.3 * glow)


def rgbe(c):
    m = max(c)
    if m < 1e-32:
        return bytes((0, 0, 0, 0))
    e = math.frexp(m)[1]
    f = math.ldexp(1.0, -e) * 256.0
    return bytes((min(255, int(c[0] * f)), min(255, int(c[1] * f)), min(255, int(c[2] * f)), e + 128))


def write(path, fn):
    n = 4
    rows = []
    for j in range(H):
        row = bytearray()
        for i in range(W):
            s = [0.0, 0.0, 0.0]
            for a in range(n):
                for b in range(n):
                    c = fn(direction((i + (a + 0.5) / n) / W, (j + (b + 0.5) / n) / H))
                    for k in range(3):
                        s[k] += c[k]
            row += rgbe([v / (n * n) for v in s])
        rows.append(bytes(row))
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nSOFTWARE=facet web/make_environments.py\n\n")
        f.write(b"-Y %d +X %d\n" % (H, W))
        for r in rows:
            f.write(r)
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_environments.py OUT_DIR")
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    write(os.path.join(out, "studio.hdr"), studio)
    write(os.path.join(out, "sunset.hdr"), sunset)


if __name__ == "__main__":
    main()
