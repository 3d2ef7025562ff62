#!/usr/bin/python3
"""An independent implementation of OpenPBR Surface as facet's openpbr model reads it, written
from the specification's text (OpenPBR Surface 1.1, "Reduction to a mixture of lobes" and the
sections it cites) and docs/openpbr.md's statement of facet's choices where the specification
leaves one open (Kulla–Conty compensation, the darkening product, the EON compensation of
Portsmouth et al.). It shares no code with the C++: every albedo is its own quadrature here, in
half-vector space, where the C++ interpolates tables it integrates in the VNDF's square.

numpy, double precision. eval(material, wo, wi) -> RGB f (without the cosine).
"""
import math

import numpy as np

PI = math.pi
DEFAULTS = {
    "base_weight": 1.0, "base_color": (0.8, 0.8, 0.8), "base_metalness": 0.0, "base_diffuse_roughness": 0.0,
    "specular_weight": 1.0, "specular_color": (1.0, 1.0, 1.0), "specular_roughness": 0.3,
    "specular_roughness_anisotropy": 0.0, "specular_ior": 1.5,
    "subsurface_weight": 0.0, "subsurface_color": (0.8, 0.8, 0.8),
    "coat_weight": 0.0, "coat_color": (1.0, 1.0, 1.0), "coat_roughness": 0.0, "coat_roughness_anisotropy": 0.0,
    "coat_ior": 1.6, "coat_darkening": 1.0,
    "fuzz_weight": 0.0, "fuzz_color": (1.0, 1.0, 1.0), "fuzz_roughness": 0.5,
    "thin_film_weight": 0.0, "thin_film_thickness": 0.5, "thin_film_ior": 1.5,
}
ALPHA_MIN = 0.001


def lerp(a, b, t):
    return a + (b - a) * t


# ---- the lobes' formulas ------------------------------------------------------------------

def alphas(r, a):
    # "Microfacet model": at = r² √(2/(1 + (1 − a)²)), ab = (1 − a) at.
    at = r * r * math.sqrt(2.0 / (1.0 + (1.0 - a) ** 2))
    return max(ALPHA_MIN, at), max(ALPHA_MIN, (1.0 - a) * at)


def fresnel(c, eta):
    # Unpolarised dielectric Fresnel reflectance.
    c = np.abs(c)
    g2 = eta * eta - 1.0 + c * c
    g = np.sqrt(np.maximum(g2, 0.0))
    a = (g - c) / (g + c)
    b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
    return np.where(g2 < 0, 1.0, 0.5 * a * a * (1.0 + b * b))


def fresnel_average(eta):
    # 2∫F μ dμ: the closed form for η > 1, the identity E(1/η) = 1 − η²... for η < 1.
    if eta == 1.0:
        return 0.0
    if eta < 1.0:
        return 1.0 - (1.0 - fresnel_average(1.0 / eta)) * eta * eta
    n = eta
    n2 = n * n
    n4 = n2 * n2
    return (0.5 + (n - 1) * (3 * n + 1) / (6 * (n + 1) ** 2) + n2 * (n2 - 1) ** 2 / (n2 + 1) ** 3 * math.log((n - 1) / (n + 1))
            - 2 * n * n2 * (n2 + 2 * n - 1) / ((n2 + 1) * (n4 - 1)) + 8 * n4 * (n4 + 1) / ((n2 + 1) * (n4 - 1) ** 2) * math.log(n))


def modulated_eta(eta, xi):
    # "Dielectric base": η′ = (1 + ε)/(1 − ε), ε = sgn(η − 1) √(ξ F_s), ξ clamped to [0, 1/F_s].
    fs = ((1.0 - eta) / (1.0 + eta)) ** 2
    if fs <= 0:
        return eta
    xi = min(max(xi, 0.0), 1.0 / fs)
    eps = math.copysign(math.sqrt(xi * fs), eta - 1.0)
    eps = min(max(eps, -0.9999), 0.9999)
    return (1.0 + eps) / (1.0 - eps)


def f82(f0, tint, mu):
    # "Metal": F_Schlick(μ) − b μ(1 − μ)⁶, b fixing F(1/7) = tint · F_Schlick(1/7).
    f0 = np.asarray(f0, float)[:, None]
    tint = np.asarray(tint, float)[:, None]
    mu = np.clip(np.asarray(mu, float), 0.0, 1.0)[None, :]
    mb = 1.0 / 7.0
    schlick = f0 + (1 - f0) * (1 - mu) ** 5
    schlick_b = f0 + (1 - f0) * (1 - mb) ** 5
    b = schlick_b * (1 - tint) / (mb * (1 - mb) ** 6)
    return schlick - b * mu * (1 - mu) ** 6


def ggx_d(h, ax, ay):
    t = (h[..., 0] / ax) ** 2 + (h[..., 1] / ay) ** 2 + h[..., 2] ** 2
    return np.where(h[..., 2] > 0, 1.0 / (PI * ax * ay * t * t), 0.0)


def smith_lambda(w, ax, ay):
    z2 = w[..., 2] ** 2
    a2t2 = ((ax * w[..., 0]) ** 2 + (ay * w[..., 1]) ** 2) / np.maximum(z2, 1e-300)
    return 0.5 * (np.sqrt(1.0 + a2t2) - 1.0)


def g2(wo, wi, ax, ay):
    return 1.0 / (1.0 + smith_lambda(wo, ax, ay) + smith_lambda(wi, ax, ay))


def microfacet(wo, wi, ax, ay):
    # D G2 / (4 μo μi) at the half vector, and cos θd.
    s = wo + wi
    h = s / np.linalg.norm(s, axis=-1, keepdims=True)
    return ggx_d(h, ax, ay) * g2(wo, wi, ax, ay) / (4 * wo[..., 2] * wi[..., 2]), np.sum(wo * h, axis=-1)


def eon_coeff(sigma):
    a = 1.0 / (1.0 + (0.5 - 2.0 / (3.0 * PI)) * sigma)
    return a, sigma * a


def eon_albedo(mu, sigma):
    # The specification's footnote: Ê = A + (B/π) G(θ).
    a, b = eon_coeff(sigma)
    mu = np.clip(mu, 1e-6, 1.0)
    th = np.arccos(mu)
    s = np.sin(th)
    g = s * (th - s * mu) + (2.0 / 3.0) * np.tan(th) * (1 - s ** 3 - mu)
    return a + b / PI * g


def eon_average(sigma):
    a, b = eon_coeff(sigma)
    return a + (2.0 / 3.0 - 28.0 / (15.0 * PI)) * b


def eon(wo, wi, rho, sigma):
    # f_ON + f_comp (Portsmouth, Kutz & Hill 2025): ρ/π (A + B s/t) + ρ_ms/π (1−Ê(μi))(1−Ê(μo))/(1 − ⟨Ê⟩).
    rho = np.asarray(rho, float)
    a, b = eon_coeff(sigma)
    s = float(np.dot(wi, wo) - wi[2] * wo[2])
    st = s / max(wi[2], wo[2]) if s > 0 else s
    single = rho / PI * (a + b * st)
    if sigma <= 0:
        return single
    avg = eon_average(sigma)
    rho_ms = rho * rho * avg / (1 - rho * (1 - avg))
    return single + rho_ms / PI * (1 - eon_albedo(wi[2], sigma)) * (1 - eon_albedo(wo[2], sigma)) / (1 - avg)


def eon_directional(rho, sigma, mu):
    rho = np.asarray(rho, float)
    if sigma <= 0:
        return rho
    avg = eon_average(sigma)
    e = eon_albedo(mu, sigma)
    return rho * e + rho * rho * avg / (1 - rho * (1 - avg)) * (1 - e)


def fuzz_albedo(mu, r):
    # Zeltner et al. 2022's Gaussian fit of the fibre layer's albedo R(μ, α).
    x, y = min(max(mu, 0.0), 1.0), min(max(r, 0.01), 1.0)
    s = y * (0.0206607 + 1.58491 * y) / (0.0379424 + y * (1.32227 + y))
    m = y * (-0.193854 + y * (-1.14885 + y * (1.7932 - 0.95943 * y * y))) / (0.046391 + y)
    o = y * (0.000654023 + (-0.0207818 + 0.119681 * y) * y) / (1.26264 + y * (-1.92021 + y))
    return min(max(math.exp(-0.5 * ((x - m) / s) ** 2) / (s * math.sqrt(2 * PI)) + o, 0.0), 1.0)


def fuzz_lobe_over_cos(wo, wi, r):
    # The LTC D(ωi)/cosθi: a clamped cosine through M⁻¹ = [[a, 0, b], [0, a, 0], [0, 0, 1]] in the
    # frame whose x axis is ωo's tangential direction.
    x, y = wo[2], min(max(r, 0.01), 1.0)
    a = (2.58126 * x + 0.813703 * y) * y / (1.0 + 0.310327 * x * x + 2.60994 * x * y)
    b = math.sqrt(1.0 - x) * (y - 1.0) * y ** 3 / (0.0000254053 + 1.71228 * x - 1.71506 * x * y + 1.34174 * y * y)
    t = np.array([wo[0], wo[1], 0.0])
    n = np.linalg.norm(t)
    t = t / n if n > 1e-7 else np.array([1.0, 0.0, 0.0])
    bt = np.array([-t[1], t[0], 0.0])
    w = np.array([np.dot(wi, t), np.dot(wi, bt), wi[2]])
    o = np.array([a * w[0] + b * w[2], a * w[1], w[2]])
    return (a / np.dot(o, o)) ** 2 / PI


# ---- thin film (Belcour & Barla 2017) ----------------------------------------------------------

_XYZ_TO_709 = np.array([[3.2404542, -1.5371385, -0.4985314], [-0.9692660, 1.8760108, 0.0415560], [0.0556434, -0.2040259, 1.0572252]])


def _amplitudes(c1, n1, n2):
    # Fresnel amplitudes (s, p) from real n1 into complex n2 at cos θ1 (arrays), and cos θ2.
    eta = complex(n2) / n1
    c2 = np.sqrt(1 - (1 - c1 * c1) / (eta * eta) + 0j)
    return (c1 - eta * c2) / (c1 + eta * c2), (eta * c1 - c2) / (eta * c1 + c2), c2


def _sensitivity(opd, shift, channel=None):
    # The CIE 1931 colour-matching functions' Fourier transform at optical path differences opd
    # (nm, an array) and phases `shift`, the paper's Gaussian fits, normalised to 1 at 0; then
    # Rec. 709 relative to the flat spectrum: (3, n).
    phase = 2 * PI * opd * 1e-9
    val = np.array([5.4856e-13, 4.4201e-13, 5.2481e-13])[:, None]
    pos = np.array([1.6810e6, 1.7953e6, 2.2084e6])[:, None]
    var = np.array([4.3278e9, 9.3046e9, 6.6121e9])[:, None]
    xyz = val * np.sqrt(2 * PI * var) * np.cos(pos * phase + shift) * np.exp(-var * phase * phase)
    xyz[0] += 9.7470e-14 * math.sqrt(2 * PI * 4.5282e9) * np.cos(2.2399e6 * phase + shift) * np.exp(-4.5282e9 * phase * phase)
    xyz /= 1.0685e-7
    if channel is not None:  # one Rec. 709 channel only
        return (_XYZ_TO_709[channel] @ xyz) / (_XYZ_TO_709[channel] @ np.ones(3))
    return (_XYZ_TO_709 @ xyz) / (_XYZ_TO_709 @ np.ones(3))[:, None]


def film_reflectance(c1, n1, n2, d_nm, n3, channel=None):
    """The film's RGB reflectance for natural light at the cosines c1 (array): (3, n). Per
    polarisation R12 + Rs + Σ_{m≤3} 2 C_m S_m, C_m = (Rs − T121) √(R12 R23)^m."""
    c1 = np.clip(np.atleast_1d(np.asarray(c1, float)), 0, 1)
    tir = (n1 / n2) ** 2 * (1 - c1 * c1) >= 1
    rs12, rp12, c2 = _amplitudes(c1, n1, n2)
    rs23, rp23, _ = _amplitudes(np.where(tir, 1.0, c2.real), n2, n3)
    opd = 2 * n2 * d_nm * c2.real
    shape = (len(c1),) if channel is not None else (3, len(c1))
    out = np.zeros(shape)
    for r12, r23 in ((rs12, rs23), (rp12, rp23)):
        R12, R23 = np.abs(r12) ** 2, np.abs(r23) ** 2
        phi = np.angle(-r12) + np.angle(r23)
        T121 = 1 - R12
        R123 = np.clip(R12 * R23, 1e-12, 0.9999)
        Rs = T121 ** 2 * R23 / (1 - R123)
        I = np.broadcast_to(R12 + Rs, shape).copy()
        cm = Rs - T121
        for m in (1, 2, 3):
            cm = cm * np.sqrt(R123)
            I += 2 * cm * _sensitivity(m * opd, m * phi, channel)
        out += 0.5 * I
    return np.where(tir, 1.0, np.clip(out, 0, 1))


def gulbrandsen(r, g):
    # Gulbrandsen 2014: the complex index with normal reflectance r and edge tint g.
    r = min(max(r, 0.0), 0.9999)
    sr = math.sqrt(r)
    n = g * (1 - r) / (1 + r) + (1 - g) * (1 + sr) / (1 - sr)
    k = math.sqrt(max(0.0, (r * (n + 1) ** 2 - (n - 1) ** 2) / (1 - r)))
    return complex(n, k)


# ---- the albedos, by quadrature in half-vector space -----------------------------------------

_U, _UW = np.polynomial.legendre.leggauss(48)
_U, _UW = 0.5 * (_U + 1), 0.5 * _UW
_NPHI = 192


def lobe_albedo(wo, ax, ay, fresnel_fn):
    """E(ωo) of a GGX lobe for each Fresnel weighting fresnel_fn(cos θd) -> (channels, n): h drawn
    from an isotropic GGX of α = √(αx αy) (its own density divided out), Gauss–Legendre in that
    density's u, midpoint in φ."""
    a = math.sqrt(ax * ay)
    phi = 2 * PI * (np.arange(_NPHI) + 0.5) / _NPHI
    u = _U[:, None]
    tan2 = a * a * u / (1 - u)
    ct = 1 / np.sqrt(1 + tan2)
    st = np.sqrt(1 - ct * ct)
    h = np.stack([st * np.cos(phi)[None, :], st * np.sin(phi)[None, :], np.broadcast_to(ct, (len(_U), _NPHI))], -1)
    pdf_h = ggx_d(h, a, a) * h[..., 2]  # density of (u uniform, φ uniform) over ωh
    wo_h = np.sum(h * wo, -1)
    wi = 2 * wo_h[..., None] * h - wo
    ok = (wi[..., 2] > 0) & (wo_h > 0)
    f = np.where(ok, ggx_d(h, ax, ay) * g2(wo, np.where(ok[..., None], wi, [0, 0, 1]), ax, ay) * wo_h / wo[2], 0.0)
    weight = f / pdf_h * (_UW[:, None] / _NPHI)
    fr = fresnel_fn(np.clip(wo_h, 0, 1).ravel()).reshape((-1,) + wo_h.shape)
    return np.sum(fr * weight[None], axis=(1, 2))


def direction(mu, phi):
    s = math.sqrt(max(0.0, 1 - mu * mu))
    return np.array([s * math.cos(phi), s * math.sin(phi), mu])


_MU, _MUW = np.polynomial.legendre.leggauss(14)
_MU, _MUW = 0.5 * (_MU + 1), 0.5 * _MUW
_MUF, _MUFW = np.polynomial.legendre.leggauss(48)  # the mean Fresnel's nodes
_MUF, _MUFW = 0.5 * (_MUF + 1), 0.5 * _MUFW


def lobe_average(ax, ay, fresnel_fn):
    # (1/π)∫E cos dω: Gauss–Legendre in μ, midpoint in φ (a quarter turn: GGX's symmetry).
    nphi = 1 if ax == ay else 6
    total = 0
    for j in range(nphi):
        phi = (j + 0.5) / nphi * PI / 2
        for mu, w in zip(_MU, _MUW):
            total = total + w * 2 * mu * lobe_albedo(direction(mu, phi), ax, ay, fresnel_fn) / nphi
    return total


def kc(f_avg, e_avg):
    return f_avg * f_avg * e_avg / (1 - f_avg * (1 - e_avg))


# ---- the model ----------------------------------------------------------------------------

class OpenPbr:
    def __init__(self, params):
        p = dict(DEFAULTS)
        p.update(params)
        self.p = p
        C = p["coat_weight"]
        rb, rc = p["specular_roughness"], p["coat_roughness"]
        r_base = lerp(rb, min(1.0, rb ** 4 + 2 * rc ** 4) ** 0.25, C)  # "Coat / Roughening"
        self.ab = alphas(r_base, p["specular_roughness_anisotropy"])
        self.ac = alphas(rc, p["coat_roughness_anisotropy"])
        nb, nc = p["specular_ior"], p["coat_ior"]
        eta_bc = nc / nb if nc > nb else nb / nc  # "Coat / Total internal reflection"
        self.eta_b = modulated_eta(lerp(nb, eta_bc, C), p["specular_weight"])
        self.eta_c = nc
        xi = p["specular_weight"]
        self.f0 = np.asarray(p["base_color"], float) * p["base_weight"]
        tint = p["specular_color"]
        plain_metal = lambda c: np.clip(xi * f82(self.f0, tint, c), 0, 1)
        plain_diel = lambda c: np.vstack([fresnel(c, self.eta_b)] * 3)
        film_w = p["thin_film_weight"]
        if film_w > 0:
            # "Thin-film iridescence", under the coat (the medium above has index lerp(1, n_c, C)),
            # over the dielectric (index η′ relative to that medium) or the metal (Gulbrandsen).
            n1, n2, d = lerp(1.0, nc, C), p["thin_film_ior"], p["thin_film_thickness"] * 1000.0
            n_metal = [gulbrandsen(self.f0[c], tint[c]) for c in range(3)]

            # The closed form on 8193 nodes uniform in cos θd, read linearly: a finer grid in another
            # variable than facet's 256 nodes in the film's inner cosine.
            grid = np.linspace(0.0, 1.0, 8193)
            tab_d = film_reflectance(grid, n1, n2, d, self.eta_b * n1)
            tab_m = np.vstack([film_reflectance(grid, n1, n2, d, n_metal[ch], ch) for ch in range(3)])

            def film_diel(c):
                c = np.clip(np.atleast_1d(c), 0, 1)
                return np.vstack([np.interp(c, grid, tab_d[ch]) for ch in range(3)])

            def film_metal(c):
                c = np.clip(np.atleast_1d(c), 0, 1)
                return np.vstack([np.interp(c, grid, tab_m[ch]) for ch in range(3)])

            self.diel_f = lambda c: lerp(plain_diel(c), film_diel(c), film_w)
            self.metal_f = lambda c: lerp(plain_metal(c), film_metal(c) * min(1.0, xi), film_w)
        else:
            self.diel_f, self.metal_f = plain_diel, plain_metal
        self.base_fresnel = lambda c: np.vstack([np.ones_like(c), self.diel_f(c), self.metal_f(c)])
        avg = lobe_average(*self.ab, self.base_fresnel)
        self.e1_avg = avg[0]
        mu, w = _MUF, _MUFW
        self.ms_spec = kc(np.sum(w * 2 * mu * self.diel_f(mu), axis=1), self.e1_avg)
        self.ms_metal = kc(np.sum(w * 2 * mu * self.metal_f(mu), axis=1), self.e1_avg)
        if C > 0:
            self.coat_fresnel = lambda c: np.vstack([np.ones_like(c), fresnel(c, self.eta_c)])
            self.ec1_avg = lobe_average(*self.ac, self.coat_fresnel)[0]
            self.ms_coat = kc(fresnel_average(self.eta_c), self.ec1_avg)
        # "Coat / Darkening": K_r, r_b and the base's albedo at normal incidence.
        self.k_r = 1 - (1 - fresnel_average(self.eta_c)) / self.eta_c ** 2
        fs = ((1 - nb) / (1 + nb)) ** 2
        self.r_b = lerp(lerp(1.0, rb, min(1.0, xi * fs)), rb, p["base_metalness"])
        e0 = lobe_albedo(np.array([0.0, 0.0, 1.0]), *self.ab, self.base_fresnel)
        e_spec0 = e0[1:4] + self.ms_spec * (1 - e0[0])
        sigma = p["base_diffuse_roughness"]
        e_t = lerp(eon_directional(p["base_color"], sigma, 1.0) * p["base_weight"], eon_directional(p["subsurface_color"], sigma, 1.0),
                   p["subsurface_weight"])
        e_diel = np.asarray(p["specular_color"]) * e_spec0 + (1 - e_spec0) * e_t
        e_metal = e0[4:] + self.ms_metal * (1 - e0[0])
        self.e_b = lerp(e_diel, e_metal, p["base_metalness"])

    def layers(self, wo):
        eb = lobe_albedo(wo, *self.ab, self.base_fresnel)
        out = {"e1": eb[0], "spec": eb[1:4] + self.ms_spec * (1 - eb[0]), "metal": eb[4:] + self.ms_metal * (1 - eb[0])}
        if self.p["coat_weight"] > 0:
            ec = lobe_albedo(wo, *self.ac, self.coat_fresnel)
            out["c1"] = ec[0]
            out["coat"] = ec[1] + self.ms_coat * (1 - ec[0])
        return out

    def eval(self, wo, wi):
        p = self.p
        wo, wi = np.asarray(wo, float), np.asarray(wi, float)
        if wo[2] <= 0 or wi[2] <= 0:
            return np.zeros(3)
        lo, li = self.layers(wo), self.layers(wi)
        shape, cos_d = microfacet(wo, wi, *self.ab)
        comp = (1 - lo["e1"]) * (1 - li["e1"]) / (PI * (1 - self.e1_avg))
        sigma = p["base_diffuse_roughness"]
        below = lerp(eon(wo, wi, p["base_color"], sigma) * p["base_weight"], eon(wo, wi, p["subsurface_color"], sigma), p["subsurface_weight"])
        spec = shape * self.diel_f(np.array([cos_d]))[:, 0] + self.ms_spec * comp
        diel = np.asarray(p["specular_color"]) * spec + np.maximum(0.0, 1 - lo["spec"]) * below
        metal = shape * self.metal_f(np.array([cos_d]))[:, 0] + self.ms_metal * comp
        f = lerp(diel, metal, p["base_metalness"])
        C = p["coat_weight"]
        if C > 0:
            cshape, _ = microfacet(wo, wi, *self.ac)
            ccomp = (1 - lo["c1"]) * (1 - li["c1"]) / (PI * (1 - self.ec1_avg))
            coat = cshape * fresnel(cos_d, self.eta_c) + self.ms_coat * ccomp
            inv_mu_t = lambda m: 1 / math.sqrt(max(1 - (1 - m * m) / self.eta_c ** 2, 1e-6))
            tint = np.asarray(p["coat_color"], float) ** (0.5 * (inv_mu_t(wo[2]) + inv_mu_t(wi[2])))
            k = lerp(fresnel(wo[2], self.eta_c), self.k_r, self.r_b)
            delta = (1 - k) / (1 - self.e_b * k)
            scale = lerp(1.0, tint * max(0.0, 1 - lo["coat"]), C) * lerp(1.0, delta, C * p["coat_darkening"])
            f = C * coat + scale * f
        F = p["fuzz_weight"]
        if F > 0:
            e = fuzz_albedo(wo[2], p["fuzz_roughness"])
            f = np.asarray(p["fuzz_color"]) * F * e * fuzz_lobe_over_cos(wo, wi, p["fuzz_roughness"]) + (1 - F * e) * f
        return f


def brdf(params, wo, wi):
    return OpenPbr(params).eval(wo, wi)
