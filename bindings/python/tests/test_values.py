"""The package's results equal the C library's, bit for bit, for the same
inputs. Reference: the batch calls made through ctypes (c_reference.py)."""

import math

import numpy as np
import pytest

import c_reference
import marschner
from c_reference import CModel

HALF_PI = math.pi / 2


def random_angles(rng, n):
    theta_i = rng.uniform(-HALF_PI, HALF_PI, n)
    theta_r = rng.uniform(-HALF_PI, HALF_PI, n)
    phi_i = rng.uniform(-4 * math.pi, 4 * math.pi, n)
    phi_r = rng.uniform(-4 * math.pi, 4 * math.pi, n)
    # The stiff places of the model: along the fiber, phi at 0 and +-pi.
    theta_i[:4] = [HALF_PI, -HALF_PI, 0.0, HALF_PI]
    theta_r[:4] = [HALF_PI, HALF_PI, 0.0, -HALF_PI]
    phi_i[4:8] = 0.0
    phi_r[4:8] = [0.0, math.pi, -math.pi, 1e-300]
    return theta_i, phi_i, theta_r, phi_r


FIBERS = [
    {},
    {"eta": 1.6, "sigma_a": (0.2, 0.4, 3.0), "eccentricity": 0.85},
    {"eta": 3.0, "sigma_a": (0.0, float("inf"), 1.0), "glint_scale": 4.0},
    {"azimuthal": marschner.Azimuthal.EXACT},
    {"azimuthal": marschner.Azimuthal.EXACT, "eta": 1.05, "eccentricity": 0.8},
    {"kind": marschner.Kind.KAJIYA_KAY, "kk_exponent": 12.0},
]


@pytest.mark.parametrize("fields", FIBERS)
def test_eval_angles_equals_c_batch(rng, fields):
    theta_i, phi_i, theta_r, phi_r = random_angles(rng, 2000)
    reference = CModel(**fields)
    try:
        c_rgb, c_lobes = reference.eval_angles(theta_i.tolist(), phi_i.tolist(),
                                               theta_r.tolist(), phi_r.tolist())
    finally:
        reference.close()
    with marschner.Model(**fields) as m:
        rgb, lobes = m.eval_angles(theta_i, phi_i, theta_r, phi_r, lobes=True)
        rgb_only = m.eval_angles(theta_i, phi_i, theta_r, phi_r)
    assert rgb.shape == (2000, 3) and lobes.shape == (2000, 3, 3)
    assert np.array_equal(rgb, c_rgb)
    assert np.array_equal(lobes, c_lobes)
    assert np.array_equal(rgb_only, c_rgb)
    assert np.all(np.isfinite(rgb)) and np.all(rgb >= 0)


@pytest.mark.parametrize("fields", FIBERS)
def test_eval_dirs_equals_c_batch(rng, fields):
    n = 1500
    wi, wr, tangent, v = (rng.normal(size=(n, 3)) for _ in range(4))
    wi[:3] *= 1e-200  # tiny and huge vectors must not under- or overflow
    wr[3:6] *= 1e200
    reference = CModel(**fields)
    try:
        c_rgb, c_lobes = reference.eval_dirs(wi.tolist(), wr.tolist(), tangent.tolist(),
                                             v.tolist())
        if fields.get("eccentricity", 1.0) == 1.0:
            c_rgb0, _ = reference.eval_dirs(wi.tolist(), wr.tolist(), tangent.tolist())
    finally:
        reference.close()
    with marschner.Model(**fields) as m:
        rgb, lobes = m.eval_dirs(wi, wr, tangent, v, lobes=True)
        if fields.get("eccentricity", 1.0) == 1.0:
            assert np.array_equal(m.eval_dirs(wi, wr, tangent), c_rgb0)
    assert np.array_equal(rgb, c_rgb)
    assert np.array_equal(lobes, c_lobes)


def test_defaults_equal_a_1_0_sized_c_struct(rng):
    # The library gives a 1.0-sized struct's missing fields their defaults; the
    # package passes the whole struct. Same model, same numbers.
    theta_i, phi_i, theta_r, phi_r = random_angles(rng, 300)
    reference = CModel(layout=c_reference.Params10)
    try:
        c_rgb, _ = reference.eval_angles(theta_i.tolist(), phi_i.tolist(), theta_r.tolist(),
                                         phi_r.tolist())
    finally:
        reference.close()
    with marschner.Model() as m:
        assert np.array_equal(m.eval_angles(theta_i, phi_i, theta_r, phi_r), c_rgb)


def test_lobes_add_up_to_rgb(model, rng):
    theta_i, phi_i, theta_r, phi_r = random_angles(rng, 500)
    rgb, lobes = model.eval_angles(theta_i, phi_i, theta_r, phi_r, lobes=True)
    np.testing.assert_allclose(lobes.sum(axis=-2), rgb, rtol=1e-15, atol=0)


def test_known_single_value(model):
    # marschner-eval's default case, printed by the C tool to 9 digits:
    # S = (0.012656124, 0.0103691045, 0.00934852241) 1/sr.
    rgb = model.eval_angles(math.radians(20), 0.0, math.radians(-10), math.radians(30))
    np.testing.assert_allclose(rgb, [0.012656124, 0.0103691045, 0.00934852241], rtol=1e-8)
