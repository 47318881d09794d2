"""Params.to_json writes the parameter file of marschner-fit (tools/marschner-fit/
report.cpp, write_params_json: these keys in this order, numbers with 17
significant digits) and from_json reads it back bit for bit."""

import json
import math
import os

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


def test_opaque_and_kajiya_kay_round_trip(tmp_path):
    # 1.3 refused both ("the marschner-params format holds the Marschner kind only",
    # "inf has no JSON number").
    opaque = marschner.Params(sigma_a=(math.inf, 0.5, math.inf))
    text = opaque.to_json(tmp_path / "opaque.json")
    assert '"sigma_a": [1e999, 0.5, 1e999]' in text
    assert json.loads(text)["sigma_a"] == [math.inf, 0.5, math.inf]  # JSON readers: infinity
    assert marschner.Params.from_json(tmp_path / "opaque.json") == opaque
    kk = marschner.Params(kind="kajiya_kay", kk_diffuse=(0.2, 0.1, 0.05),
                          kk_specular=(0.4, 0.35, 0.3), kk_exponent=27.5, eccentricity=0.9)
    text = kk.to_json(tmp_path / "kk.json")
    entries = json.loads(text)
    assert list(entries) == FIT_KEYS + ["kind", "kk_diffuse", "kk_specular", "kk_exponent"]
    assert entries["kind"] == "kajiya_kay" and entries["kk_exponent"] == 27.5
    assert marschner.Params.from_json(tmp_path / "kk.json") == kk


def test_written_with_the_c_tools_mode(tmp_path):
    # 1.3 wrote through mkstemp: 0600 whatever the umask.
    old = os.umask(0o022)
    try:
        marschner.Params().to_json(tmp_path / "p.json")
        os.umask(0o027)
        marschner.Params().to_json(tmp_path / "q.json")
    finally:
        os.umask(old)
    assert (tmp_path / "p.json").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "q.json").stat().st_mode & 0o777 == 0o640
    assert sorted(os.listdir(tmp_path)) == ["p.json", "q.json"]


def test_never_over_a_folder_or_half_written(tmp_path):
    (tmp_path / "d.json").mkdir()
    with pytest.raises(ValueError, match="is a directory"):
        marschner.Params().to_json(tmp_path / "d.json")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        marschner.Params().to_json(tmp_path / "missing" / "p.json")
    assert os.listdir(tmp_path) == ["d.json"]
