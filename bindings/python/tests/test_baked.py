"""The Python reference sampler of baked tables: files written by marschner-bake
(next to the loaded library in its meson build directory) give S within the
bounds of docs/tables-baked.md of the full model, evaluated by the library
through this package. Skipped without the tool or the openexr package (3.3+)."""

import math
import pathlib
import subprocess

import numpy as np
import pytest

import marschner
from marschner.baked import eval_baked, load_baked
import c_reference

OpenEXR = pytest.importorskip("OpenEXR")
if not hasattr(OpenEXR, "File"):
    pytest.skip("openexr 3.3 or later is needed", allow_module_level=True)

TOOL = pathlib.Path(c_reference.loaded_library_path()).parent.parent / "tools/marschner-bake/marschner-bake"
TOL, FLOOR = 1e-2, 1e-2


def gaussian(beta, x):
    return np.exp(-x * x / (2 * beta * beta)) / (beta * math.sqrt(2 * math.pi))


@pytest.fixture(scope="module")
def baked(tmp_path_factory):
    if not TOOL.exists():
        pytest.skip(f"{TOOL} is not built")
    prefix = tmp_path_factory.mktemp("bake") / "fiber"
    subprocess.run([str(TOOL), "--theta-d", "0..80", "--tolerance", str(TOL), "--floor", str(FLOOR),
                    "-o", str(prefix)], check=True, capture_output=True)
    return load_baked(str(prefix))


def test_sampler_matches_the_full_model(baked):
    rng = np.random.default_rng(20261214)
    n = 20000
    th, td = rng.uniform(-0.7, 0.7, n), rng.uniform(-1.39, 1.39, n)
    ti, tr = th - td, th + td
    out = (np.abs(ti) > math.pi / 2) | (np.abs(tr) > math.pi / 2)
    ti[out], tr[out] = -td[out], td[out]
    pi_, pr = rng.uniform(-math.pi, math.pi, n), rng.uniform(-3 * math.pi, 3 * math.pi, n)
    s, lobes = eval_baked(baked, ti, pi_, tr, pr)
    params = marschner.Params()
    with marschner.Model(params) as model:
        full_s, full_lobes = model.eval_angles(ti, pi_, tr, pr, lobes=True)
    assert np.allclose(s, lobes.sum(axis=-2))
    th, td = 0.5 * (ti + tr), 0.5 * (tr - ti)
    c2 = np.cos(td) ** 2
    phi = np.abs(np.remainder(pr - pi_ + math.pi, 2 * math.pi) - math.pi)
    p = params
    worst = 0.0
    for lobe, key in enumerate(("N_R", "N_TT", "N_TRT")):
        beta, alpha = p.beta[lobe], p.alpha[lobe]
        m, m0 = gaussian(beta, th - alpha), gaussian(beta, 0.0)
        n_tab = baked[key].sample(phi, np.abs(td))
        n_max = baked[key].texels.max()
        keep = m > 1e-300
        n_full = np.where(keep[:, None], full_lobes[:, lobe, :] * c2[:, None] / np.where(keep, m, 1)[:, None], 0)
        bound = (1.05 * TOL * np.maximum(m, FLOOR * m0)[:, None] * n_tab
                 + 2 * TOL * m[:, None] * np.maximum(n_full, FLOOR * n_max)) / c2[:, None] + 1e-300
        ratio = np.abs(lobes[:, lobe, :] - full_lobes[:, lobe, :]) / bound
        worst = max(worst, float(ratio[keep].max()))
    assert worst <= 1.0, worst


def test_missing_files_are_named(tmp_path):
    with pytest.raises(Exception, match="nothing-M.exr"):
        load_baked(str(tmp_path / "nothing"))
