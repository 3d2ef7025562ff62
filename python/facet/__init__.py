"""facet — the microfacet BRDF toolkit from Python and numpy.

The same verified C++ library as the `facet` command line (its floats, bit for bit), vectorised
over numpy arrays, with the GIL released and the rows split over threads:

    import numpy as np, facet
    gold = facet.Material(baseColor=(1.0, 0.71, 0.29), metallic=1, roughness=0.3)
    wo = np.array([[0.0, 0.6, 0.8]]); wi = np.array([[0.0, -0.6, 0.8]])
    facet.eval(gold, wo, wi)                       # f, (N, 3) float32
    wi, pdf, weight = facet.sample(gold, wo, np.random.rand(1000, 3))
    albedo, se = facet.albedo(gold, np.linspace(0, 1, 11), n=100_000)
    facet.D_gtr(np.cos(theta), 0.09, 2)            # the seed's terms, vectorised
    image = facet.render("scenes/cornell.json", spp=16, width=160, height=120)  # (H, W, 3)

Materials: Material (the Disney parameters, as in JSON and the CSV contract), Measured (MERL
files), Brdf (BRDF Explorer .brdf files, evaluated by their GLSL), material_array (a structured array of N materials, one per row). Checks: verify, fit.
docs/python.md has the whole reference; every function has a docstring (help(facet.eval)).
"""

import json as _json
import os as _os

import numpy as _np

from ._facet import (  # noqa: F401  (the public names)
    Brdf,
    D_gtr,
    F_dielectric,
    F_schlick,
    Fd_burley,
    G1,
    InputError,
    Material,
    Measured,
    __version__,
    albedo,
    albedo_row_seed,
    burley_retro_factor,
    alpha_from_roughness,
    alpha_g_remap,
    clearcoat_alpha,
    eval as _eval,
    f0_from_ior,
    f0_from_specular,
    fit,
    fit_brdf,
    gtr_normalization,
    ior_from_f0,
    lambda_ggx,
    pdf as _pdf,
    sample as _sample,
    specular_from_ior,
    verify,
)
from . import _facet

# The Disney defaults (the library's DisneyMaterial), for material_array's missing fields.
_DEFAULTS = _facet._defaults()

#: The material parameters of the CSV contract, in order (the library's names): the fields of
#: material_array.
PARAMETERS = tuple(_DEFAULTS)
#: The other fields material_array takes (and the CSV columns of the same names): transmission
#: (specTrans, diffTrans in [0, 1], ior in [1, 3], thin 0 or 1; a transmissive row is the BSDF) and
#: glTF's sheen layer (khrSheenColor_r/_g/_b, khrSheenRoughness; or khrSheenColor as a triple).
EXTRA_PARAMETERS = ("specTrans", "diffTrans", "ior", "thin", "khrSheenColor_r", "khrSheenColor_g", "khrSheenColor_b", "khrSheenRoughness")


def _leading_shape(name, a):
    """The shape of an (..., 3) array of directions or u triples without its last axis."""
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"{name}: expected shape (..., 3), got {a.shape}")
    return a.shape[:-1]


def _any_shape(fn, second):
    """fn (eval, pdf or sample) over arrays of any shape (..., 3): an image of directions (H, W, 3)
    gives (H, W, 3) values (pdf: (H, W)). The leading shapes broadcast as numpy's do, a material
    array's included; the rows go to the library flattened, the results come back in that shape.
    (N, 3) and (3,) arrays go through as they are."""

    def wrapper(material, wo, other, **kw):
        a, b = _np.asarray(wo), _np.asarray(other)
        m = material if isinstance(material, _np.ndarray) else None
        if a.ndim <= 2 and b.ndim <= 2 and (m is None or m.ndim <= 1):
            return fn(material, a, b, **kw)
        shape = _np.broadcast_shapes(_leading_shape("wo", a), _leading_shape(second, b), () if m is None else m.shape)
        flat = lambda x: _np.ascontiguousarray(_np.broadcast_to(x, shape + (3,))).reshape(-1, 3)
        if m is not None:
            material = _np.ascontiguousarray(_np.broadcast_to(m, shape)).reshape(-1)
        out = fn(material, flat(a), flat(b), **kw)
        back = lambda r: r.reshape(shape + r.shape[1:])
        return tuple(back(r) for r in out) if isinstance(out, tuple) else back(out)

    wrapper.__name__, wrapper.__qualname__ = fn.__name__, fn.__name__
    wrapper.__doc__ = (fn.__doc__ or "") + "\n\nwo and " + second + " may have any shape (..., 3) (an image of directions): " \
        "the leading shapes broadcast as numpy's, and the results have that shape (with 3 for RGB or wi).\n"
    return wrapper


eval = _any_shape(_eval, "wi")
pdf = _any_shape(_pdf, "wi")
sample = _any_shape(_sample, "u")


def G2(cos_theta_o, cos_theta_i, alpha, correlated=True):
    """Seed eq. (6): Smith GGX masking-shadowing G2 for the pair (isotropic).

    correlated=True is the height-correlated form 1 / (1 + Λo + Λi) that `principled` uses;
    False the separable product G1(wo) G1(wi) of `disney2012`.
    """
    f = _facet._G2_correlated if correlated else _facet._G2_separable
    return f(cos_theta_o, cos_theta_i, alpha)


def material_array(n=None, **params):
    """A structured array of materials, one per row, for eval / sample / pdf / albedo.

    Each keyword is a parameter of PARAMETERS (or baseColor, an (N, 3) array or an RGB triple)
    given as a number (the same for every row) or an array of N values; the others take the
    Disney defaults. n: the row count when every value is a number.

        facet.material_array(roughness=np.linspace(0, 1, 100), metallic=1)
    """
    sheen = params.pop("khrSheenColor", None)
    if sheen is not None:
        c3 = _np.asarray(sheen, dtype=_np.float64)
        c3 = c3[None, :] if c3.shape == (3,) else c3
        if c3.ndim != 2 or c3.shape[1] != 3:
            raise ValueError(f"khrSheenColor: expected an RGB triple or an (N, 3) array, got shape {c3.shape}")
        for k, c in enumerate("rgb"):
            params.setdefault(f"khrSheenColor_{c}", c3[:, k] if c3.shape[0] > 1 else float(c3[0, k]))
    base = params.pop("baseColor", None)
    if base is not None:
        b = _np.asarray(base, dtype=_np.float64)
        if b.shape == (3,):
            b = b[None, :]
        if b.ndim != 2 or b.shape[1] != 3:
            raise ValueError(f"baseColor: expected an RGB triple or an (N, 3) array, got shape {b.shape}")
        for k, c in enumerate("rgb"):
            params.setdefault(f"baseColor_{c}", b[:, k] if b.shape[0] > 1 else float(b[0, k]))
    for name in params:
        if name not in PARAMETERS and name not in EXTRA_PARAMETERS:
            raise ValueError(f"material_array: '{name}' is not a material parameter (known: baseColor, {', '.join(PARAMETERS)}, "
                             f"khrSheenColor, {', '.join(EXTRA_PARAMETERS)})")
    lengths = {name: len(_np.atleast_1d(v)) for name, v in params.items() if _np.ndim(v) > 0}
    counts = set(lengths.values())
    if len(counts) > 1:
        raise ValueError(f"material_array: the arrays have different lengths: {lengths}")
    rows = counts.pop() if counts else (1 if n is None else int(n))
    if n is not None and rows != int(n):
        raise ValueError(f"material_array: n = {n} but the arrays have {rows} rows")
    extras = [p for p in EXTRA_PARAMETERS if p in params]  # transmission, the sheen layer: only where given
    out = _np.empty(rows, dtype=[(p, _np.float32) for p in PARAMETERS + tuple(extras)])
    for p in PARAMETERS:
        out[p] = params.get(p, _DEFAULTS[p])
    for p in extras:
        out[p] = params[p]
    return out


def render(scene=None, *, builtin="default", spp=None, width=None, height=None, max_depth=None, seed=1,
           threads=0, model=None, env=None, env_strength=None, env_rotation=None, time=None, aov=None, out=None,
           exposure=0.0, quiet=False, aperture_radius=None, focus_distance=None, shadow_caustics=None):
    """Path-traces a scene and returns its linear radiance as a float32 array (height, width, 3).

    scene: a file (facet JSON, glTF .gltf/.glb, OBJ), a dict in facet's JSON scene form
    (docs/scene-format.md; relative paths from the working directory), or None for the built-in
    scene `builtin` ("default", "grid" or "furnace"). spp, width, height, max_depth: None keeps the scene's
    own (else 64 spp, 800 x 450, depth 16). model overrides every Disney material's model; env
    replaces the environment with a map (.hdr, .exr), env_strength scales it and env_rotation turns
    it about the up axis in degrees (as `facet render --env-rotation`, docs/scene-format.md).
    time: a budget in seconds — passes until it is spent (spp, if given, caps them), as
    `facet render --time`. aov: "albedo", "normal", "depth" or a list of them: the call then returns
    (image, {name: array}) — albedo and normal (H, W, 3), depth (H, W). out: also write the files
    `facet render --out` writes (a .png with its .exr beside it, an .exr with the AOV layers, or a
    .pfm), atomically, and say so on stderr unless quiet; exposure applies to the PNG.
    aperture_radius, focus_distance: a thin-lens camera (`--aperture-radius`, `--focus-distance`):
    the lens's radius in scene units (0: a pinhole) and the distance to the plane in focus (None:
    the scene's camera's, else the distance to its lookAt).
    shadow_caustics: "off", "delta" or "all" (`--shadow-caustics`: light through smooth glass spheres
    by manifold next-event estimation for point, spot and directional lights, or area lights too;
    None: the scene's render.shadowCaustics, else "all").
    The image is bit-identical for any thread count, and the same as `facet render` writes to its
    EXR. Ctrl-C (KeyboardInterrupt) stops the render at the end of the pass in progress.
    """
    text = ""
    path = None
    if isinstance(scene, dict):
        text = _json.dumps(scene, allow_nan=False)
    elif scene is not None:
        path = _os.fspath(scene)
    aovs = [aov] if isinstance(aov, str) else list(aov or [])
    return _facet._render(path, text, builtin, spp, width, height, max_depth, seed, threads, model or "",
                          "" if env is None else _os.fspath(env), env_strength, env_rotation, time, aovs,
                          "" if out is None else _os.fspath(out), float(exposure), bool(quiet), aperture_radius, focus_distance,
                          shadow_caustics or "")


__all__ = [
    "Material", "Measured", "InputError", "PARAMETERS", "material_array",
    "eval", "pdf", "sample", "albedo", "albedo_row_seed", "verify", "fit", "fit_brdf", "render",
    "D_gtr", "gtr_normalization", "lambda_ggx", "G1", "G2", "F_schlick", "F_dielectric", "Fd_burley", "burley_retro_factor",
    "alpha_from_roughness", "alpha_g_remap", "clearcoat_alpha", "f0_from_ior", "ior_from_f0",
    "f0_from_specular", "specular_from_ior", "__version__",
]
