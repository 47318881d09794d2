"""Params.to_json writes the parameter file of marschner-fit (tools/marschner-fit/
report.cpp, write_params_json: these keys in this order, numbers with 17
significant digits) and from_json reads it back bit for bit."""

import json
import math

import numpy as np
import pytest

import marschner

# The keys write_params_json writes before the fit's stddev_* and fit_* record.
FIT_KEYS = ["format", "format_version", "azimuthal", "eta", "sigma_a", "eccentricity",
            "alpha", "beta", "glint_scale", "glint_width", "glint_fade", "glint_limit",
            "longitudinal", "glint_mode", "features"]


def random_params(rng):
    return marschner.Params(
        eta=rng.uniform(1.3, 2.0), sigma_a=tuple(rng.uniform(0, 3, 3)),
        eccentricity=rng.uniform(0.8, 1.0), alpha=tuple(rng.uniform(-0.1, 0.1, 3)),
        beta=tuple(rng.uniform(0.05, 0.3, 3)), glint_scale=rng.uniform(0, 2),
        glint_width=rng.uniform(0.1, 0.5), glint_fade=rng.uniform(0.1, 0.5),
        glint_limit=rng.uniform(0.1, 1.0), longitudinal="deon", glint_mode="conserve",
        features=int(marschner.Feature.ALL_1_3))


def test_keys_and_format():
    text = marschner.Params().to_json()
    entries = json.loads(text)
    assert list(entries) == FIT_KEYS
    assert entries["format"] == "marschner-params" and entries["format_version"] == 1
    assert entries["longitudinal"] == "gaussian" and entries["glint_mode"] == "scale"
    assert '  "glint_width": 0.26179938779914941,\n' in text  # %.17g, as C++ precision 17
    assert text.startswith('{\n  "format": "marschner-params",\n') and text.endswith("\n}\n")


def test_round_trip_is_bit_exact(tmp_path, rng):
    for k in range(20):
        params = random_params(rng)
        if k % 2:
            params = params.replace(azimuthal="exact", longitudinal="gaussian",
                                    glint_mode="scale", features=int(marschner.Feature.ALL))
        path = tmp_path / f"p{k}.json"
        assert params.to_json(path) == path.read_text()
        again = marschner.Params.from_json(path)
        mine, theirs = params.to_dict(), again.to_dict()
        for name in FIT_KEYS[2:]:
            a, b = np.asarray(mine[name], dtype=float), np.asarray(theirs[name], dtype=float)
            assert np.array_equal(a.view(np.int64), b.view(np.int64)), name


def test_a_fit_file_reads_and_rewrites_to_its_own_prefix(tmp_path):
    # A file as marschner-fit writes it: the model's fields, then the fit's record.
    fit = marschner.Params(eta=1.5831).to_json().rstrip("\n}") + \
        ',\n  "stddev_eta": 0.0012,\n  "fit_final_cost": 5.5,\n  "fit_residuals": 100\n}\n'
    (tmp_path / "fit.json").write_text(fit)
    params = marschner.Params.from_json(tmp_path / "fit.json")
    assert fit.startswith(params.to_json().rstrip("\n}"))


def test_refusals():
    with pytest.raises(ValueError, match="Marschner kind"):
        marschner.Params(kind="kajiya_kay").to_json()
    with pytest.raises(ValueError, match="JSON"):
        marschner.Params(sigma_a=(math.inf, 1, 1)).to_json()
