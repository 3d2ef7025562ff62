"""Executes docs/notebooks/tour.ipynb with nbconvert (Debian's jupyter-nbconvert and ipykernel, the
kernel /usr/bin/python3) so that the notebook cannot rot: every cell must run, and every figure it
saves must be written. PYTHONPATH (set by CTest) reaches the kernel, which inherits it."""

import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_tour_notebook_runs(tmp_path):
    figures = tmp_path / "figures"
    figures.mkdir()
    env = dict(os.environ, FACET_FIGURES=str(figures), MPLBACKEND="agg")
    nb = os.path.join(ROOT, "docs", "notebooks", "tour.ipynb")
    r = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=300", "--ExecutePreprocessor.kernel_name=python3",
                        "--output-dir", str(tmp_path), nb], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.load(open(tmp_path / "tour.ipynb"))
    errors = [o for c in out["cells"] if c["cell_type"] == "code" for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
    saved = sorted(os.listdir(figures))
    assert saved == ["python-albedo.png", "python-polar.png", "python-render.png", "python-terms.png"], saved
    # The normalisation cell prints five integrals, each 1 to 1e-3.
    text = "".join("".join(o.get("text", "")) for c in out["cells"] if c["cell_type"] == "code" for o in c.get("outputs", []))
    values = [float(line.rsplit("= ", 1)[1]) for line in text.splitlines() if "integral =" in line]
    assert len(values) == 5 and all(abs(v - 1) < 1e-3 for v in values), values
