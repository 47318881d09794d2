"""marschner.mitsuba: libmarschner as a BSDF inside Mitsuba 3 (scalar_rgb), on its curves.

The references: the plugin's value at a curve hit against S' cos(theta_i) = S/2
sqrt(1 - (wi.t)^2) from Model.eval_dirs at world directions and the tangent
known from the control points (not from Mitsuba's frame); sample() against
eval_pdf(); and a render with BSDF sampling only against one with emitter
sampling only (Mitsuba's `direct` integrator), two estimators of one integral
that share only eval() and sample().

scripts/run-tests.sh sets MARSCHNER_REQUIRE_MITSUBA=1, and then a missing
mitsuba fails these tests instead of skipping them.
"""

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import marschner
from marschner.model import Model

REQUIRED = os.environ.get("MARSCHNER_REQUIRE_MITSUBA") == "1"

@pytest.fixture(scope="module")
def mi():
    try:
        import mitsuba
    except ImportError as e:
        if REQUIRED:
            pytest.fail(f"mitsuba could not be installed: {e} (scripts/python-venv.sh "
                        f"installs it from PyPI)", pytrace=False)
        pytest.skip(f"mitsuba is not installed here ({e}); scripts/run-tests.sh "
                    f"installs it and requires these tests")
    try:
        mitsuba.set_variant("scalar_rgb")
    except Exception as e:  # noqa: BLE001  (any failure to load the variant)
        pytest.fail(f"mitsuba's scalar_rgb variant does not load: {e}", pytrace=False)
    import marschner.mitsuba as plugin
    plugin.register("marschner")
    return mitsuba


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
    plugin = sys.modules["marschner.mitsuba"]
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


def _swatch_scene(mi, tmp_path, bsdf, emitter_samples, bsdf_samples, spp, seed):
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
        "integrator": {"type": "direct", "emitter_samples": emitter_samples,
                       "bsdf_samples": bsdf_samples},
        "sensor": {"type": "perspective", "fov": 40,
                   "to_world": T().look_at(origin=[0, 0, 2.2], target=[0, 0, 0], up=[0, 1, 0]),
                   # A box filter keeps each sample in its own pixel: pixels independent.
                   "film": {"type": "hdrfilm", "width": 48, "height": 32,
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
