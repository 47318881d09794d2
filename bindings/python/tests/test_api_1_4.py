"""The API points 1.4 settles (issue 23, item 7), each against its independent side:
sample_dirs' keywords against the positional call and the C sampler (ctypes);
Params(melanin=...) and the broadcasting sigma_a_from_melanin against d'Eon's
coefficients written out here and the C call; errors that name the field and its
unit; reprs that show the parameters; `lobes` refused unless a bool."""

import math

import numpy as np
import pytest

import c_reference
from c_reference import CModel
import marschner

# d'Eon et al. 2011's absorption per concentration, from the paper's table.
EU = np.array([0.419, 0.697, 1.37])
PHEO = np.array([0.187, 0.4, 1.05])


# -- sample_dirs: v a keyword with a default, in eval_dirs' and pdf_dirs' order --

def test_sample_dirs_keywords(rng):
    n = 16
    wr = rng.normal(size=(n, 3))
    tangent = rng.normal(size=(n, 3))
    u = rng.uniform(0, 1, (n, 4))
    ref = CModel()
    try:
        c_wi, c_pdf, c_w = c_reference.sample_dirs(ref, wr, tangent, None, u)
    finally:
        ref.close()
    with marschner.Model() as model:
        by_keyword = model.sample_dirs(wr, tangent, u=u)          # 1.3: TypeError, v missing
        positional = model.sample_dirs(wr, tangent, None, u)
        named = model.sample_dirs(wr=wr, tangent=tangent, v=None, u=u)
        for got in (by_keyword, positional, named):
            for a, b in zip(got, (c_wi, c_pdf, c_w)):
                assert np.array_equal(a, b)
        # The drawn wi's density, asked of pdf_dirs with the same argument order.
        assert np.array_equal(model.pdf_dirs(by_keyword[0], wr, tangent), by_keyword[1])
        with pytest.raises(TypeError, match="needs u"):
            model.sample_dirs(wr, tangent)
    with marschner.Model(eccentricity=0.9) as elliptical:
        v = rng.normal(size=(n, 3))
        a = elliptical.sample_dirs(wr, tangent, v, u)
        b = elliptical.sample_dirs(wr, tangent, v=v, u=u)
        assert all(np.array_equal(x, y) for x, y in zip(a, b))
        with pytest.raises(marschner.InvalidFrameError):
            elliptical.sample_dirs(wr, tangent, u=u)


# -- melanin --------------------------------------------------------------------

def test_params_take_melanin():
    # 1.3: TypeError, unknown parameter melanin.
    p = marschner.Params(melanin=(1.3, 0.2))
    assert p.sigma_a == tuple(1.3 * EU + 0.2 * PHEO)
    assert p == marschner.Params(sigma_a=marschner.sigma_a_from_melanin(1.3, 0.2))
    assert p.replace(melanin=[0.0, 1.0]).sigma_a == tuple(PHEO)
    with marschner.Model(melanin=(0.5, 0.5)) as model:
        assert model.params.sigma_a == tuple(0.5 * EU + 0.5 * PHEO)
    with pytest.raises(ValueError, match="melanin and sigma_a both given"):
        marschner.Params(melanin=(1, 0), sigma_a=(1, 1, 1))
    with pytest.raises(ValueError, match="two numbers"):
        marschner.Params(melanin=(1.0,))
    with pytest.raises(marschner.InvalidMelaninError, match="eumelanin -1.0"):
        marschner.Params(melanin=(-1.0, 0.0))


def test_sigma_a_from_melanin_broadcasts():
    # 1.3: TypeError, eumelanin takes a real number, got ndarray.
    eu = np.array([[0.0, 0.5, 1.0], [2.0, 3.0, 8.0]])
    pheo = np.array([0.0, 0.25, 1.5])
    got = marschner.sigma_a_from_melanin(eu, pheo)
    assert got.shape == (2, 3, 3) and got.dtype == np.float64
    for i in range(2):
        for j in range(3):
            want = marschner.sigma_a_from_melanin(float(eu[i, j]), float(pheo[j]))
            assert tuple(got[i, j]) == want
            assert np.allclose(got[i, j], eu[i, j] * EU + pheo[j] * PHEO, rtol=1e-15, atol=0)
    assert marschner.sigma_a_from_melanin([1.0, 2.0], 0.0).shape == (2, 3)
    assert marschner.sigma_a_from_melanin(np.float32(1.5), 0.0) == tuple(1.5 * EU)
    with pytest.raises(marschner.InvalidMelaninError, match=r"eumelanin -1.0.*item \(1,\)"):
        marschner.sigma_a_from_melanin([1.0, -1.0], 0.0)
    with pytest.raises(ValueError, match="do not broadcast"):
        marschner.sigma_a_from_melanin([1.0, 2.0], [1.0, 2.0, 3.0])
    with pytest.raises(TypeError):
        marschner.sigma_a_from_melanin(np.array(["1"]), 0.0)
    # Past the double range: +inf, an opaque channel (1.3: InvalidMelaninError).
    assert marschner.sigma_a_from_melanin(1.4e308, 0.0)[2] == math.inf


# -- errors that name the field, in its unit ---------------------------------------

@pytest.mark.parametrize("scene,words", [
    # Degrees by mistake: the field, its unit and the radians it meant.
    ({"theta_i": (-40, 40)}, ["theta_i", "takes radians", "[-pi/2, pi/2]", "(-0.6981, 0.6981)"]),
    ({"phi": (0, 180)}, ["phi", "takes radians", "[0, pi]"]),
    ({"alpha_r": (-10, 10)}, ["alpha_r", "radians", "lobe shift", "-0.1745"]),
    ({"beta_r": (5, 10)}, ["beta_r", "radians", "width"]),
    ({"eta": (1.6, 1.5)}, ["eta", "min > max"]),
    ({"sigma_a": [(0.1, 0.2), (-1.0, 1.0), (0.1, 0.2)]}, ["sigma_a[1]", "1/radius", "sigma_a"]),
    ({"eccentricity": (0.5, 1.0)}, ["eccentricity", "(1/sqrt(2), 1]"]),
    ({"glint_width": math.nan}, ["glint_width", "NaN"]),
    ({"tolerance": 0.0}, ["tolerance", "> 0"]),
    ({"floor": -1.0}, ["floor", ">= 0"]),
])
def test_plan_errors_name_the_field(scene, words):
    # 1.3: "a scene range is NaN, has min > max or lies outside the accepted values"
    # for every one of them.
    with pytest.raises(marschner.InvalidSceneError) as caught:
        marschner.Plan(**scene)
    for word in words:
        assert word in str(caught.value), str(caught.value)


@pytest.mark.parametrize("desc,words", [
    ({"theta_d_max": 80.0}, ["theta_d_min, theta_d_max", "radians", "pi/2", "1.396"]),
    ({"theta_d_min": 0.5, "theta_d_max": 0.4}, ["min < max"]),
    ({"floor": 1.5}, ["floor", "[0, 1)"]),
    ({"tolerance": -1.0}, ["tolerance", "> 0"]),
    ({"theta_d_count": 9}, ["theta_d_count", "phi_count", "give both"]),
    ({"theta_d_count": 1, "phi_count": 5}, ["theta_d_count = 1"]),
    ({"max_count": 1}, ["max_count = 1", "[2, 65537]"]),
])
def test_table_errors_name_the_field(desc, words):
    with marschner.Model() as model:
        with pytest.raises(marschner.InvalidTableError) as caught:
            marschner.Table(model, **desc)
    for word in words:
        assert word in str(caught.value), str(caught.value)


def test_table_lobe_off_in_the_model_is_named():
    with marschner.Model(features=marschner.Feature.R | marschner.Feature.TT) as model:
        with pytest.raises(marschner.InvalidTableError, match="TRT is off in the model"):
            marschner.Table(model, lobes=["R", "TRT"])


# -- lobes: a bool for eval, lobes for tables ----------------------------------------

def test_lobes_must_be_a_bool():
    # 1.3 took lobes="TRRT" as True and returned the pair.
    with marschner.Model() as model:
        for bad in ("TRRT", "R", 1, None, [0]):
            with pytest.raises(TypeError, match=r"True or False.*R, TT, TRT"):
                model.eval_angles(0.1, 0.0, -0.1, 1.0, lobes=bad)
            with pytest.raises(TypeError, match=r"True or False.*R, TT, TRT"):
                model.eval_dirs([1, 0, 0], [0, 1, 0], [0, 0, 1], lobes=bad)
        rgb, lobes = model.eval_angles(0.1, 0.0, -0.1, 1.0, lobes=np.bool_(True))
        assert lobes.shape == (3, 3)
        with marschner.Table(model, tolerance=1e-2) as table:
            with pytest.raises(TypeError, match=r"True or False.*R, TT, TRT"):
                table.eval_angles(0.1, 0.0, -0.1, 1.0, lobes="TRRT")
        with pytest.raises(ValueError, match="R, TT, TRT"):
            marschner.Table(model, lobes="TRRT")
        with pytest.raises(ValueError, match="no lobe 'TTT'; the lobes are R, TT, TRT"):
            marschner.Table(model, lobes=["R", "TTT"])
        with marschner.Table(model, lobes="TT", tolerance=1e-2) as one:
            assert one.info.lobes == (marschner.Lobe.TT,)


# -- reprs -----------------------------------------------------------------------------

def test_reprs_show_the_parameters():
    # 1.3: "<marschner.Model open eta=1.55>", "<marschner.Plan open>", "<marschner.Table open>".
    with marschner.Model(eta=1.6, sigma_a=(0.3, 0.6, 1.2), azimuthal="exact") as model:
        text = repr(model)
        assert "eta=1.6" in text and "sigma_a=(0.3, 0.6, 1.2)" in text
        assert "azimuthal=Azimuthal.EXACT" in text and "glint_scale" not in text
        with marschner.Table(model, theta_d_count=9, phi_count=33) as table:
            shown = repr(table)
            assert "R 9x33" in shown and "TRT 9x33" in shown and "eta=1.6" in shown
        assert "closed" in repr(table)
    assert "closed" in repr(model)
    with marschner.Model() as model:
        assert "default parameters" in repr(model)
    with marschner.Plan(theta_i=(-0.5, 0.5), sigma_a=(2.0, 9.0), tolerance=1e-2) as plan:
        shown = repr(plan)
        assert "theta_i=(-0.5, 0.5)" in shown and "tolerance=0.01" in shown
        assert "keeps R" in shown and "error bound" in shown
    p = marschner.Params(eta=1.7)
    assert repr(p).startswith("Params(eta=1.7, sigma_a=(0.5, 0.8, 1.4)")
    assert p.changed() == {"eta": 1.7}
