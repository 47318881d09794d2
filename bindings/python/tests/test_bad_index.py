"""A refused batch names its first bad item: the exception's `index` and message
give the item that the library's checker (marschner_check_*_batch) found, which is
the first item whose own one-item call fails (each item evaluated on its own here,
the independent reference), in C order over the broadcast shape."""

import math

import numpy as np
import pytest

import marschner
from marschner import errors


def first_bad(shape, call_one):
    """The index of the first item whose single call raises, and its class."""
    for index in np.ndindex(*shape):
        try:
            call_one(index)
        except marschner.MarschnerError as error:
            return index, type(error)
    return None, None


@pytest.mark.parametrize("where", [(0, 0), (0, 4), (2, 3), (3, 6)])
@pytest.mark.parametrize("bad", ["nan_theta_i", "inf_phi_r", "theta_r_range"])
def test_angles_index(where, bad):
    rng = np.random.default_rng(3)
    shape = (4, 7)
    ti = rng.uniform(-1.5, 1.5, shape)
    tr = rng.uniform(-1.5, 1.5, shape)
    pi_ = rng.uniform(-3, 3, shape)
    pr = rng.uniform(-3, 3, shape)
    arrays = {"nan_theta_i": (ti, math.nan), "inf_phi_r": (pr, math.inf),
              "theta_r_range": (tr, 1.7)}
    target, value = arrays[bad]
    target[where] = value
    later = (3, 6) if where != (3, 6) else (0, 0)
    ti[later] = -2.0  # another bad item; reported only if it comes first
    with marschner.Model() as model:
        want, want_class = first_bad(shape, lambda k: model.eval_angles(ti[k], pi_[k], tr[k], pr[k]))
        with pytest.raises(errors.InvalidAngleError) as caught:
            model.eval_angles(ti, pi_, tr, pr)
    assert want_class is errors.InvalidAngleError
    assert caught.value.index == want == min(where, later)
    assert f"item {want}" in str(caught.value)


@pytest.mark.parametrize("k", [0, 1, 63, 64, 65, 150, 199])
def test_dirs_index(k):
    rng = np.random.default_rng(k)
    n = 200
    wi = rng.normal(size=(n, 3))
    wr = rng.normal(size=(n, 3))
    tangent = rng.normal(size=(n, 3))
    v = np.cross(tangent, rng.normal(size=(n, 3)))
    kinds = [("wi", wi, [0.0, 0.0, 0.0]), ("wr", wr, [math.nan, 1, 0]),
             ("tangent", tangent, [math.inf, 0, 0]), ("v", v, 2.0 * tangent[k])]
    name, target, value = kinds[k % 4]
    target[k] = value
    with marschner.Model(eccentricity=0.9) as model:
        want, want_class = first_bad(
            (n,), lambda i: model.eval_dirs(wi[i], wr[i], tangent[i], v[i]))
        with pytest.raises(marschner.MarschnerInputError) as caught:
            model.eval_dirs(wi, wr, tangent, v)
    assert want == (k,), name
    assert type(caught.value) is want_class
    assert caught.value.index == want


def test_no_item_at_fault():
    """An error of the arguments as a whole names no item."""
    with marschner.Model(eccentricity=0.9) as model:
        with pytest.raises(errors.InvalidFrameError) as caught:
            model.eval_dirs(np.ones((5, 3)), np.ones((5, 3)), np.eye(3)[[0, 1, 2, 0, 1]])
    assert caught.value.index is None


def test_table_index():
    with marschner.Model() as model, marschner.Table(
            model, tolerance=1e-2, theta_d_min=0.2, theta_d_max=0.9) as table:
        td = np.full(50, 0.5)
        ti, tr = -td, td.copy()
        ti[17], tr[17] = 0.0, 0.1     # |theta_d| 0.05: outside
        ti[30] = math.nan             # a bad angle, later
        phi = np.zeros(50)
        want, want_class = first_bad((50,), lambda i: table.eval_angles(ti[i], phi[i], tr[i], phi[i]))
        with pytest.raises(errors.OutsideTableError) as caught:
            table.eval_angles(ti, phi, tr, phi)
    assert want == (17,) and want_class is errors.OutsideTableError
    assert caught.value.index == want
