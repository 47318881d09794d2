"""Model.sample / pdf / sample_dirs / pdf_dirs against the C calls made through
ctypes (c_reference.py), bit for bit, with broadcasting and the error classes.
The sampler's statistics (chi-square, bias, normalisation) are tested in C
(tests/sampling)."""

import contextlib

import numpy as np
import pytest

import c_reference
from c_reference import CModel
import marschner

SETUPS = [
    {},
    {"azimuthal": "exact", "features": marschner.Feature.ALL & ~marschner.Feature.GLINTS},
    {"longitudinal": "deon", "glint_mode": "conserve",
     "features": marschner.Feature.ALL_1_3},
    {"eccentricity": 0.85},
    {"kind": "kajiya_kay"},
]


def _c_fields(fields):
    """The same fields as the C enums' integers, for the ctypes struct."""
    out = dict(fields)
    for key, enum in (("azimuthal", marschner.Azimuthal), ("longitudinal", marschner.Longitudinal),
                      ("glint_mode", marschner.GlintMode), ("kind", marschner.Kind)):
        if key in out:
            out[key] = int(enum[out[key].upper()])
    if "features" in out:
        out["features"] = int(out["features"])
    return out


@contextlib.contextmanager
def _pair(fields):
    """The package's Model and the ctypes one, made from the same fields."""
    ref = CModel(**_c_fields(fields))
    try:
        with marschner.Model(**fields) as model:
            yield model, ref
    finally:
        ref.close()


@pytest.mark.parametrize("fields", SETUPS)
def test_sample_and_pdf_equal_c(rng, fields):
    n = 64
    tr = rng.uniform(-np.pi / 2, np.pi / 2, n)
    pr = rng.uniform(-7, 7, n)
    u = rng.uniform(0, 1, (n, 4))
    with _pair(fields) as (model, ref):
        ti, pi_, pdf, w = model.sample(tr, pr, u)
        c_ti, c_pi, c_pdf, c_w = c_reference.sample_angles(ref, list(tr), list(pr), u.tolist())
        for got, want in ((ti, c_ti), (pi_, c_pi), (pdf, c_pdf), (w, c_w)):
            assert np.array_equal(got, want)
        assert np.array_equal(model.pdf(ti, pi_, tr, pr), c_pdf)
        assert np.array_equal(
            c_reference.pdf_angles(ref, list(ti), list(pi_), list(tr), list(pr)), c_pdf)
        # The weight is S' cos(theta_i) / pdf with S' = S / 2 from eval_angles.
        s = model.eval_angles(ti, pi_, tr, pr)
        np.testing.assert_allclose(w, 0.5 * s * np.cos(ti)[:, None] / pdf[:, None],
                                   rtol=1e-15, atol=0)


def _frames(rng, n):
    tangent = rng.normal(size=(n, 3))
    v = rng.normal(size=(n, 3))
    wr = rng.normal(size=(n, 3))
    return wr, tangent, v


@pytest.mark.parametrize("fields", [SETUPS[0], SETUPS[3]])
def test_dirs_equal_c(rng, fields):
    n = 48
    wr, tangent, v = _frames(rng, n)
    u = rng.uniform(0, 1, (n, 4))
    with _pair(fields) as (model, ref):
        wi, pdf, w = model.sample_dirs(wr, tangent, v, u)
        c_wi, c_pdf, c_w = c_reference.sample_dirs(ref, wr.tolist(), tangent.tolist(),
                                                   v.tolist(), u.tolist())
        assert np.array_equal(wi, c_wi) and np.array_equal(pdf, c_pdf)
        assert np.array_equal(w, c_w)
        np.testing.assert_allclose(np.linalg.norm(wi, axis=-1), 1.0, rtol=1e-14)
        back = model.pdf_dirs(wi, wr, tangent, v)
        assert np.array_equal(back, c_reference.pdf_dirs(ref, wi.tolist(), wr.tolist(),
                                                         tangent.tolist(), v.tolist()))
        # Round trip through vectors: the same density to rounding (sample.h).
        np.testing.assert_allclose(back, pdf, rtol=1e-6)


def test_broadcasting(rng):
    with marschner.Model() as model:
        u = rng.uniform(0, 1, (5, 1, 4))
        ti, pi_, pdf, w = model.sample(np.linspace(-1, 1, 3), 0.2, u)
        assert ti.shape == pi_.shape == pdf.shape == (5, 3) and w.shape == (5, 3, 3)
        # Each item as its own call, bit for bit.
        for a in range(5):
            for b in range(3):
                one = model.sample(np.linspace(-1, 1, 3)[b], 0.2, u[a, 0])
                assert one[0] == ti[a, b] and one[2] == pdf[a, b]
                assert np.array_equal(one[3], w[a, b])
        assert model.pdf(ti, pi_, np.linspace(-1, 1, 3), 0.2).shape == (5, 3)
        wi, pdf_d, w_d = model.sample_dirs([0, 1, 0], [0, 0, 1], None, u)
        assert wi.shape == (5, 1, 3) and pdf_d.shape == (5, 1) and w_d.shape == (5, 1, 3)
        assert model.pdf_dirs(wi, [0, 1, 0], [0, 0, 1]).shape == (5, 1)


def test_errors():
    with marschner.Model() as model:
        with pytest.raises(marschner.InvalidUniformError, match="marschner_sample_angles_batch"):
            model.sample(0.1, 0.2, [0.1, 0.2, 1.0, 0.3])
        with pytest.raises(marschner.InvalidUniformError):
            model.sample(0.1, 0.2, [0.1, np.nan, 0.5, 0.3])
        with pytest.raises(marschner.InvalidAngleError):
            model.sample(2.0, 0.2, [0.1, 0.2, 0.3, 0.4])
        with pytest.raises(marschner.InvalidAngleError):
            model.pdf(0.1, np.inf, 0.1, 0.2)
        with pytest.raises(ValueError, match=r"u must have shape \(..., 4\) or \(..., 3\)"):
            model.sample(0.1, 0.2, [0.1, 0.2])
        with pytest.raises(ValueError, match=r"u must have shape \(..., 4\) or \(..., 3\)"):
            model.sample_dirs([0, 1, 0], [0, 0, 1], None, [0.1, 0.2, 0.3, 0.4, 0.5])
        with pytest.raises(marschner.InvalidUniformError, match="marschner_sample_dirs3_batch"):
            model.sample_dirs([0, 1, 0], [0, 0, 1], None, [0.1, 1.0, 0.3])
        with pytest.raises(TypeError, match="u: dtype"):
            model.sample(0.1, 0.2, np.array(["a", "b", "c", "d"]))
        with pytest.raises(ValueError, match="shapes do not broadcast"):
            model.sample(np.zeros(3), 0.2, np.full((2, 4), 0.5))
        with pytest.raises(marschner.InvalidDirectionError):
            model.sample_dirs([0, 0, 0], [0, 0, 1], None, [0.1, 0.2, 0.3, 0.4])
        with pytest.raises(marschner.InvalidFrameError):
            model.pdf_dirs([1, 0, 0], [0, 1, 0], [0, 0, np.nan])
    with marschner.Model(eccentricity=0.85) as ellipse:
        with pytest.raises(marschner.InvalidFrameError):
            ellipse.sample_dirs([0, 1, 0], [0, 0, 1], None, [0.1, 0.2, 0.3, 0.4])


def test_three_uniforms_draw_the_same_density(rng):
    """u of shape (..., 3) takes marschner_sample_*3_batch: the pdf it writes is
    pdf_dirs' bit for bit; without glints the draw is the four-uniform draw's,
    bit for bit; with glints both draws' mean weights (the eye-fixed integral of
    S' cos theta_i) agree within 4 standard errors of their difference."""
    n = 200_000
    wr = rng.normal(size=(n, 3))
    tangent = np.broadcast_to([0.2, 0.3, 0.93], (n, 3))
    u4 = rng.random((n, 4))
    with marschner.Model(features=int(marschner.Feature.R | marschner.Feature.TT
                                      | marschner.Feature.TRT)) as plain:
        wi3, pdf3, w3 = plain.sample_dirs(wr[:2000], tangent[:2000], None, u4[:2000, :3])
        wi4, pdf4, w4 = plain.sample_dirs(wr[:2000], tangent[:2000], None, u4[:2000])
        assert np.array_equal(wi3, wi4) and np.array_equal(pdf3, pdf4)
    with marschner.Model(glint_scale=2.0) as model:
        wi3, pdf3, w3 = model.sample_dirs(wr[:2000], tangent[:2000], None, u4[:2000, :3])
        assert np.array_equal(model.pdf_dirs(wi3, wr[:2000], tangent[:2000]), pdf3)
        assert not np.array_equal(wi3, model.sample_dirs(wr[:2000], tangent[:2000], None,
                                                         u4[:2000])[0])
        # One eye direction, many draws: the mean weight is one number per channel.
        one = np.broadcast_to([0.6, 0.0, 0.8], (n, 3))
        _, _, w3 = model.sample_dirs(one, tangent, None, rng.random((n, 3)))
        _, _, w4 = model.sample_dirs(one, tangent, None, rng.random((n, 4)))
        diff = w3.mean(axis=0) - w4.mean(axis=0)
        se = np.sqrt(w3.var(axis=0) / n + w4.var(axis=0) / n)
        assert np.all(np.abs(diff) < 4 * se), (w3.mean(axis=0), w4.mean(axis=0), se)
