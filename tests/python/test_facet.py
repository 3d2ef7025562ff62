"""pytest for the Python module facet (python/): every function against the CLI's output on the same
inputs (bit-identical floats), broadcasting, thread-count independence, bad inputs, a fit round
trip and renders. Run by CTest as
    /usr/bin/python3 -m pytest tests/python  (FACET_CLI=build/release/facet, PYTHONPATH=build/release/python)
"""

import csv
import io
import json
import os
import pickle
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import facet

CLI = os.environ.get("FACET_CLI", "build/release/facet")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run_cli(args, stdin=None):
    r = subprocess.run([CLI] + args, input=stdin, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"facet {' '.join(args)}: exit {r.returncode}: {r.stderr}"
    return r.stdout


def csv_floats(text):
    rows = list(csv.reader(io.StringIO(text)))
    # 9 significant digits: the exact float32 round trip.
    return rows[0], np.array([[np.float32(x) for x in r] for r in rows[1:]], dtype=np.float32)


def unit(rng, n, lower=False):
    v = rng.normal(size=(n, 3))
    if not lower:
        v[:, 2] = np.abs(v[:, 2])
    return (v / np.linalg.norm(v, axis=1, keepdims=True)).astype(np.float32)


def fmt9(a):
    return [f"{x:.9g}" for x in a]


def random_materials(rng, n):
    params = {p: rng.random(n).astype(np.float32) for p in facet.PARAMETERS}
    return facet.material_array(**params)


def materials_csv(mats, *columns):
    names = list(mats.dtype.names)
    lines = [",".join(names + [c for group in columns for c in group[0]])]
    for i in range(len(mats)):
        cells = fmt9([mats[p][i] for p in names])
        for _, values in columns:
            cells += fmt9(values[i])
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


WO = (["wo_x", "wo_y", "wo_z"],)
WI = (["wi_x", "wi_y", "wi_z"],)
U = (["u1", "u2", "u3"],)


# ---- against the CLI, bit for bit --------------------------------------------------------------

@pytest.mark.parametrize("model", ["principled", "disney2012"])
def test_eval_pdf_sample_albedo_match_the_cli(model):
    rng = np.random.default_rng(1)
    n = 400
    mats = random_materials(rng, n)
    wo, wi = unit(rng, n), unit(rng, n, lower=True)  # wi below the surface: f = 0 rows too
    u = rng.random((n, 3)).astype(np.float32)
    text = materials_csv(mats, (WO[0], wo), (WI[0], wi))
    _, cli_f = csv_floats(run_cli(["brdf", "eval", "--model", model], text))
    _, cli_p = csv_floats(run_cli(["brdf", "pdf", "--model", model], text))
    np.testing.assert_array_equal(facet.eval(mats, wo, wi, model=model), cli_f)
    np.testing.assert_array_equal(facet.pdf(mats, wo, wi, model=model), cli_p[:, 0])

    text = materials_csv(mats, (WO[0], wo), (U[0], u))
    _, cli_s = csv_floats(run_cli(["brdf", "sample", "--model", model], text))
    s_wi, s_pdf, s_w = facet.sample(mats, wo, u, model=model)
    np.testing.assert_array_equal(s_wi, cli_s[:, 0:3])
    np.testing.assert_array_equal(s_pdf, cli_s[:, 3])
    np.testing.assert_array_equal(s_w, cli_s[:, 4:7])

    k = 40
    text = materials_csv(mats[:k], (WO[0], wo[:k]))
    _, cli_a = csv_floats(run_cli(["brdf", "albedo", "--model", model, "--samples", "3000", "--seed", "5"], text))
    a, se = facet.albedo(mats[:k], wo[:k], 3000, seed=5, model=model)
    np.testing.assert_array_equal(a, cli_a[:, 0:3])
    np.testing.assert_array_equal(se, cli_a[:, 3:6])


def test_one_material_broadcast_matches_the_cli_and_the_per_row_form():
    rng = np.random.default_rng(2)
    n = 300
    gold = facet.Material(baseColor=(1.0, 0.71, 0.29), metallic=1, roughness=0.3, anisotropic=0.5)
    wo, wi = unit(rng, n), unit(rng, n)
    cols = "baseColor_r,baseColor_g,baseColor_b,metallic,roughness,anisotropic"
    lines = [cols + ",wo_x,wo_y,wo_z,wi_x,wi_y,wi_z"]
    for i in range(n):
        lines.append(",".join(["1", "0.71", "0.29", "1", "0.3", "0.5"] + fmt9(wo[i]) + fmt9(wi[i])))
    _, cli_f = csv_floats(run_cli(["brdf", "eval"], "\n".join(lines) + "\n"))
    f = facet.eval(gold, wo, wi)
    np.testing.assert_array_equal(f, cli_f)
    # The same material in every row of a list, and one wo for every row.
    np.testing.assert_array_equal(facet.eval([gold] * n, wo, wi), f)
    np.testing.assert_array_equal(facet.eval(gold, wo[0], wi)[0], f[0])
    assert facet.eval(gold, wo[0], wi).shape == (n, 3)


def test_render_errors_name_python_arguments():
    with pytest.raises(ValueError) as e:
        facet.render(builtin="grd")
    assert str(e.value).startswith("builtin: 'grd'") and "--builtin" not in str(e.value), str(e.value)


def test_numbers_read_as_written():
    # A float widened to double is 0.949999988079071: attributes and repr show the float's
    # shortest decimal instead, which is what the user wrote.
    m = facet.Material(roughness=0.95, baseColor=(0.9, 0.6, 0.2))
    assert m.roughness == 0.95 and m.baseColor == (0.9, 0.6, 0.2)
    assert '"roughness":0.95' in repr(m) and "0.94999" not in repr(m), repr(m)


RGL = os.path.join(ROOT, "..", "shared", "data", "rgl", "vch_golden_yellow_rgb.bsdf")


@pytest.mark.skipif(not os.path.exists(RGL), reason="../shared/data/rgl is absent")
def test_an_rgl_file_is_a_measured_brdf_as_on_the_cli(tmp_path):
    m = facet.Measured.load(RGL)
    assert m.invalid_samples == 0 and "vch_golden_yellow_rgb" in repr(m)
    rng = np.random.default_rng(5)
    n = 100
    wo, wi = unit(rng, n), unit(rng, n)
    lines = ["wo_x,wo_y,wo_z,wi_x,wi_y,wi_z"] + [",".join(fmt9(wo[i]) + fmt9(wi[i])) for i in range(n)]
    _, cli_f = csv_floats(run_cli(["brdf", "eval", "--measured", RGL], "\n".join(lines) + "\n"))
    np.testing.assert_array_equal(facet.eval(m, wo, wi), cli_f)
    with pytest.raises(ValueError, match="RGL"):
        m.save(str(tmp_path / "x.binary"))
    with pytest.raises(ValueError, match="MERL"):
        facet.Measured.load(RGL, trilinear=True)
    fitted, residual = facet.fit(m, bins=500, starts=2, threads=2)
    assert fitted.roughness < 0.6 and 0 < residual < 1


def test_measured_matches_the_cli(tmp_path):
    m = facet.Material(baseColor=(0.8, 0.3, 0.2), roughness=0.4, name="red")
    table = facet.Measured.tabulate(m)
    path = str(tmp_path / "red.binary")
    table.save(path)
    loaded = facet.Measured.load(path)
    assert loaded.invalid_samples == table.invalid_samples > 0  # bins below the horizon
    rng = np.random.default_rng(3)
    n = 200
    wo, wi = unit(rng, n), unit(rng, n)
    lines = ["wo_x,wo_y,wo_z,wi_x,wi_y,wi_z"] + [",".join(fmt9(wo[i]) + fmt9(wi[i])) for i in range(n)]
    _, cli_f = csv_floats(run_cli(["brdf", "eval", "--measured", path], "\n".join(lines) + "\n"))
    np.testing.assert_array_equal(facet.eval(loaded, wo, wi), cli_f)
    np.testing.assert_array_equal(facet.eval(table, wo, wi), cli_f)
    # The table reproduces the analytic BRDF near the bins' centres (a loose sanity bound).
    f_a, f_m = facet.eval(m, wo, wi), facet.eval(loaded, wo, wi)
    assert np.median(np.abs(f_m - f_a) / np.maximum(f_a, 1e-3)) < 0.1


def test_terms_match_the_cli_plot_and_their_closed_forms(tmp_path):
    out = tmp_path / "terms.csv"
    run_cli(["plot", "terms", "--roughness", "0.5", "--f0", "0.04", "--theta-v", "45", "--out", str(tmp_path / "t.png"),
             "--csv", str(out)])
    rows = list(csv.DictReader(open(out)))
    ang = np.radians([float(r["angle_deg"]) for r in rows])
    c = np.cos(ang).astype(np.float32)
    alpha = facet.alpha_from_roughness(0.5)
    assert alpha == np.float32(0.25)
    col = lambda k: np.array([float(r[k]) for r in rows])
    np.testing.assert_allclose(facet.D_gtr(c, alpha, 2.0), col("D_gtr2"), rtol=2e-5)
    # GTR1 at α = 0.001 is so steep near θh = 0 that the float rounding of cos θh (numpy's here, the
    # plot's sin/cos of the angle there) moves it by 3e-4.
    np.testing.assert_allclose(facet.D_gtr(c, facet.clearcoat_alpha(1.0), 1.0), col("D_gtr1"), rtol=1e-3)
    np.testing.assert_allclose(facet.F_schlick(0.04, c), col("F_schlick"), rtol=2e-5)
    np.testing.assert_allclose(facet.G1(c, alpha), col("G1_i"), rtol=2e-5)
    cv = np.float32(np.cos(np.radians(45)))
    np.testing.assert_allclose(facet.G2(cv, c, alpha, correlated=False), col("G_separable"), rtol=2e-5)
    np.testing.assert_allclose(facet.G2(cv, c, alpha), col("G_correlated"), rtol=2e-5)

    # Closed forms: D is normalised (∫ D cos θh dω = 1) for γ = 1, 2 and others.
    t = np.linspace(0, np.pi / 2, 200001)
    for a, g in [(0.1, 2.0), (0.5, 2.0), (0.3, 1.0), (0.05, 1.0), (0.4, 1.5), (0.6, 3.0)]:
        d = facet.D_gtr(np.cos(t).astype(np.float32), a, g).astype(np.float64)
        integral = np.trapz(d * np.cos(t) * np.sin(t), t) * 2 * np.pi
        assert abs(integral - 1) < 2e-3, (a, g, integral)
    # Schlick, Smith Λ for GGX, Burley's FD90, the remap, F0 ↔ ior.
    np.testing.assert_allclose(facet.F_schlick(0.04, c), 0.04 + 0.96 * (1 - c) ** 5, rtol=1e-5, atol=1e-7)
    tan2 = (1 - c.astype(np.float64) ** 2) / c ** 2
    np.testing.assert_allclose(facet.G1(c[1:-1], 0.3), 2 / (1 + np.sqrt(1 + 0.09 * tan2[1:-1])), rtol=1e-5)
    fd = facet.burley_retro_factor(c, c, 1.0, 0.7)
    fd90 = 0.5 + 2 * 0.7
    np.testing.assert_allclose(fd, (1 + (fd90 - 1) * (1 - c) ** 5) ** 2, rtol=1e-5)
    np.testing.assert_allclose(facet.Fd_burley(c, c, 1.0, 0.7), fd / np.pi, rtol=1e-6)
    np.testing.assert_allclose(facet.burley_retro_factor(c, c, 1.0, 0.5), col("Fd_factor"), rtol=2e-5)
    np.testing.assert_allclose(facet.alpha_g_remap(np.array([0.0, 1.0])), [0.25, 1.0])
    np.testing.assert_allclose(facet.f0_from_ior(1.5), 0.04, rtol=1e-6)
    np.testing.assert_allclose(facet.ior_from_f0(0.04), 1.5, rtol=1e-5)
    np.testing.assert_allclose(facet.specular_from_ior(1.5), 0.5, rtol=1e-5)
    assert facet.F_dielectric(0.1, 1 / 1.5) == 1.0  # total internal reflection
    np.testing.assert_allclose(facet.F_dielectric(1.0, 1.5), 0.04, rtol=1e-5)
    np.testing.assert_allclose(facet.gtr_normalization(0.5, 2.0), 0.25 / np.pi)  # GGX: α²/π


# ---- broadcasting and threads ------------------------------------------------------------------

def test_broadcasting_rules():
    m = facet.Material(roughness=0.4)
    rng = np.random.default_rng(4)
    wo, wi = unit(rng, 5), unit(rng, 5)
    assert facet.eval(m, wo, wi).shape == (5, 3)
    assert facet.eval(m, wo[0], wi[0]).shape == (1, 3)
    assert facet.eval(m, wo[:1], wi).shape == (5, 3)
    assert facet.pdf(m, wo, wi[2]).shape == (5,)
    np.testing.assert_array_equal(facet.eval(m, wo[2], wi)[2], facet.eval(m, wo, wi)[2])
    with pytest.raises(ValueError, match="wi has 3 rows, wo has 5"):
        facet.eval(m, wo, wi[:3])
    with pytest.raises(ValueError, match="wo has 5 rows, material has 2"):
        facet.eval([m, m], wo, wi)
    assert facet.eval(m, np.zeros((0, 3)), np.zeros((0, 3))).shape == (0, 3)
    mats = facet.material_array(roughness=np.linspace(0, 1, 5), metallic=1)
    assert mats.shape == (5,) and np.all(mats["metallic"] == 1)
    np.testing.assert_array_equal(facet.eval(mats, wo, wi)[3], facet.eval(facet.Material(roughness=0.75, metallic=1), wo[3], wi[3])[0])


def test_any_shape_of_directions_gives_that_shape():
    """An image of directions (H, W, 3) gives an image of f (H, W, 3), of pdf (H, W), of samples;
    the values are the flat (N, 3) call's, and leading shapes broadcast as numpy's do."""
    m = facet.Material(roughness=0.4, metallic=0.5)
    rng = np.random.default_rng(8)
    wo, wi = unit(rng, 20).reshape(4, 5, 3), unit(rng, 20).reshape(4, 5, 3)
    f = facet.eval(m, wo, wi)
    assert f.shape == (4, 5, 3)
    np.testing.assert_array_equal(f.reshape(-1, 3), facet.eval(m, wo.reshape(-1, 3), wi.reshape(-1, 3)))
    p = facet.pdf(m, wo, wi)
    assert p.shape == (4, 5)
    np.testing.assert_array_equal(p.reshape(-1), facet.pdf(m, wo.reshape(-1, 3), wi.reshape(-1, 3)))
    # One view direction against an image of light directions; a material per row of the image.
    np.testing.assert_array_equal(facet.eval(m, wo[1, 2], wi)[3, 4], facet.eval(m, wo[1, 2], wi[3, 4])[0])
    mats = facet.material_array(roughness=np.linspace(0.1, 0.9, 4)).reshape(4, 1)
    g = facet.eval(mats, wo, wi)
    assert g.shape == (4, 5, 3)
    np.testing.assert_array_equal(g[2, 3], facet.eval(facet.Material(roughness=float(mats[2, 0]["roughness"])), wo[2, 3], wi[2, 3])[0])
    u = rng.random((4, 5, 3))
    s_wi, s_pdf, s_w = facet.sample(m, wo, u)
    assert s_wi.shape == (4, 5, 3) and s_pdf.shape == (4, 5) and s_w.shape == (4, 5, 3)
    flat = facet.sample(m, wo.reshape(-1, 3), u.reshape(-1, 3))
    np.testing.assert_array_equal(s_wi.reshape(-1, 3), flat[0])
    with pytest.raises(ValueError, match=r"wi: expected shape \(\.\.\., 3\)"):
        facet.eval(m, wo, np.zeros((4, 5, 2)))
    with pytest.raises(ValueError):
        facet.eval(m, wo, wi[:3])  # (3, 5) against (4, 5): no broadcast
    assert "any shape" in facet.eval.__doc__


def test_results_do_not_depend_on_the_thread_count():
    rng = np.random.default_rng(5)
    n = 100000
    m = facet.Material(roughness=0.3, clearcoat=1, sheen=0.5, anisotropic=0.7)
    wo, wi, u = unit(rng, n), unit(rng, n), rng.random((n, 3)).astype(np.float32)
    np.testing.assert_array_equal(facet.eval(m, wo, wi, threads=1), facet.eval(m, wo, wi, threads=2))
    np.testing.assert_array_equal(facet.eval(m, wo, wi, threads=1), facet.eval(m, wo, wi, threads=7))
    for a, b in zip(facet.sample(m, wo, u, threads=1), facet.sample(m, wo, u, threads=3)):
        np.testing.assert_array_equal(a, b)
    c = np.linspace(0.05, 1, 8)
    np.testing.assert_array_equal(facet.albedo(m, c, 2000, threads=1)[0], facet.albedo(m, c, 2000, threads=2)[0])
    mats = random_materials(rng, 2000)
    np.testing.assert_array_equal(facet.eval(mats, wo[:2000], wi[:2000], threads=1),
                                  facet.eval(mats, wo[:2000], wi[:2000], threads=2))


def test_layouts_and_dtypes_give_the_same_floats():
    rng = np.random.default_rng(6)
    m = facet.Material(roughness=0.5, metallic=0.3)
    wo, wi = unit(rng, 64), unit(rng, 64)
    ref = facet.eval(m, wo, wi)
    big = np.zeros((128, 6), dtype=np.float32)
    big[::2, 1:4] = wo
    np.testing.assert_array_equal(facet.eval(m, big[::2, 1:4], wi), ref)        # strided view
    np.testing.assert_array_equal(facet.eval(m, np.asfortranarray(wo), wi), ref)  # column-major
    np.testing.assert_array_equal(facet.eval(m, wo.T.copy().T, wi), ref)
    np.testing.assert_array_equal(facet.eval(m, wo.astype(np.float64), wi.astype(np.float64)), ref)
    np.testing.assert_array_equal(facet.eval(m, [0, 0, 1], [0, 0, 1]), facet.eval(m, np.array([0, 0, 1.0]), np.array([0, 0, 1.0])))
    with pytest.raises(TypeError, match="wo: dtype complex128 is not float32 or float64"):
        facet.eval(m, wo.astype(np.complex128), wi)
    with pytest.raises(TypeError, match="wi"):
        facet.eval(m, wo, np.array([["a", "b", "c"]]))


# ---- bad input ---------------------------------------------------------------------------------

def test_bad_inputs_raise_clear_errors():
    m = facet.Material()
    rng = np.random.default_rng(7)
    wo, wi = unit(rng, 10), unit(rng, 10)
    with pytest.raises(ValueError, match=r"wo: expected shape \(N, 3\) or \(3,\), got \(10, 2\)"):
        facet.eval(m, wo[:, :2], wi)
    bad = wo.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match=r"wo\[3\] = \(nan, nan, nan\) is not a unit vector"):
        facet.eval(m, bad, wi)
    bad = wi.copy()
    bad[7] *= 2
    bad[8] *= 3
    with pytest.raises(ValueError, match=r"wi\[7\] = .* is not a unit vector \(length 2\)"):
        facet.pdf(m, wo, bad, threads=2)
    u = rng.random((10, 3))
    u[4, 1] = 1.0
    with pytest.raises(ValueError, match=r"u\[4\] = .*: u2 = 1 is out of range \[0, 1\)"):
        facet.sample(m, wo, u)
    with pytest.raises(ValueError, match=r"\"roughness\" = 1.5 is out of range|roughness = 1.5 is out of range"):
        facet.Material(roughness=1.5)
    with pytest.raises(ValueError, match="roughness is not a finite number"):
        facet.Material(roughness=float("nan"))
    with pytest.raises(ValueError, match="unknown key \"roughnes\""):
        facet.Material(roughnes=0.2)
    with pytest.raises(ValueError, match="ior = 4 is out of range"):
        facet.Material(specTrans=1, ior=4)
    with pytest.raises(ValueError, match="need model principled"):
        facet.Material(specTrans=1, model="disney2012")
    with pytest.raises(ValueError, match="model: 'phong' is unknown"):
        facet.eval(facet.material_array(n=2), wo[:2], wi[:2], model="phong")
    with pytest.raises(ValueError, match=r"material\['metallic'\]\[1\] = 2 is out of range"):
        facet.eval(facet.material_array(metallic=np.array([0.0, 2.0])), wo[:2], wi[:2])
    with pytest.raises(ValueError, match="'shininess' is not a material parameter"):
        facet.material_array(shininess=[1, 2])
    with pytest.raises(TypeError, match="material: expected a facet.Material"):
        facet.eval("gold", wo, wi)
    with pytest.raises(ValueError, match=r"cos_theta_o\[1\] = 1.5 is out of range"):
        facet.albedo(m, [0.5, 1.5])
    with pytest.raises(ValueError, match="n = 0 must be a positive sample count"):
        facet.albedo(m, 0.5, 0)
    with pytest.raises(ValueError, match="threads = -1"):
        facet.eval(m, wo, wi, threads=-1)
    with pytest.raises(ValueError, match="missing.binary"):
        facet.Measured.load("/nonexistent/missing.binary")
    with pytest.raises(ValueError, match="does-not-exist.json"):
        facet.render("does-not-exist.json")
    with pytest.raises(ValueError, match=r"<scene>: /shapes/0.*radius"):
        facet.render({"shapes": [{"type": "sphere", "radius": -1}]}, spp=1, width=8, height=8)
    with pytest.raises(ValueError):
        facet.render({"shapes": [{"type": "sphere", "radius": float("nan")}]})
    assert isinstance(facet.InputError("x"), ValueError)


def test_truncated_measured_file(tmp_path):
    p = tmp_path / "short.binary"
    p.write_bytes(b"\x5a\x00\x00\x00" * 3 + b"\x00" * 100)
    with pytest.raises(ValueError, match="short.binary"):
        facet.Measured.load(str(p))


# ---- materials ---------------------------------------------------------------------------------

def test_material_json_round_trip_properties_and_pickle():
    m = facet.Material(name="glass", baseColor=0.9, roughness=0.2, specTrans=1, ior=1.45, thin=False)
    assert m.baseColor == pytest.approx((0.9, 0.9, 0.9))
    assert m.roughness == pytest.approx(0.2) and m.ior == pytest.approx(1.45) and m.transmissive
    assert m.model == "principled" and m.energy_conserving
    j = m.to_json()
    assert j["name"] == "glass" and j["specTrans"] == pytest.approx(1)
    again = facet.Material(**j)
    assert again.to_json() == j
    assert facet.Material.from_json(json.dumps(j)).to_json() == j
    assert pickle.loads(pickle.dumps(m)).to_json() == j
    r = m.replace(roughness=0.6)
    assert r.roughness == pytest.approx(0.6) and m.roughness == pytest.approx(0.2)
    assert "facet.Material" in repr(m)
    assert not facet.Material(model="disney2012").energy_conserving
    # A transmissive material evaluates below the surface.
    f = facet.eval(m, [0, 0.6, 0.8], [0, 0.6, -0.8])
    assert f[0, 0] > 0
    a, se = facet.albedo(facet.Material(baseColor=1, roughness=0.5, specTrans=1), [1.0, 0.5], 20000)
    assert np.all(np.abs(a - 1) < 0.02 + 3 * se)


def test_white_furnace_through_python():
    """The README's claim, from Python: white principled materials read 1 (within 3 s.e.)."""
    mats = [facet.Material(baseColor=1, metallic=1, roughness=0.6, anisotropic=1),
            facet.Material(baseColor=1, roughness=0.6, clearcoat=1, sheen=1),
            facet.Material(baseColor=1, metallic=1, roughness=1)]
    c = np.array([1.0, 0.5, 0.2, 0.05])
    for m in mats:
        a, se = facet.albedo(m, c, 200000)
        assert np.all(a >= 0.99 - 3 * se) and np.all(a <= 1.001 + 3 * se), (m, a, se)


def test_openpbr_material_matches_the_cli_and_reads_one_when_white():
    """model="openpbr": OpenPBR's names, the CLI's floats bit for bit, the specification's furnace."""
    gold = facet.Material(model="openpbr", base_metalness=1, base_color=[0.94, 0.78, 0.37],
                          specular_color=[0.99, 0.92, 0.7], coat_weight=0.5, fuzz_weight=0.3)
    assert gold.model == "openpbr" and gold.energy_conserving
    rng = np.random.default_rng(36)
    wo, wi = unit(rng, 64), unit(rng, 64)
    f = facet.eval(gold, wo, wi)
    params = "base_metalness,base_color_r,base_color_g,base_color_b,specular_color_r,specular_color_g,specular_color_b,coat_weight,fuzz_weight"
    lines = [params + ",wo_x,wo_y,wo_z,wi_x,wi_y,wi_z"]
    for i in range(64):
        lines.append(",".join(["1", "0.94", "0.78", "0.37", "0.99", "0.92", "0.7", "0.5", "0.3"] + fmt9(wo[i]) + fmt9(wi[i])))
    _, cli = csv_floats(run_cli(["brdf", "eval", "--model", "openpbr"], "\n".join(lines) + "\n"))
    np.testing.assert_array_equal(f, cli)
    again = facet.Material(**gold.to_json())
    np.testing.assert_array_equal(facet.eval(again, wo, wi), f)
    white = facet.Material(model="openpbr", base_color=1, coat_weight=1, coat_roughness=0.3, fuzz_weight=0.5)
    a, se = facet.albedo(white, np.array([1.0, 0.5, 0.1]), 200000)
    assert np.all(a >= 0.99 - 3 * se) and np.all(a <= 1.001 + 3 * se), (a, se)
    report = facet.verify(model="openpbr", samples=2000, pairs=200, random_materials=0, furnace_samples=0)
    assert report["model"] == "openpbr" and report["passed"] and len(report["materials"]) >= 15
    velvet = [r for r in report["materials"] if r["name"] == "velvet fuzz"][0]
    assert velvet["material"].model == "openpbr" and velvet["material"].to_json()["fuzz_weight"] == 1
    with pytest.raises(ValueError, match="coat_wieght"):
        facet.Material(model="openpbr", coat_wieght=1)
    with pytest.raises(ValueError, match="specular_ior = 0 is out of range"):
        facet.Material(model="openpbr", specular_ior=0)


# ---- verify, fit, render -----------------------------------------------------------------------

def test_verify_returns_its_table():
    # Rows selected as `--only` selects them (the whole sweep's χ² quadrature is seconds of work).
    only = ["metallic=", "roughness=", "random", "metal"]
    r = facet.verify(samples=2000, pairs=200, random_materials=2, furnace_samples=2000, model="disney2012", only=only)
    assert r["model"] == "disney2012" and r["passed"] is True
    names = [row["name"] for row in r["materials"]]
    assert "metallic=1" in names and "random#1" in names and len(names) == 8, names
    assert all(any(n.startswith(p) for p in only) for n in names + [f["name"] for f in r["furnace"]])
    row = r["materials"][names.index("metallic=1")]
    assert row["material"].metallic == 1 and row["negative"] == 0 and row["reciprocity"] < 1e-5
    assert len(r["furnace"]) > 10 and len(r["furnace"][0]["albedo"]) == len(r["furnace"][0]["cos_theta_o"])
    with pytest.raises(ValueError, match="nothing"):
        facet.verify(samples=2000, pairs=200, only=["nothing"])
    out = run_cli(["verify", "--model", "disney2012", "--samples", "2000", "--pairs", "200", "--random", "2", "--all",
                   "--furnace-samples", "2000", "--only", ",".join(only)])
    assert f"{len(names)} materials" in out.splitlines()[0]
    # The CLI's table holds the same numbers: each row's largest albedo, to its 4 printed decimals.
    import re
    cli = {m.group(1): float(m.group(2)) for m in re.finditer(r"^(\S.*?)\s+\d+\s+[\d.e+-]+\s+([\d.]+)±", out, re.M)}
    assert len(cli) == len(names)
    for row in r["materials"]:
        assert cli[row["name"]] == pytest.approx(row["albedo_max"], abs=5.1e-5), row["name"]


def test_fit_round_trip(tmp_path):
    truth = facet.Material(baseColor=(0.7, 0.4, 0.2), metallic=0, roughness=0.35, specular=0.5)
    table = facet.Measured.tabulate(truth)
    path = str(tmp_path / "truth.binary")
    table.save(path)
    fixed = {"subsurface": 0, "sheen": 0, "clearcoat": 0}
    m, residual = facet.fit(facet.Measured.load(path), fix=fixed, bins=1500, starts=6, threads=2)
    assert residual < 0.02
    assert m.roughness == pytest.approx(0.35, abs=0.03)
    assert m.baseColor == pytest.approx((0.7, 0.4, 0.2), abs=0.03)
    out = run_cli(["fit", path, "--bins", "1500", "--starts", "6", "-j", "1"] +
                  sum([["--fix", f"{k}={v}"] for k, v in fixed.items()], []))
    start = out.index("{")
    cli = json.loads(out[start:out.index("}", start) + 1])
    for k in ("roughness", "metallic", "specular", "specularTint"):
        assert m.to_json()[k] == cli[k], k
    assert m.to_json()["baseColor"] == cli["baseColor"]


SCENE = {
    "camera": {"position": [0, 0, 4], "lookAt": [0, 0, 0], "fov": 35},
    "environment": {"type": "uniform", "color": 0.5},
    "materials": {"gold": {"baseColor": [1, 0.71, 0.29], "metallic": 1, "roughness": 0.3}},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "gold"}],
}


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return data.reshape(h, w, 3)[::-1]


def test_render_matches_the_cli(tmp_path):
    img = facet.render(SCENE, spp=4, width=40, height=30, threads=2)
    assert img.shape == (30, 40, 3) and img.dtype == np.float32
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(SCENE))
    run_cli(["render", str(scene), "--spp", "4", "--width", "40", "--height", "30", "--out", str(tmp_path / "s.pfm")])
    np.testing.assert_array_equal(img, read_pfm(tmp_path / "s.pfm"))
    np.testing.assert_array_equal(facet.render(str(scene), spp=4, width=40, height=30, threads=1), img)
    # Uniform light 0.5 on gold: the sphere darker than the background (0.5). One 4-spp pixel may
    # exceed the albedo by its noise (a BRDF sample's weight is not exactly the albedo); the centre
    # block's mean may not.
    assert img[0, 0, 0] == pytest.approx(0.5) and 0.05 < img[15, 20, 0] < 0.55
    assert 0.05 < img[13:18, 18:23, 0].mean() < 0.5


HALL = os.path.join(ROOT, "..", "shared", "data", "env", "hall_1024x512.hdr")


def test_render_takes_the_clis_options_and_writes_its_files(tmp_path, capfd):
    """env_rotation, time, aov, out and shadow_caustics are `facet render`'s --env-rotation, --time, --aov, --out and
    --shadow-caustics:
    the same image as the CLI's file, the AOV layers returned, the files written."""
    small = dict(builtin="default", spp=2, width=48, height=27)
    img, layers = facet.render(**small, aov=["albedo", "depth"], out=tmp_path / "r.png")
    assert img.shape == (27, 48, 3) and set(layers) == {"albedo", "depth"}
    assert layers["albedo"].shape == (27, 48, 3) and layers["depth"].shape == (27, 48)
    assert np.isfinite(layers["depth"]).any() and layers["albedo"].max() > 0
    assert (tmp_path / "r.png").exists() and (tmp_path / "r.exr").exists()
    assert "facet.render: wrote" in capfd.readouterr().err
    np.testing.assert_array_equal(img, facet.render(**small))  # writing changes nothing
    args = ["--spp", "2", "--width", "48", "--height", "27", "--quiet"]
    if os.path.exists(HALL):
        rotated = facet.render(**small, env=HALL, env_rotation=90, out=tmp_path / "p.pfm", quiet=True)
        run_cli(["render", "--env", HALL, "--env-rotation", "90", *args, "--out", str(tmp_path / "c.pfm")])
        np.testing.assert_array_equal(rotated, read_pfm(tmp_path / "c.pfm"))
        np.testing.assert_array_equal(rotated, read_pfm(tmp_path / "p.pfm"))
        assert not np.array_equal(rotated, facet.render(**small, env=HALL))
    cornell = os.path.join(ROOT, "scenes", "cornell.json")
    lens = facet.render(cornell, spp=2, width=32, height=32, aperture_radius=0.12, focus_distance=2.9)
    run_cli(["render", cornell, "--spp", "2", "--width", "32", "--height", "32", "--aperture-radius", "0.12", "--focus-distance", "2.9",
             "--quiet", "--out", str(tmp_path / "lens.pfm")])
    np.testing.assert_array_equal(lens, read_pfm(tmp_path / "lens.pfm"))
    assert not np.array_equal(lens, facet.render(cornell, spp=2, width=32, height=32))
    # shadow_caustics is --shadow-caustics: the point light's caustic under the glass balls.
    caustics = os.path.join(ROOT, "scenes", "caustics.json")
    plain = facet.render(caustics, spp=2, width=32, height=18, shadow_caustics="off")
    run_cli(["render", caustics, "--spp", "2", "--width", "32", "--height", "18", "--shadow-caustics", "off", "--quiet",
             "--out", str(tmp_path / "plain.pfm")])
    np.testing.assert_array_equal(plain, read_pfm(tmp_path / "plain.pfm"))
    assert facet.render(caustics, spp=2, width=32, height=18).sum() > plain.sum()  # all, the default, adds the caustic
    with pytest.raises(ValueError, match="shadow_caustics = 'on' is not off, delta or all"):
        facet.render(caustics, spp=1, width=8, height=8, shadow_caustics="on")
    budget = facet.render(builtin="default", width=32, height=18, time=0.3)
    assert budget.shape == (18, 32, 3) and np.isfinite(budget).all()
    with pytest.raises(ValueError, match="time = 0 is not a positive number of seconds"):
        facet.render(**small, time=0)
    with pytest.raises(facet.InputError, match="aov: 'colour' is not albedo, normal or depth"):
        facet.render(**small, aov="colour")
    with pytest.raises(facet.InputError, match="cannot write"):
        facet.render(**small, out="/nonexistent/x.png")


def test_keyboard_interrupt_stops_every_long_call():
    """Ctrl-C (SIGINT) stops a long call within a second and raises KeyboardInterrupt: a render,
    an albedo of 10^11 samples, a verify sweep, a fit (every batch goes through the same interruptible loop as albedo's rows).
    One thread each (the suite runs beside them). The calls run at once,
    each in its own interpreter, interrupted after 1 s (each would run for minutes)."""
    calls = {
        "render": "facet.render(builtin='default', spp=100000, width=200, height=120, threads=1)",
        "albedo": "facet.albedo(facet.Material(roughness=0.5), [0.5], n=10**11, threads=1)",
        "verify": "facet.verify(samples=10**7, random_materials=200, threads=1)",
        "fit": "facet.fit(facet.Material(roughness=0.3, metallic=1), bins=100000, starts=200, threads=1)",
    }
    procs = {}
    for name, call in calls.items():
        code = ("import facet, sys, time\nimport numpy as np\n"
                "print('started', flush=True)\n"
                "t = time.time()\n"
                "try:\n"
                f"    {call}\n"
                "except KeyboardInterrupt:\n"
                "    print('interrupted after %.2f s' % (time.time() - t), flush=True)\n"
                "    sys.exit(3)\n")
        procs[name] = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for p in procs.values():
            assert p.stdout.readline().strip() == "started"
        time.sleep(1.0)
        for p in procs.values():
            p.send_signal(signal.SIGINT)
        for name, p in procs.items():
            out, err = p.communicate(timeout=60)
            assert p.returncode == 3, (name, out, err[-2000:])
            took = float(out.split("interrupted after ")[1].split(" s")[0])
            assert took < 6.0, (name, took)
    finally:  # a call that ignored the signal must not run on after the test
        for p in procs.values():
            if p.poll() is None:
                p.kill()


def test_help_is_useful():
    assert "wo, wi: (N, 3)" in facet.eval.__doc__
    assert "broadcast" in facet.eval.__doc__
    assert "KeyboardInterrupt" in facet.render.__doc__
    assert os.path.exists(os.path.join(os.path.dirname(facet.__file__), "_facet.pyi"))


# ---- BRDF Explorer .brdf files (facet.Brdf) ------------------------------------------------------

WARD = os.path.join(ROOT, "tests", "data", "brdf", "ward.brdf")


def _gl_or_skip():
    try:
        return facet.Brdf.load(WARD)
    except facet.InputError as e:
        if "OpenGL" in str(e):
            pytest.skip(str(e))
        raise


def test_brdf_file_eval_is_the_clis_glsl_bit_for_bit():
    _gl_or_skip()
    ward = facet.Brdf.load(WARD, rho_d=0.3, alpha_x=0.5)
    assert ward.params["rho_d"] == pytest.approx(0.3) and ward.params["alpha_x"] == pytest.approx(0.5)
    assert ward.isotropic is False and ward.name == "ward"
    rng = np.random.default_rng(3)
    wo, wi = unit(rng, 200), unit(rng, 200)
    f = facet.eval(ward, wo, wi)
    text = "wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n" + "".join(
        ",".join("%.9g" % x for x in np.concatenate([a, b])) + "\n" for a, b in zip(wo.astype(np.float32), wi.astype(np.float32)))
    _, cli = csv_floats(run_cli(["brdf", "eval", "--brdf", WARD, "--param", "rho_d=0.3", "--param", "alpha_x=0.5"], stdin=text))
    np.testing.assert_array_equal(f, cli)
    # At normal incidence: rho_d/pi + rho_s/(4 pi ax ay).
    f0 = facet.eval(ward, np.array([[0, 0, 1.0]]), np.array([[0, 0, 1.0]]))[0, 0]
    assert f0 == pytest.approx(0.3 / np.pi + 0.2 / (4 * np.pi * 0.5 * 0.2), rel=1e-6)


def test_fit_brdf_recovers_a_ward_lobe_and_fit_takes_any_target():
    _gl_or_skip()
    target = facet.Brdf.load(WARD, rho_d=0.3, alpha_x=0.35, alpha_y=0.35)
    fitted, rms = facet.fit_brdf(target, facet.Brdf.load(WARD), bins=600, starts=3)
    p = fitted.params
    assert rms < 1e-4
    for k, v in (("rho_d", 0.3), ("rho_s", 0.2), ("alpha_x", 0.35), ("alpha_y", 0.35)):
        assert p[k] == pytest.approx(v, abs=2e-3), k
    held, _ = facet.fit_brdf(facet.Material(roughness=0.3), facet.Brdf.load(WARD, rho_d=0.05), fix=["rho_d"], bins=300, starts=2)
    assert held.params["rho_d"] == pytest.approx(0.05)
    with pytest.raises(facet.InputError, match="nosuch"):
        facet.fit_brdf(target, facet.Brdf.load(WARD), fix=["nosuch"], bins=100, starts=1)
    # The Disney parameters fitted to a Material recover it (the target need not be measured).
    m, rms = facet.fit(facet.Material(roughness=0.4, metallic=1, baseColor=(0.9, 0.6, 0.3)), bins=600, starts=6,
                       fix={"subsurface": 0, "sheen": 0, "clearcoat": 0, "specularTint": 0, "anisotropic": 0, "specular": 0.5,
                            "sheenTint": 0.5, "clearcoatGloss": 1})
    assert rms < 1e-3 and m.to_json()["roughness"] == pytest.approx(0.4, abs=5e-3)


def test_brdf_file_sample_pdf_albedo_and_bad_input():
    _gl_or_skip()
    ward = facet.Brdf.load(WARD, alpha_x=0.3, alpha_y=0.3)
    rng = np.random.default_rng(5)
    wo = np.tile([[0.6, 0.0, 0.8]], (500, 1))
    wi, pdf, w = facet.sample(ward, wo, rng.random((500, 3)))
    ok = pdf > 0
    assert ok.mean() > 0.9
    np.testing.assert_allclose(facet.pdf(ward, wo[ok], wi[ok]), pdf[ok], rtol=1e-5)
    f = facet.eval(ward, wo[ok], wi[ok])
    np.testing.assert_allclose(w[ok], f * (wi[ok, 2:3] / pdf[ok, None]), rtol=1e-5)
    albedo, se = facet.albedo(ward, [1.0], n=100000)
    assert 0.1 < albedo[0, 0] < 1 and se[0, 0] < 0.01
    with pytest.raises(facet.InputError, match=r"\[0.01, 1\]"):
        facet.Brdf.load(WARD, alpha_x=5)
    with pytest.raises(facet.InputError, match="no parameter 'beta'"):
        facet.Brdf.load(WARD, beta=1)
    with pytest.raises(facet.InputError, match="missing.brdf"):
        facet.Brdf.load(os.path.join(ROOT, "missing.brdf"))


def test_transmission_and_the_sheen_layer_reach_material_arrays():
    # specTrans, diffTrans, ior, thin and the KHR sheen layer as fields (issue 38, item 7): a
    # transmissive row is the BSDF, bit for bit the CLI's; white clear glass keeps all the light.
    m = facet.material_array(specTrans=[1, 0, 0], diffTrans=[0, 0.7, 0], thin=[0, 1, 0], ior=[1.5, 1.5, 2.0],
                             khrSheenColor=(0.5, 0.2, 0.1), khrSheenRoughness=0.3, roughness=0.3)
    wo = np.array([[0, 0, 1]] * 3, np.float32)
    wi = np.array([[0.3, 0, -0.953939], [0.3, 0, -0.953939], [0.3, 0, 0.953939]], np.float32)
    f = facet.eval(m, wo, wi)
    assert f[0].min() > 0 and f[1].min() > 0 and f[2].min() > 0
    csv = materials_csv(m, (["wo_x", "wo_y", "wo_z"], wo), (["wi_x", "wi_y", "wi_z"], wi))
    cli = run_cli(["brdf", "eval"], stdin=csv).strip().split("\n")[1:]
    assert [",".join(fmt9(row)) for row in f] == cli
    a, se = facet.albedo(facet.material_array(specTrans=1, ior=1.5, roughness=0.5, baseColor=(1, 1, 1)),
                         np.array([[0.6, 0, 0.8]], np.float32), n=100000)
    assert abs(a[0, 0] - 1) < 4 * se[0, 0] + 1e-4
    with pytest.raises(ValueError, match=r"ior = 5 is out of range \[1, 3\]"):
        facet.eval(facet.material_array(ior=5), wo[:1], wi[:1])
    with pytest.raises(ValueError, match="need model='principled'"):
        facet.eval(facet.material_array(specTrans=1), wo[:1], wi[:1], model="disney2012")
