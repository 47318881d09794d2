"""Params.from_json reads the parameter file of docs/fit.md (written here by
hand, in the format marschner-fit writes) and refuses anything else."""
import json
import math

import pytest

import marschner


def write(tmp_path, entries, name="fit.json"):
    path = tmp_path / name
    path.write_text(json.dumps(entries))
    return path


FILE = {
    "format": "marschner-params", "format_version": 1, "azimuthal": "cubic",
    "eta": 1.55, "sigma_a": [0.485, 0.783, 1.32], "eccentricity": 1.0,
    "alpha": [-0.0593, 0.0296, 0.0889], "beta": [0.0937, 0.0468, 0.187],
    "glint_scale": 0.5, "glint_width": 0.2618, "glint_fade": 0.3, "glint_limit": 0.5,
    "stddev_alpha_R": 0.00026, "fit_final_cost": 5.53, "fit_residuals": 11664,
}


def test_reads_the_fields(tmp_path):
    p = marschner.Params.from_json(write(tmp_path, FILE))
    assert p.sigma_a == tuple(FILE["sigma_a"])
    assert p.alpha == tuple(FILE["alpha"])
    assert math.isclose(p.glint_width, 0.2618)
    assert p.azimuthal == marschner.Azimuthal.CUBIC


def test_exact_mode(tmp_path):
    p = marschner.Params.from_json(write(tmp_path, dict(FILE, azimuthal="exact", eta=1.1)))
    assert p.azimuthal == marschner.Azimuthal.EXACT and p.eta == 1.1


@pytest.mark.parametrize("change, needle", [
    ({"format": "other"}, "marschner-params"),
    ({"format_version": 2}, "format_version"),
    ({"bogus": 1}, "bogus"),
    ({"eta": 0.5}, "fit.json"),
    ({"sigma_a": [1, 2]}, "sigma_a"),
])
def test_refuses(tmp_path, change, needle):
    with pytest.raises(ValueError, match=needle):
        marschner.Params.from_json(write(tmp_path, dict(FILE, **change)))


def test_not_json(tmp_path):
    path = tmp_path / "fit.json"
    path.write_text("{ eta: 1 }")
    with pytest.raises(ValueError, match="not JSON"):
        marschner.Params.from_json(path)
