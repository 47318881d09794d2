"""marschner.mitsuba: libmarschner as a BSDF inside Mitsuba 3 (scalar_rgb and the
wavefront plugin of llvm_ad_rgb), on its curves.

The references: the plugin's value at a curve hit against S' cos(theta_i) = S/2
sqrt(1 - (wi.t)^2) from Model.eval_dirs at world directions and the tangent
known from the control points (not from Mitsuba's frame); sample() against
eval_pdf(); renders with BSDF sampling only, emitter sampling only and both
(MIS; Mitsuba's `direct` integrator), estimators of one integral that share
only eval() and sample(); the scalar plugin against the wavefront one; and the
white furnace: a single fiber lit by a constant environment of 1 renders, at
one bounce, the integral of S' cos theta_i over the sphere at its theta_r, which
a quadrature of Model.eval_angles gives independently; a dense white tuft
renders 1 where the model conserves energy at the eye (issue 20's
configuration; Mitsuba's own `hair` is the control).

scripts/run-tests.sh sets MARSCHNER_REQUIRE_MITSUBA=1, and then a missing
mitsuba (or an llvm_ad_rgb variant that does not load) fails these tests
instead of skipping them.
"""

import math
import os
import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest

import marschner
import marschner.mitsuba as plugin  # before mitsuba: it points Dr.Jit at a working LLVM
from marschner.model import Model

REQUIRED = os.environ.get("MARSCHNER_REQUIRE_MITSUBA") == "1"


def _mitsuba():
    try:
        import mitsuba
    except ImportError as e:
        if REQUIRED:
            pytest.fail(f"mitsuba could not be installed: {e} (scripts/python-venv.sh "
                        f"installs it from PyPI)", pytrace=False)
        pytest.skip(f"mitsuba is not installed here ({e}); scripts/run-tests.sh "
                    f"installs it and requires these tests")
    return mitsuba


def _variant(name):
    mitsuba = _mitsuba()
    try:
        plugin.set_variant(name)
    except Exception as e:  # noqa: BLE001  (any failure to load the variant)
        pytest.fail(f"mitsuba's {name} variant does not load: {e}", pytrace=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the note that wavefront mode was turned on
        plugin.register("marschner")
    return mitsuba


@pytest.fixture
def mi():
    return _variant("scalar_rgb")


@pytest.fixture
def mi_llvm():
    return _variant("llvm_ad_rgb")


def _write_curves(path, curves):
    """Mitsuba's curve file: a control point (x y z radius) a line, a blank line
    between curves."""
    with open(path, "w", encoding="ascii") as f:
        for points in curves:
            for x, y, z, r in points:
                f.write(f"{x:.6f} {y:.6f} {z:.6f} {r:.6f}\n")
            f.write("\n")
    return str(path)


def _hit(mi, tmp_path, kind, axis, origin, bsdf):
    """The interaction where a ray towards the origin hits one straight curve
    along `axis` (root at -axis, tip at +axis), and the scene, which owns the
    shape that si.shape points to: keep it while si is used."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    count = 4 if kind == "bsplinecurve" else 2
    points = [(*(axis * s), 0.2) for s in np.linspace(-1.5, 1.5, count)]
    path = _write_curves(tmp_path / f"{kind}.txt", [points])
    scene = mi.load_dict({"type": "scene", "fiber": {"type": kind, "filename": path,
                                                     "bsdf": bsdf}})
    direction = -np.asarray(origin, float) / np.linalg.norm(origin)
    ray = mi.Ray3f(mi.Point3f(*origin), mi.Vector3f(*direction))
    si = scene.ray_intersect(ray)
    assert si.is_valid(), f"the ray from {origin} misses the {kind}"
    return scene, si, axis, -direction


def _np(v):
    return np.array([v[0], v[1], v[2]], dtype=np.float64)


@pytest.mark.parametrize("kind, major_axis", [("bsplinecurve", None), ("linearcurve", None),
                                              ("bsplinecurve", (0.3, -0.2, 0.9))])
def test_eval_is_radiance_form_with_the_longitudinal_cosine(mi, tmp_path, kind, major_axis,
                                                            rng):
    fields = {"eta": 1.55, "sigma_a": (0.3, 0.6, 1.2), "azimuthal": "exact"}
    props = {"type": "marschner", "eta": 1.55, "sigma_a": [0.3, 0.6, 1.2],
             "azimuthal": "exact"}
    if major_axis is not None:  # an elliptical fiber, its cross section set in world space
        fields["eccentricity"] = props["eccentricity"] = 0.85
        props["major_axis"] = list(major_axis)
    params = marschner.Params(**fields)
    bsdf = mi.load_dict(props)
    # A tilted fiber hit off-centre, so that neither frame axis is along it.
    scene, si, tangent, wr = _hit(mi, tmp_path, kind, (0.8, 0.5, -0.3), (0.07, -0.05, 4.0), bsdf)
    ctx = mi.BSDFContext()
    wi = rng.normal(size=(64, 3))
    wi /= np.linalg.norm(wi, axis=1, keepdims=True)
    with Model(params) as model:
        s = model.eval_dirs(wi, wr, tangent, major_axis)
    expected = 0.5 * s * np.sqrt(1.0 - (wi @ tangent) ** 2)[:, None]
    got = np.array([_np(bsdf.eval(ctx, si, si.to_local(mi.Vector3f(*w)))) for w in wi])
    assert expected.max() > 0.05, "the directions probe no lobe"
    # float32 directions in Mitsuba: a few 1e-7 rad of angle, steep lobes amplify it.
    np.testing.assert_allclose(got, expected, rtol=2e-3, atol=2e-5 * expected.max())


@pytest.mark.parametrize("fields", [{}, {"azimuthal": "exact", "glint_mode": "conserve"},
                                    {"longitudinal": "deon"}])
def test_sample_agrees_with_eval_and_pdf(mi, tmp_path, rng, fields):
    bsdf = mi.load_dict({"type": "marschner", "eumelanin": 0.5, **fields})
    scene, si, tangent, wr = _hit(mi, tmp_path, "bsplinecurve", (0.2, 1.0, 0.1), (0.1, 0.05, 3.0),
                           bsdf)
    ctx = mi.BSDFContext()
    used = 0
    for u in rng.random((200, 3)):
        bs, weight = bsdf.sample(ctx, si, float(u[0]), mi.Point2f(float(u[1]), float(u[2])))
        weight = _np(weight)
        if bs.pdf == 0:
            assert not weight.any(), "an unusable sample carries a weight"
            continue
        used += 1
        wo = _np(bs.wo)
        assert abs(np.linalg.norm(wo) - 1) < 1e-5
        value, pdf = bsdf.eval_pdf(ctx, si, bs.wo)
        assert pdf == pytest.approx(bs.pdf, rel=1e-3)
        assert bsdf.pdf(ctx, si, bs.wo) == pytest.approx(pdf, rel=1e-6)
        np.testing.assert_allclose(weight, _np(value) / pdf, rtol=2e-3,
                                   atol=1e-6 * max(1.0, weight.max()))
    assert used > 150, f"only {used} of 200 samples were usable"


class _UnusableSampler:
    """A model whose sampler returns the given sample and otherwise the real model."""

    def __init__(self, model, wi, pdf, weight):
        self.model, self.result = model, (np.array(wi), np.float64(pdf), np.array(weight))

    def sample_dirs(self, wr, tangent, v, u):
        return self.result

    def __getattr__(self, name):
        return getattr(self.model, name)


def test_an_unusable_sample_ends_the_path_and_a_nan_one_raises(mi, tmp_path):
    bsdf = mi.load_dict({"type": "marschner"})
    scene, si, _, _ = _hit(mi, tmp_path, "bsplinecurve", (1, 0, 0), (0.0, 0.1, 3.0), bsdf)
    ctx = mi.BSDFContext()
    real = bsdf.model
    bsdf.model = _UnusableSampler(real, (0.0, 0.0, 1.0), 0.0, (0.0, 0.0, 0.0))
    bs, weight = bsdf.sample(ctx, si, 0.5, mi.Point2f(0.5, 0.5))
    assert bs.pdf == 0 and not _np(weight).any()
    bsdf.model = _UnusableSampler(real, (0.0, 0.0, 1.0), float("nan"), (1.0, 1.0, 1.0))
    with pytest.raises(ArithmeticError, match="non-finite"):
        bsdf.sample(ctx, si, 0.5, mi.Point2f(0.5, 0.5))
    bsdf.model = real


def test_properties_become_params(mi):
    bsdf = mi.load_dict({"type": "marschner", "eta": 1.6, "eumelanin": 0.4,
                         "pheomelanin": 0.1, "beta_r": 0.12, "alpha_r": -0.09,
                         "azimuthal": "exact", "longitudinal": "deon",
                         "features": "R|TT|TRT"})
    p = bsdf.params
    assert p.eta == 1.6
    assert p.sigma_a == pytest.approx(marschner.sigma_a_from_melanin(0.4, 0.1))
    assert p.beta == pytest.approx((0.12, 0.06, 0.24))
    assert p.alpha == pytest.approx((-0.09, 0.045, 0.135))
    assert p.azimuthal == marschner.Azimuthal.EXACT
    assert p.longitudinal == marschner.Longitudinal.DEON
    assert p.features == int(marschner.Feature.R | marschner.Feature.TT
                             | marschner.Feature.TRT)
    for props, message in [({"colour": 1.0}, "unknown properties"),
                           ({"sigma_a": [1, 1, 1], "eumelanin": 1.0}, "not both"),
                           ({"eccentricity": 0.9}, "major_axis"),
                           ({"features": "R|SHINE"}, "no feature"),
                           ({"eta": -1.0}, "eta")]:
        with pytest.raises(Exception, match=message):
            mi.load_dict({"type": "marschner", **props})
    # The defaults given to register() are what a scene's properties override.
    plugin.register("marschner_blond", marschner.Params(sigma_a=(0.1, 0.2, 0.4)))
    assert mi.load_dict({"type": "marschner_blond", "eta": 1.5}).params.sigma_a == \
        pytest.approx((0.1, 0.2, 0.4))


def test_the_package_imports_without_mitsuba():
    code = textwrap.dedent("""
        import sys
        sys.modules["mitsuba"] = None  # as if not installed
        import marschner.mitsuba
        try:
            marschner.mitsuba.register()
        except ImportError as e:
            assert "pip install mitsuba" in str(e), e
        else:
            raise AssertionError("register() without mitsuba did not raise")
    """)
    subprocess.run([sys.executable, "-c", code], check=True)


def _swatch_scene(mi, tmp_path, bsdf, emitter_samples, bsdf_samples, spp, seed,
                  size=(48, 32), integrator=None):
    """Ten wavy strands (bsplinecurve) under a rectangle light and a dim sky."""
    curves = []
    for k in range(10):
        y = -0.6 + 1.2 * k / 9
        curves.append([(x, y + 0.03 * math.sin(3 * x + k), 0.1 * math.cos(2 * x + k), 0.045)
                       for x in np.linspace(-1.2, 1.2, 6)])
    # Mitsuba 3.9.1's bsplinecurve indexes one segment past the end for a hit at the
    # very end of its last curve (clamped upstream since): a tiny curve far away ends
    # the file, so that no path reaches that end.
    curves.append([(50.0, 50.0 + 0.1 * k, 50.0, 1e-4) for k in range(4)])
    path = tmp_path / "strands.txt"
    if not path.exists():
        _write_curves(path, curves)
    T = mi.ScalarTransform4f
    return mi.load_dict({
        "type": "scene",
        "integrator": integrator or {"type": "direct", "emitter_samples": emitter_samples,
                                     "bsdf_samples": bsdf_samples},
        "sensor": {"type": "perspective", "fov": 40,
                   "to_world": T().look_at(origin=[0, 0, 2.2], target=[0, 0, 0], up=[0, 1, 0]),
                   # A box filter keeps each sample in its own pixel: pixels independent.
                   "film": {"type": "hdrfilm", "width": size[0], "height": size[1],
                            "rfilter": {"type": "box"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp, "seed": seed}},
        "strands": {"type": "bsplinecurve", "filename": str(path), "bsdf": bsdf},
        "light": {"type": "rectangle",
                  "to_world": T().look_at(origin=[0.6, 1.6, 1.6], target=[0, 0, 0],
                                          up=[0, 0, 1]).scale(0.7),
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [5, 5, 5]}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [0.1, 0.1, 0.1]}},
    })


SKY = 0.1


def test_bsdf_sampling_and_emitter_sampling_agree(mi, tmp_path):
    """The same pixels by two estimators with independent samples: the per-pixel
    differences are independent, so their mean over the image has the standard
    error std/sqrt(pixels), estimated from the renders themselves."""
    bsdf = {"type": "marschner", "eumelanin": 0.3, "beta_r": 0.15}
    by_emitter = np.array(mi.render(_swatch_scene(mi, tmp_path, bsdf, 16, 0, 2, 1)))
    by_bsdf = np.array(mi.render(_swatch_scene(mi, tmp_path, bsdf, 0, 16, 2, 2)))
    assert np.all(np.isfinite(by_emitter)) and np.all(np.isfinite(by_bsdf))
    hair = np.abs(by_emitter[..., 1] - SKY) > 1e-4
    assert hair.mean() > 0.5, f"the strands cover only {hair.mean():.0%} of the image"
    diff = (by_emitter - by_bsdf).reshape(-1, 3)
    se = diff.std(axis=0, ddof=1) / math.sqrt(diff.shape[0])
    mean = by_emitter.reshape(-1, 3).mean(axis=0)
    z = diff.mean(axis=0) / se
    print(f"BSDF vs emitter sampling: means {mean}, difference {diff.mean(axis=0)}, "
          f"{z} standard errors; standard error {se / mean} of the mean")
    # The test has power: a 10% bias in either estimator would be over 4 standard errors.
    assert np.all(se < 0.025 * mean), se / mean
    assert np.all(np.abs(z) < 4.0), z


def test_mitsubas_hair_bsdf_renders_the_same_scene(mi, tmp_path):
    # A sanity check of the scene beside Mitsuba's own fiber model (Chiang et al.
    # 2016); a different model, so only: it lights the strands, finitely.
    ours = np.array(mi.render(_swatch_scene(mi, tmp_path, {"type": "marschner",
                                                            "eumelanin": 0.3}, 4, 4, 1, 3)))
    theirs = np.array(mi.render(_swatch_scene(mi, tmp_path, {"type": "hair", "eumelanin": 0.3,
                                                              "pheomelanin": 0.0}, 4, 4, 1, 3)))
    for image in (ours, theirs):
        assert np.all(np.isfinite(image)) and image.min() >= 0
        hair = np.abs(image[..., 1] - SKY) > 1e-4
        assert hair.mean() > 0.5
        assert image[hair].mean() > 0.01


# -- the wavefront plugin (llvm_ad_rgb) ---------------------------------------------

def _wavefront_hits(mi, tmp_path, bsdf, axis, count=256, seed=0):
    """A wavefront of `count` rays from random points of a plane in front of one
    straight bsplinecurve along `axis`, every one aimed at the fiber; the scene
    (which owns the shape) and the interactions."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    points = [(*(axis * s), 0.2) for s in np.linspace(-3.0, 3.0, 4)]  # spans -1 to 1
    path = _write_curves(tmp_path / "fiber.txt", [points])
    scene = mi.load_dict({"type": "scene", "fiber": {"type": "bsplinecurve", "filename": path,
                                                     "bsdf": bsdf}})
    rng = np.random.default_rng(seed)
    along = rng.uniform(-0.5, 0.5, count)
    across = rng.uniform(-0.12, 0.12, count)
    side = np.cross(axis, (0.0, 0.0, 1.0))
    side /= np.linalg.norm(side)
    target = along[:, None] * axis + across[:, None] * side
    origin = target + np.array((0.1, -0.2, 4.0))
    d = target - origin
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    ray = mi.Ray3f(mi.Point3f(origin.T.astype(np.float32)), mi.Vector3f(d.T.astype(np.float32)))
    si = scene.ray_intersect(ray)
    assert np.asarray(si.is_valid()).all(), "a ray misses the fiber"
    return scene, si, axis, -d


def _rows(v):
    return np.asarray(v.numpy(), dtype=np.float64).reshape(3, -1).T


def test_wavefront_eval_is_radiance_form_and_skips_inactive_lanes(mi_llvm, tmp_path, rng):
    mi = mi_llvm
    params = marschner.Params(eta=1.55, sigma_a=(0.3, 0.6, 1.2), azimuthal=marschner.Azimuthal.EXACT)
    bsdf = mi.load_dict({"type": "marschner", "eta": 1.55, "sigma_a": [0.3, 0.6, 1.2],
                         "azimuthal": "exact"})
    scene, si, tangent, wr = _wavefront_hits(mi, tmp_path, bsdf, (0.8, 0.5, -0.3))
    n = wr.shape[0]
    wi = rng.normal(size=(n, 3))
    wi /= np.linalg.norm(wi, axis=1, keepdims=True)
    active = rng.random(n) < 0.75
    wo = si.to_local(mi.Vector3f(wi.T.astype(np.float32)))
    # Inactive lanes as Mitsuba hands them: zero directions, which the library refuses.
    wo = mi.Vector3f(_rows(wo).T.astype(np.float32) * active)
    ctx = mi.BSDFContext()
    got = _rows(bsdf.eval(ctx, si, wo, mi.Bool(active)))
    with Model(params) as model:
        s = model.eval_dirs(wi, wr, tangent)
    expected = 0.5 * s * np.sqrt(1.0 - (wi @ tangent) ** 2)[:, None]
    assert expected[active].max() > 0.05, "the directions probe no lobe"
    assert not got[~active].any(), "an inactive lane has a value"
    # float32 directions in Mitsuba: a few 1e-7 rad of angle, steep lobes amplify it.
    np.testing.assert_allclose(got[active], expected[active], rtol=3e-3,
                               atol=3e-5 * expected.max())
    value, pdf = bsdf.eval_pdf(ctx, si, wo, mi.Bool(active))
    np.testing.assert_array_equal(_rows(value), got)
    assert np.all(np.asarray(pdf)[active] > 0) and not np.asarray(pdf)[~active].any()
    np.testing.assert_array_equal(np.asarray(bsdf.pdf(ctx, si, wo, mi.Bool(active))),
                                  np.asarray(pdf))


@pytest.mark.parametrize("fields", [{}, {"azimuthal": "exact", "glint_mode": "conserve"},
                                    {"longitudinal": "deon"}])
def test_wavefront_sample_agrees_with_eval_and_pdf(mi_llvm, tmp_path, rng, fields):
    mi = mi_llvm
    bsdf = mi.load_dict({"type": "marschner", "eumelanin": 0.5, **fields})
    scene, si, _, _ = _wavefront_hits(mi, tmp_path, bsdf, (0.2, 1.0, 0.1), count=512)
    n = 512
    ctx = mi.BSDFContext()
    u = rng.random((n, 3)).astype(np.float32)
    active = np.arange(n) % 5 != 0
    bs, weight = bsdf.sample(ctx, si, mi.Float(u[:, 0]), mi.Point2f(u[:, 1:].T),
                             mi.Bool(active))
    weight, pdf, wo = _rows(weight), np.asarray(bs.pdf), _rows(bs.wo)
    assert not weight[~active].any() and not pdf[~active].any()
    used = active & (pdf > 0)
    assert used.sum() > 0.9 * active.sum(), f"only {used.sum()} of {active.sum()} samples used"
    assert np.all(np.abs(np.linalg.norm(wo[used], axis=1) - 1) < 1e-5)
    value, pdf_back = bsdf.eval_pdf(ctx, si, bs.wo, mi.Bool(used))
    value, pdf_back = _rows(value), np.asarray(pdf_back)
    np.testing.assert_allclose(pdf_back[used], pdf[used], rtol=2e-3)
    np.testing.assert_allclose(weight[used], value[used] / pdf_back[used, None], rtol=3e-3,
                               atol=1e-6 * max(1.0, weight.max()))
    types = np.asarray(bs.sampled_type)[used]
    same_side = np.sign(wo[used, 2]) == np.sign(_rows(si.wi)[used, 2])
    assert np.array_equal(types, np.where(same_side, int(mi.BSDFFlags.GlossyReflection),
                                          int(mi.BSDFFlags.GlossyTransmission)))


def _render(mi, scene, seed):
    image = np.array(mi.render(scene, seed=seed), dtype=np.float64)
    assert np.all(np.isfinite(image)) and image.min() >= 0.0
    return image


def _agree(a, b, what):
    """The per-channel z of mean(a - b) over pixels that are independent (box filter,
    independent seeds), with the standard error from the pixels themselves."""
    diff = (a - b).reshape(-1, 3)
    se = diff.std(axis=0, ddof=1) / math.sqrt(diff.shape[0])
    z = diff.mean(axis=0) / se
    mean = a.reshape(-1, 3).mean(axis=0)
    print(f"{what}: means {mean} and {b.reshape(-1, 3).mean(axis=0)}, z {z}, standard "
          f"error {se / mean} of the mean")
    # The test has power: a 10% bias in either estimator would be over 4 standard errors.
    assert np.all(se < 0.025 * mean), (what, se / mean)
    assert np.all(np.abs(z) < 3.0), (what, z)


def test_wavefront_bsdf_emitter_and_mis_sampling_agree(mi_llvm, tmp_path):
    """BSDF sampling only, emitter sampling only and MIS (Mitsuba's direct integrator)
    estimate one image; each from its own seed."""
    mi = mi_llvm
    bsdf = {"type": "marschner", "eumelanin": 0.3, "beta_r": 0.15}
    by_emitter = _render(mi, _swatch_scene(mi, tmp_path, bsdf, 16, 0, 4, 1), 11)
    by_bsdf = _render(mi, _swatch_scene(mi, tmp_path, bsdf, 0, 16, 4, 1), 12)
    by_mis = _render(mi, _swatch_scene(mi, tmp_path, bsdf, 8, 8, 4, 1), 13)
    hair = np.abs(by_emitter[..., 1] - SKY) > 1e-4
    assert hair.mean() > 0.5, f"the strands cover only {hair.mean():.0%} of the image"
    _agree(by_emitter, by_bsdf, "emitter against BSDF sampling")
    _agree(by_mis, by_emitter, "MIS against emitter sampling")
    _agree(by_mis, by_bsdf, "MIS against BSDF sampling")


def test_scalar_and_wavefront_plugins_render_the_same_image(tmp_path):
    """The same scene through the scalar plugin (one ray a call) and the wavefront
    one: per pixel, sum (a - b)^2 / sum (var a + var b) is 1 where they agree, each
    pixel's variance taken from two renders of independent seeds; and the image
    means agree within 3 standard errors."""
    bsdf = {"type": "marschner", "eumelanin": 0.3, "beta_r": 0.15,
            "azimuthal": "exact", "glint_mode": "conserve"}
    images = {}
    for variant, spp in (("scalar_rgb", 2), ("llvm_ad_rgb", 2)):
        mi = _variant(variant)
        sc = _swatch_scene(mi, tmp_path, bsdf, 2, 2, spp, 1, size=(32, 24))
        images[variant] = [_render(mi, sc, seed) for seed in (21, 22)]
    (s1, s2), (w1, w2) = images["scalar_rgb"], images["llvm_ad_rgb"]
    scalar, wavefront = 0.5 * (s1 + s2), 0.5 * (w1 + w2)
    # var of a two-render mean: (x1 - x2)^2 / 4, per pixel and channel
    var = ((s1 - s2) ** 2 + (w1 - w2) ** 2) / 4.0
    hair = var.sum(axis=-1) > 0
    ratio = ((scalar - wavefront) ** 2)[hair].sum() / var[hair].sum()
    print(f"scalar against wavefront: sum d^2 / sum sigma^2 = {ratio:.3f} over {hair.sum()} "
          f"pixels")
    assert 0.7 < ratio < 1.3, ratio
    _agree(scalar, wavefront, "scalar against wavefront plugin")


def _single_fiber_furnace(mi, tmp_path, bsdf, theta_r):
    """One straight fiber whose axis leans theta_r towards an orthographic camera,
    in a constant environment of 1, one bounce (max_depth 2): every covered pixel
    is the eye-fixed integral of S' cos theta_i at theta_r. Its mean and standard
    error over the pixels the fiber covers whole."""
    u = np.array([0.0, math.cos(theta_r), math.sin(theta_r)])
    path = _write_curves(tmp_path / "one.txt",
                         [[(*(u * s), 0.05) for s in np.linspace(-3, 3, 4)],
                          [(50.0, 50.0 + 0.1 * k, 50.0, 1e-4) for k in range(4)]])
    T = mi.ScalarTransform4f
    scene = mi.load_dict({
        "type": "scene", "integrator": {"type": "path", "max_depth": 2},
        "sensor": {"type": "orthographic",
                   "to_world": T().look_at(origin=[0, 0, 5], target=[0, 0, 0],
                                           up=[0, 1, 0]).scale([0.06, 0.06, 1]),
                   "film": {"type": "hdrfilm", "width": 32, "height": 32,
                            "rfilter": {"type": "box"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": 64}},
        "fiber": {"type": "bsplinecurve", "filename": path, "bsdf": bsdf},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [1, 1, 1]}}})
    covered = _render(mi, scene, 5)[:, 8:24, 1]  # the fiber's middle half (radius 0.05)
    return covered.mean(), covered.std(ddof=1) / math.sqrt(covered.size)


def _furnace_quadrature(params, theta_r, n=400):
    """The eye-fixed furnace, integral of S' cos theta_i d omega_i, by the midpoint rule
    in (sin theta_i, phi_i) on n x 2n cells of Model.eval_angles: an integral the
    renderer does not see (n 400 and 1200 agree within 1e-4 at 0, 30, 60 deg)."""
    with Model(params) as model:
        sin_i = (np.arange(n) + 0.5) / n * 2.0 - 1.0
        phi = (np.arange(2 * n) + 0.5) / (2 * n) * 2.0 * np.pi - np.pi
        theta_i, phi_i = np.meshgrid(np.arcsin(sin_i), phi, indexing="ij")
        s = model.eval_angles(theta_i, phi_i, theta_r, 0.3)[..., 1]
    return float((0.5 * s * np.cos(theta_i)).sum() * (2.0 / n) * (np.pi / n))


CONSERVING = {"longitudinal": "deon", "glint_mode": "conserve",
              "features": "R|TT|TRT|GLINTS|RESIDUAL"}


@pytest.mark.parametrize("theta_deg", [0.0, 30.0, 60.0])
# The conserving configuration in cubic mode here: the quadrature of the exact mode
# takes 20 s (the tuft furnace below takes both modes).
@pytest.mark.parametrize("fields", [{}, {**CONSERVING, "azimuthal": "cubic"}],
                         ids=["paper", "conserving"])
def test_single_fiber_renders_its_furnace_row(mi_llvm, tmp_path, theta_deg, fields):
    """The paper's default (white) loses energy as issue 20's furnace row says (0.93,
    0.99, 1.02 at theta_r 0, 30, 60 deg): a single fiber at one bounce renders that
    integral, found independently by quadrature of eval_angles, within 4 standard
    errors; so does the conserving configuration (1.00 at every theta_r once it
    conserves at the eye)."""
    theta_r = math.radians(theta_deg)
    rendered, se = _single_fiber_furnace(mi_llvm, tmp_path,
                                         {"type": "marschner", "sigma_a": [0, 0, 0], **fields},
                                         theta_r)
    props = mi_llvm.Properties()
    for key, value in fields.items():
        props[key] = value
    params = plugin.params_from_props(props, marschner.Params(sigma_a=(0.0, 0.0, 0.0)))
    expected = _furnace_quadrature(params, theta_r)
    print(f"theta_r {theta_deg}, {'conserving' if fields else 'paper'}: rendered {rendered:.4f} +- {se:.4f}, "
          f"quadrature {expected:.4f}")
    assert se < 0.006
    assert abs(rendered - expected) < 4 * se + 1e-3, (rendered, se, expected)


def _tuft_scene(mi, tmp_path, bsdf, size=48, spp=16):
    """A dense tuft of 400 white wavy curves filling the view of a camera, in a
    constant environment of 1, path tracing to depth 64 (Russian roulette from 5)."""
    rng = np.random.default_rng(4)
    path = tmp_path / "tuft.txt"
    if not path.exists():
        curves = []
        for k in range(400):
            x0, z0 = rng.uniform(-0.55, 0.55), rng.normal(0.0, 0.15)
            phase = rng.uniform(0, 2 * math.pi)
            curves.append([(x0 + 0.03 * math.sin(4 * y + phase), y, z0 + 0.02 * math.cos(3 * y + phase),
                            0.008) for y in np.linspace(0.9, -0.9, 7)])
        curves.append([(50.0, 50.0 + 0.1 * k, 50.0, 1e-4) for k in range(4)])
        _write_curves(path, curves)
    T = mi.ScalarTransform4f
    return mi.load_dict({
        "type": "scene", "integrator": {"type": "path", "max_depth": 64},
        "sensor": {"type": "perspective", "fov": 22,
                   "to_world": T().look_at(origin=[0, 0, 3.2], target=[0, 0, 0], up=[0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": size, "height": size,
                            "rfilter": {"type": "box"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp}},
        "strands": {"type": "bsplinecurve", "filename": str(path), "bsdf": bsdf},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [1, 1, 1]}}})


def _tuft_furnace(mi, tmp_path, bsdf):
    """The mean of the pixels that see hair and its standard error (pixels
    independent: box filter)."""
    black = _render(mi, _tuft_scene(mi, tmp_path, {"type": "diffuse", "reflectance": {
        "type": "rgb", "value": [0, 0, 0]}}, spp=4), 1)
    hair = black[..., 1] < 0.02  # covered whole by curves in every sample
    assert hair.mean() > 0.3, f"the tuft covers only {hair.mean():.0%} of the image"
    pixels = _render(mi, _tuft_scene(mi, tmp_path, bsdf), 2)[hair].mean(axis=-1)
    return pixels.mean(), pixels.std(ddof=1) / math.sqrt(pixels.size)


def test_mitsubas_hair_renders_the_white_furnace(mi_llvm, tmp_path):
    """The control: Mitsuba's own hair BSDF (energy-conserving, white) renders about 1
    in the tuft furnace, so the scene and integrator lose nothing themselves."""
    mean, se = _tuft_furnace(mi_llvm, tmp_path, {"type": "hair", "eumelanin": 0.0,
                                                 "pheomelanin": 0.0})
    print(f"Mitsuba's hair in the white furnace: {mean:.4f} +- {se:.4f}")
    assert se < 0.006 and abs(mean - 0.99) < 0.02, (mean, se)


@pytest.mark.parametrize("azimuthal", ["cubic", "exact"])
def test_conserving_configuration_renders_the_white_furnace(mi_llvm, tmp_path, azimuthal):
    """d'Eon's lobe, CONSERVE glints and the RESIDUAL lobe, white: the energy-conserving
    configuration renders 1.00 +- 0.02 on the tuft's pixels (issue 20; 1.3 renders
    about 0.75, the model conserving at the light-fixed end, not where a path tracer
    integrates)."""
    bsdf = {"type": "marschner", "sigma_a": [0, 0, 0], "longitudinal": "deon",
            "glint_mode": "conserve", "features": "R|TT|TRT|GLINTS|RESIDUAL",
            "azimuthal": azimuthal}
    mean, se = _tuft_furnace(mi_llvm, tmp_path, bsdf)
    print(f"{azimuthal}: the conserving configuration in the white furnace: {mean:.4f} +- {se:.4f}")
    assert se < 0.008
    assert abs(mean - 1.0) < 0.02, (mean, se)


def _render_raises(mi, scene, pattern):
    """mi.render(scene) raises, and the exception or one it was raised from (Dr.Jit
    wraps what a BSDF raises) matches `pattern`."""
    import re
    with pytest.raises(Exception) as info:
        mi.render(scene)
    messages, e = [], info.value
    while e is not None:
        messages.append(str(e))
        e = e.__cause__ or e.__context__
    assert any(re.search(pattern, m) for m in messages), messages


def test_adjoint_transport_is_refused(mi_llvm, tmp_path):
    mi = mi_llvm
    sc = _swatch_scene(mi, tmp_path, {"type": "marschner"}, 1, 1, 1, 1, size=(16, 12),
                       integrator={"type": "ptracer", "max_depth": 3})
    _render_raises(mi, sc, "adjoint transport .*ptracer.* is refused")


def test_symbolic_mode_is_turned_off_or_refused(mi_llvm, tmp_path):
    import drjit as dr
    mi = mi_llvm
    flags = (dr.JitFlag.SymbolicCalls, dr.JitFlag.SymbolicLoops)
    try:
        for f in flags:
            dr.set_flag(f, True)
        with pytest.warns(UserWarning, match="turned off Dr.Jit's SymbolicCalls and SymbolicLoops"):
            plugin.register("marschner")
        assert not any(dr.flag(f) for f in flags)
        # Turned on again after register(): a clear error, not a crash.
        for f in flags:
            dr.set_flag(f, True)
        sc = _swatch_scene(mi, tmp_path, {"type": "marschner"}, 1, 1, 1, 1, size=(16, 12))
        _render_raises(mi, sc, "symbolic Dr.Jit scope.*SymbolicCalls")
    finally:
        for f in flags:
            dr.set_flag(f, False)


def test_vector_variants_refuse_a_linearcurve(mi_llvm, tmp_path):
    mi = mi_llvm
    path = _write_curves(tmp_path / "lin.txt", [[(0, -1, 0, 0.2), (0, 1, 0, 0.2)]])
    scene = mi.load_dict({"type": "scene", "f": {"type": "linearcurve", "filename": path,
                                                 "bsdf": {"type": "marschner"}}})
    si = scene.ray_intersect(mi.Ray3f(mi.Point3f(0.05, 0, 3), mi.Vector3f(0, 0, -1)))
    bsdf = scene.shapes()[0].bsdf()
    with pytest.raises(ValueError, match="bsplinecurve"):
        bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(0, 0, 1))


def test_variant_and_llvm_errors_say_what_to_do(monkeypatch):
    mi = _mitsuba()

    class FakeDrJit:
        class JitBackend:
            LLVM = 1

        class detail:
            @staticmethod
            def llvm_version():
                return (15, 0, 6)

        @staticmethod
        def has_backend(backend):
            return True

    with pytest.raises(RuntimeError, match=r"libLLVM 15\.0\.6.*apt-get install libllvm19"):
        plugin._check_llvm(FakeDrJit)
    FakeDrJit.has_backend = staticmethod(lambda backend: False)
    with pytest.raises(RuntimeError, match="LLVM backend is not available.*libllvm19"):
        plugin._check_llvm(FakeDrJit)
    monkeypatch.setattr(mi, "variant", lambda: "scalar_spectral")
    with pytest.raises(RuntimeError, match="RGB variants.*scalar_spectral"):
        plugin.register()


@pytest.mark.skipif(not os.path.exists(plugin.DEBIAN_LLVM),
                    reason="Debian's libllvm19 is not installed (scripts/install-deps.sh)")
def test_the_package_points_drjit_at_debians_llvm():
    """Importing marschner.mitsuba before drjit sets DRJIT_LIBLLVM_PATH to Debian's
    libLLVM 19 where it is unset; a path the user set, or a drjit already imported
    (which has read it), is left alone."""
    def run(code, **env):
        environ = {k: v for k, v in os.environ.items() if k != "DRJIT_LIBLLVM_PATH"}
        environ.update(env)
        return subprocess.run([sys.executable, "-c", code], env=environ, check=True,
                              capture_output=True, text=True).stdout.strip()

    show = "import os; import marschner.mitsuba; print(os.environ.get('DRJIT_LIBLLVM_PATH'))"
    assert run(show) == plugin.DEBIAN_LLVM
    assert run(show, DRJIT_LIBLLVM_PATH="/opt/llvm/libLLVM.so") == "/opt/llvm/libLLVM.so"
    # As if drjit were imported already: too late to point it anywhere.
    assert run("import sys, os; sys.modules['drjit'] = object(); " + show.split("; ", 1)[1]) \
        == "None"
