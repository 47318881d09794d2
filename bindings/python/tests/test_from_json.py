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
    ({"format_version": 3}, "format_version"),
    ({"bogus": 1}, "bogus"),
    ({"eta": 0.5}, "fit.json"),
    ({"sigma_a": [1, 2]}, "sigma_a"),
])
def test_refuses(tmp_path, change, needle):
    with pytest.raises(ValueError, match=needle):
        marschner.Params.from_json(write(tmp_path, dict(FILE, **change)))


def test_format_2_record(tmp_path):
    """Version 2 (1.4): the fit's record holds the jackknife sigma, null for a
    parameter the data do not determine, Ceres' sigma under its own name and the
    undetermined names; the model's fields read as in version 1."""
    entries = dict(FILE, format_version=2, stddev_sigma_a_R=0.0064, stddev_sigma_a_G=None,
                   fit_stddev_method="jackknife", fit_undetermined=["sigma_a_G"],
                   fit_covariance_stddev_sigma_a_R=0.0013, fit_covariance_stddev_sigma_a_G=None,
                   fit_jackknife_groups=20)
    p = marschner.Params.from_json(write(tmp_path, entries))
    assert p.sigma_a == tuple(FILE["sigma_a"]) and p.alpha == tuple(FILE["alpha"])


def test_not_json(tmp_path):
    path = tmp_path / "fit.json"
    path.write_text("{ eta: 1 }")
    with pytest.raises(ValueError, match="not JSON"):
        marschner.Params.from_json(path)


def test_1_3_fields(tmp_path):
    p = marschner.Params.from_json(write(tmp_path, dict(
        FILE, longitudinal="deon", glint_mode="conserve",
        features=int(marschner.Params().features) | 32)))
    assert p.longitudinal == marschner.Longitudinal.DEON
    assert p.glint_mode == marschner.GlintMode.CONSERVE
    assert p.features == 63


def test_melanin(tmp_path):
    entries = {k: v for k, v in FILE.items() if k != "sigma_a"}
    p = marschner.Params.from_json(write(tmp_path, dict(entries, melanin=[1.3, 0.2])))
    # d'Eon et al. 2011's coefficients, written out here.
    assert p.sigma_a == (1.3 * 0.419 + 0.2 * 0.187, 1.3 * 0.697 + 0.2 * 0.4,
                         1.3 * 1.37 + 0.2 * 1.05)
    with pytest.raises(ValueError, match="both given"):
        marschner.Params.from_json(write(tmp_path, dict(FILE, melanin=[1.0, 0.0])))
    with pytest.raises(ValueError, match="melanin"):
        marschner.Params.from_json(write(tmp_path, dict(entries, melanin=[-1.0, 0.0])))
    with pytest.raises(ValueError, match="melanin"):
        marschner.Params.from_json(write(tmp_path, dict(entries, melanin=[1.0])))


def test_sigma_a_from_melanin():
    assert marschner.sigma_a_from_melanin(0.0, 0.0) == (0.0, 0.0, 0.0)
    assert marschner.sigma_a_from_melanin(2.0, 0.0) == (2 * 0.419, 2 * 0.697, 2 * 1.37)
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(marschner.InvalidMelaninError, match="melanin"):
            marschner.sigma_a_from_melanin(bad, 0.0)
        with pytest.raises(ValueError):
            marschner.sigma_a_from_melanin(0.0, bad)
    with pytest.raises(TypeError):
        marschner.sigma_a_from_melanin("1", 0.0)


def test_duplicate_keys_and_directories(tmp_path):
    path = tmp_path / "dup.json"
    path.write_text('{"format": "marschner-params", "format_version": 1, "eta": 1.5, "eta": 1.6}')
    with pytest.raises(ValueError, match="'eta' given twice"):
        marschner.Params.from_json(path)
    with pytest.raises(ValueError, match="directory"):
        marschner.Params.from_json(tmp_path)
