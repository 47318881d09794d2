"""Shapes broadcast; dtypes are converted exactly or refused; non-contiguous
inputs are copied, not reinterpreted; output arrays are checked.

Reference: the same model evaluated one item at a time on Python floats (each
a float64 by definition), so any reinterpretation of memory shows as a
difference."""

import math

import numpy as np
import pytest

import marschner


def one_by_one(model, theta_i, phi_i, theta_r, phi_r):
    b = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64)
                              for x in (theta_i, phi_i, theta_r, phi_r)))
    out = np.empty(b[0].shape + (3,))
    for idx in np.ndindex(b[0].shape):
        out[idx] = model.eval_angles(*(float(x[idx]) for x in b))
    return out


@pytest.mark.parametrize("shapes", [
    [(), (), (), ()],
    [(5,), (), (), ()],
    [(4, 1), (1, 6), (), (6,)],
    [(2, 3, 4), (3, 1), (1,), (2, 1, 4)],
    [(0,), (), (), ()],
    [(3, 0, 2), (2,), (), ()],
])
def test_angles_broadcast(model, rng, shapes):
    args = [rng.uniform(-1.5, 1.5, s) for s in shapes]
    expected_shape = np.broadcast_shapes(*shapes)
    rgb, lobes = model.eval_angles(*args, lobes=True)
    assert rgb.shape == expected_shape + (3,)
    assert lobes.shape == expected_shape + (3, 3)
    assert np.array_equal(rgb, one_by_one(model, *args))


def test_python_scalars_and_lists(model):
    a = model.eval_angles(0.3, [0.0, 0.1], 0.2, 1)
    b = model.eval_angles(np.array([0.3, 0.3]), np.array([0.0, 0.1]), 0.2, 1.0)
    assert np.array_equal(a, b)


def test_dirs_broadcast(model, rng):
    wi = rng.normal(size=(4, 1, 3))
    wr = rng.normal(size=(5, 3))
    tangent = np.array([0.0, 1.0, 0.0])
    rgb = model.eval_dirs(wi, wr, tangent)
    assert rgb.shape == (4, 5, 3)
    for i in range(4):
        for j in range(5):
            assert np.array_equal(rgb[i, j], model.eval_dirs(wi[i, 0], wr[j], tangent))


@pytest.mark.parametrize("bad", [(2,), (3, 2), ()])
def test_dirs_need_three_components(model, bad):
    with pytest.raises(ValueError, match=r"wr must have shape \(\.\.\., 3\)"):
        model.eval_dirs(np.ones(3), np.ones(bad), np.ones(3))


def test_shapes_that_do_not_broadcast(model):
    with pytest.raises(ValueError, match="theta_i .3,.*phi_i .4,"):
        model.eval_angles(np.zeros(3), np.zeros(4), 0.0, 0.0)
    with pytest.raises(ValueError, match="do not broadcast"):
        model.eval_dirs(np.ones((2, 3)), np.ones((5, 3)), np.ones(3))


@pytest.mark.parametrize("dtype", [np.float32, np.float16, np.int32, np.int64, np.uint8])
def test_other_real_dtypes_are_converted_exactly(model, rng, dtype):
    theta = (rng.uniform(-1.5, 1.5, 50) if np.dtype(dtype).kind == "f"
             else rng.integers(-1, 2, 50) if np.dtype(dtype).kind == "i"
             else rng.integers(0, 2, 50)).astype(dtype)
    got = model.eval_angles(theta, 0.1, 0.2, 0.3)
    # The values the narrow array holds, widened exactly, one by one.
    expected = one_by_one(model, theta.astype(np.float64), 0.1, 0.2, 0.3)
    assert np.array_equal(got, expected)


def test_float32_is_not_read_as_float64(model):
    # Two float32 values side by side form one garbage double if reinterpreted.
    theta = np.array([0.25, -0.5], dtype=np.float32)
    assert np.array_equal(model.eval_angles(theta, 0.0, 0.0, 2.0),
                          one_by_one(model, [0.25, -0.5], 0.0, 0.0, 2.0))


@pytest.mark.parametrize("value,kind", [
    (np.array([0.1 + 0j]), "complex"),
    (np.array([0.1], dtype=object), "object"),
    (np.array(["0.1"]), "<U"),
    (["0.1", "0.2"], "<U"),
    (np.array([True]), "bool"),
    (np.array([0.1], dtype=np.longdouble), "float128"),
    (np.array(["2020-01-01"], dtype="datetime64[D]"), "datetime64"),
    (np.ma.masked_array([0.1, 0.2], mask=[0, 1]), "masked"),
])
def test_unsuitable_dtypes_are_refused(model, value, kind):
    with pytest.raises(TypeError, match=f"theta_r: .*{kind}"):
        model.eval_angles(0.1, 0.0, value, 0.0)


@pytest.mark.parametrize("bad", [np.ones(3, complex), np.array(["1", "0", "0"]),
                                 np.ones(3, bool), np.ones(3, object),
                                 np.ones(3, np.longdouble)])
def test_unsuitable_dtypes_are_refused_in_dirs(model, bad):
    with pytest.raises(TypeError, match="tangent"):
        model.eval_dirs(np.ones(3), np.ones(3), bad)


def test_non_contiguous_inputs_are_copied(model, rng):
    base = rng.uniform(-1.5, 1.5, (8, 6))
    strided = base[::2, ::3]          # neither C- nor F-contiguous
    fortran = np.asfortranarray(rng.uniform(-1.5, 1.5, (4, 2)))
    reversed_ = base[:, 0][::-1]
    for x in (strided, fortran, reversed_):
        assert not x.flags.c_contiguous
        assert np.array_equal(model.eval_angles(x, 0.2, 0.1, 1.0),
                              model.eval_angles(np.array(x, order="C"), 0.2, 0.1, 1.0))
    big_endian = np.arange(5, dtype=">f8") / 10
    assert np.array_equal(model.eval_angles(big_endian, 0.0, 0.0, 1.0),
                          model.eval_angles(big_endian.astype("<f8"), 0.0, 0.0, 1.0))
    directions = rng.normal(size=(5, 6))[:, ::2]  # rows of a strided (5, 3) view
    assert np.array_equal(model.eval_dirs(directions, [0, 0, 1], [0, 1, 0]),
                          model.eval_dirs(directions.copy(), [0, 0, 1], [0, 1, 0]))


def test_out_arrays(model, rng):
    theta = rng.uniform(-1, 1, (3, 4))
    expected_rgb, expected_lobes = model.eval_angles(theta, 0.0, 0.1, 2.0, lobes=True)
    out = np.full((3, 4, 3), np.nan)
    lobes_out = np.full((3, 4, 3, 3), np.nan)
    rgb, lobes = model.eval_angles(theta, 0.0, 0.1, 2.0, lobes=True, out=out,
                                   lobes_out=lobes_out)
    assert rgb is out and lobes is lobes_out
    assert np.array_equal(out, expected_rgb) and np.array_equal(lobes_out, expected_lobes)


@pytest.mark.parametrize("out,error,message", [
    (np.empty((3, 4, 3), dtype=np.float32), TypeError, "dtype float64"),
    (np.empty((4, 3, 3)), ValueError, "shape"),
    (np.empty((3, 4, 6))[:, :, ::2], ValueError, "C-contiguous"),
    (np.empty((3, 4, 3), order="F"), ValueError, "C-contiguous"),
    ([[0.0] * 3] * 12, TypeError, "ndarray"),
])
def test_bad_out_arrays_are_refused(model, out, error, message):
    with pytest.raises(error, match=message):
        model.eval_angles(np.zeros((3, 4)), 0.0, 0.0, 0.0, out=out)


def test_read_only_out_is_refused(model):
    out = np.empty((2, 3))
    out.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        model.eval_angles(np.zeros(2), 0.0, 0.0, 0.0, out=out)


def test_out_that_is_an_input(model, rng):
    wi = rng.normal(size=(6, 3))
    expected = model.eval_dirs(wi, [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
    result = model.eval_dirs(wi, [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], out=wi)
    assert result is wi and np.array_equal(wi, expected)


def test_lobes_out_without_lobes(model):
    with pytest.raises(ValueError, match="lobes=False"):
        model.eval_angles(0.0, 0.0, 0.0, 0.0, lobes_out=np.empty((3, 3)))


def test_nothing_written_on_error(model):
    out = np.full((3, 3), 7.0)
    with pytest.raises(marschner.InvalidAngleError):
        model.eval_angles([0.0, 0.0, math.nan], 0.0, 0.0, 0.0, out=out)
    assert np.all(out == 7.0)
