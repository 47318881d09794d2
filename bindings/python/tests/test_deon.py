"""d'Eon et al. 2011's longitudinal lobe (Params.longitudinal = DEON): the
package's S equals the C library's, bit for bit, and differs from the Gaussian's.
Reference: the batch call made through ctypes (c_reference.py)."""

import math

import numpy as np
import pytest

import marschner
from c_reference import CModel

HALF_PI = math.pi / 2
DEON = marschner.Longitudinal.DEON

FIBERS = [
    {"longitudinal": DEON},
    {"longitudinal": DEON, "azimuthal": marschner.Azimuthal.EXACT, "eccentricity": 0.85},
    {"longitudinal": DEON, "beta": (1e-6, 5e-7, 2e-6)},
    {"longitudinal": DEON, "beta": (math.pi / 2, math.pi / 4, math.pi)},
]


@pytest.mark.parametrize("fields", FIBERS)
def test_deon_eval_equals_c_batch(rng, fields):
    n = 2000
    theta_i = rng.uniform(-HALF_PI, HALF_PI, n)
    theta_r = rng.uniform(-HALF_PI, HALF_PI, n)
    phi_i = rng.uniform(-math.pi, math.pi, n)
    phi_r = rng.uniform(-math.pi, math.pi, n)
    # theta_r at +-fl(pi/2), where S has 1 / cos theta_r, and the specular cone.
    theta_r[:2] = [HALF_PI, -HALF_PI]
    theta_r[2:6] = -theta_i[2:6]
    reference = CModel(**{k: int(v) if k == "longitudinal" else v for k, v in fields.items()})
    try:
        c_rgb, c_lobes = reference.eval_angles(theta_i.tolist(), phi_i.tolist(),
                                               theta_r.tolist(), phi_r.tolist())
    finally:
        reference.close()
    with marschner.Model(**fields) as m:
        rgb, lobes = m.eval_angles(theta_i, phi_i, theta_r, phi_r, lobes=True)
    assert np.array_equal(rgb, c_rgb)
    assert np.array_equal(lobes, c_lobes)
    assert np.all(np.isfinite(rgb)) and np.all(rgb >= 0)


def test_deon_is_not_the_gaussian(rng):
    theta = rng.uniform(-1.2, 1.2, 100)
    with marschner.Model(longitudinal=DEON) as d, marschner.Model() as g:
        sd = d.eval_angles(theta, 0.0, -theta, 2.0)
        sg = g.eval_angles(theta, 0.0, -theta, 2.0)
    assert not np.array_equal(sd, sg)
