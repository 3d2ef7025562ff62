#!/usr/bin/python3
"""An independent evaluation of RGL measured BRDFs (Dupuy & Jakob 2018, "An Adaptive
Parameterization for Efficient Material Acquisition and Rendering"), written from the paper and
the tensor file's layout, in numpy and double precision — not from facet's C++ (bsdf/rgl.h).

The paper's model: f(wo, wi) = R(s) D(wm) / (4 sigma(wo) cos(theta_i)), where wm is the half
vector, D the NDF and sigma(wo) the projected microfacet area, both tabulated over
u = (sqrt(theta / (pi/2)), (phi + pi) / (2 pi)); s is the inverse of the visible-NDF warp at the
view wo applied to u(wm) — the warp that maps the unit square to u(wm) by the VNDF's marginal in the
second coordinate and conditional in the first, each a piecewise-linear density (the tables are
bilinear on their node grids) — and R the RGB tensor, tabulated over s and interpolated in the view
(theta_i, phi_i) and bilinearly in s. An isotropic file has one phi_i; wm's azimuth is then taken
relative to the view's.

usage: rgl_reference.py FILE.bsdf < pairs.csv   (wo_x,wo_y,wo_z,wi_x,wi_y,wi_z) -> f_r,f_g,f_b
"""
import math
import struct
import sys

import numpy as np

DTYPES = {1: "u1", 2: "i1", 3: "<u2", 4: "<i2", 5: "<u4", 6: "<i4", 7: "<u8", 8: "<i8", 9: "<f2", 10: "<f4", 11: "<f8"}


def read_tensor(path):
    b = open(path, "rb").read()
    assert b[:12] == b"tensor_file\0", "not a tensor file"
    count = struct.unpack_from("<I", b, 14)[0]
    at, fields = 18, {}
    for _ in range(count):
        n = struct.unpack_from("<H", b, at)[0]
        name = b[at + 2:at + 2 + n].decode()
        at += 2 + n
        ndim, dtype = struct.unpack_from("<HB", b, at)
        offset = struct.unpack_from("<Q", b, at + 3)[0]
        shape = struct.unpack_from("<" + "Q" * ndim, b, at + 11)
        at += 11 + 8 * ndim
        fields[name] = np.frombuffer(b, DTYPES[dtype], int(np.prod(shape)), offset).reshape(shape).astype(np.float64)
    return fields


def bilinear(grid, x, y):
    """The bilinear interpolant of grid[y][x] (nodes at i / (n - 1)) at (x, y) in [0, 1]^2."""
    ny, nx = grid.shape
    fx, fy = x * (nx - 1), y * (ny - 1)
    i, j = min(int(fx), nx - 2), min(int(fy), ny - 2)
    tx, ty = fx - i, fy - j
    return ((1 - tx) * (1 - ty) * grid[j, i] + tx * (1 - ty) * grid[j, i + 1] + (1 - tx) * ty * grid[j + 1, i] + tx * ty * grid[j + 1, i + 1])


def param_weights(values, v):
    """Linear interpolation weights over a parameter's node values (clamped at the ends)."""
    if len(values) == 1:
        return [(0, 1.0)]
    v = min(max(v, values[0]), values[-1])
    k = min(int(np.searchsorted(values, v, side="right")) - 1, len(values) - 2)
    t = (v - values[k]) / (values[k + 1] - values[k])
    return [(k, 1 - t), (k + 1, t)]


def slice_at(table, weights):
    """table[p0][p1]... interpolated: weights is one list of (index, weight) per parameter."""
    out = 0.0
    def rec(t, ws, w):
        nonlocal out
        if not ws:
            out = out + w * t
            return
        for k, wk in ws[0]:
            if wk != 0:
                rec(t[k], ws[1:], w * wk)
    rec(table, weights, 1.0)
    return out


def normalised(grid):
    """A node grid scaled so that its bilinear interpolant integrates to 1 over the unit square."""
    ny, nx = grid.shape
    row = (grid[:, :-1] + grid[:, 1:]).sum(axis=1) / (2 * (nx - 1))  # each row's integral in x
    total = (row[:-1] + row[1:]).sum() / (2 * (ny - 1))
    return grid / total


def linear_cdf(a, b, t):
    """The integral over [0, t] of the linear density from a (at 0) to b (at 1)."""
    return a * t + (b - a) * t * t / 2


def partials(grid, x, y):
    """For the bilinear density of a normalised node grid at (x, y): the joint's integral over
    [0, x] at y, the marginal density m(y) and the marginal CDF M(y). The warp's inverse is
    (C / m, M); for a mixture of slices (a parameter between nodes) each sum is weighted first."""
    ny, nx = grid.shape
    dx, dy = 1.0 / (nx - 1), 1.0 / (ny - 1)
    rows = (grid[:, :-1] + grid[:, 1:]).sum(axis=1) * dx / 2  # the marginal density at the row nodes
    fy = y * (ny - 1)
    j = min(int(fy), ny - 2)
    ty = fy - j
    M = sum((rows[k] + rows[k + 1]) / 2 * dy for k in range(j)) + linear_cdf(rows[j], rows[j + 1], ty) * dy
    m = (1 - ty) * rows[j] + ty * rows[j + 1]
    row = (1 - ty) * grid[j] + ty * grid[j + 1]  # the joint along x at y
    fx = x * (nx - 1)
    i = min(int(fx), nx - 2)
    tx = fx - i
    C = sum((row[k] + row[k + 1]) / 2 * dx for k in range(i)) + linear_cdf(row[i], row[i + 1], tx) * dx
    return C, m, M


def u_of(theta, phi):
    return math.sqrt(theta / (math.pi / 2)), (phi + math.pi) / (2 * math.pi)


def evaluate(fields, wo, wi):
    if wo[2] <= 0 or wi[2] <= 0:
        return (0.0, 0.0, 0.0)
    theta_i_nodes, phi_i_nodes = fields["theta_i"], fields["phi_i"]
    isotropic = len(phi_i_nodes) == 1
    theta_o = math.acos(min(1.0, wo[2]))
    phi_o = math.atan2(wo[1], wo[0])
    wm = np.array(wo) + np.array(wi)
    wm /= np.linalg.norm(wm)
    theta_m = math.acos(min(1.0, wm[2]))
    phi_m = math.atan2(wm[1], wm[0])
    if isotropic:
        phi_m -= phi_o
    ux, uy = u_of(theta_m, phi_m)
    uy -= math.floor(uy)
    weights = [param_weights(phi_i_nodes, phi_o), param_weights(theta_i_nodes, theta_o)]
    # The inverse of the warp at a view between parameter nodes: the mixture of the normalised
    # slices, whose marginal CDF and joint partial integrals are the slices' weighted sums.
    C = m = M = 0.0
    for kp, wp in weights[0]:
        for kt, wt in weights[1]:
            c, mm, MM = partials(normalised(fields["vndf"][kp, kt]), ux, uy)
            C, m, M = C + wp * wt * c, m + wp * wt * mm, M + wp * wt * MM
    sx, sy = C / m, M
    ndf = bilinear(fields["ndf"], ux, uy)
    sigma = bilinear(fields["sigma"], *u_of(theta_o, phi_o if not isotropic else 0.0))
    rgb = [max(0.0, slice_at(np.array([[bilinear(fields["rgb"][p, t, c], sx, sy) for t in range(len(theta_i_nodes))]
                                       for p in range(len(phi_i_nodes))]), weights)) for c in range(3)]
    return tuple(v * ndf / (4 * sigma * wi[2]) for v in rgb)


def main():
    fields = read_tensor(sys.argv[1])
    lines = sys.stdin.read().strip().split("\n")
    print("f_r,f_g,f_b")
    for line in lines[1:]:
        v = [float(x) for x in line.split(",")]
        f = evaluate(fields, v[:3], v[3:6])
        print(",".join(f"{x:.9g}" for x in f))


if __name__ == "__main__":
    main()
