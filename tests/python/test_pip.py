"""`pip install .` — the in-tree PEP 517 backend (python/build_backend/facet_build.py) builds a
wheel that installs a working module. FACET_BUILD_DIR points the backend at the build CTest runs
in, so that the test packages it instead of compiling facet a second time."""

import os
import subprocess
import sys
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_pip_wheel_installs_a_working_module(tmp_path):
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-index", "--no-build-isolation",
                        "-w", str(tmp_path), ROOT], env=env, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    wheels = [f for f in os.listdir(tmp_path) if f.endswith(".whl")]
    assert len(wheels) == 1 and wheels[0].startswith("facet-"), wheels
    site = tmp_path / "site"
    with zipfile.ZipFile(tmp_path / wheels[0]) as z:
        names = z.namelist()
        assert "facet/__init__.py" in names and "facet/_facet.pyi" in names
        assert any(n.startswith("facet/_facet.") and n.endswith(".so") for n in names)
        assert any(n.endswith(".dist-info/RECORD") for n in names)
        z.extractall(site)
    code = ("import facet, numpy as np\n"
            "assert facet.__file__.startswith(%r), facet.__file__\n"
            "f = facet.eval(facet.Material(roughness=0.3), [0, 0.6, 0.8], [0, -0.6, 0.8])\n"
            "assert f.shape == (1, 3) and f[0, 0] > 0\n"
            "print('ok')\n") % str(site)
    r = subprocess.run([sys.executable, "-c", code], env=dict(env, PYTHONPATH=str(site)), capture_output=True, text=True,
                       cwd=str(tmp_path))
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr
