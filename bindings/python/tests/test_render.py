"""The preview render puts the highlights where the model says.

References are geometric: strands whose tangent is known in closed form along
the image, so that theta_i, theta_r and phi are known per row without the
renderer, and the lobe positions follow from the parameters alone (M_p peaks at
theta_h = alpha_p; TT reaches no azimuth within 2 asin(1/eta) of phi = 0)."""

import math

import numpy as np
import pytest

import marschner
from marschner.pictures import render as render_module
from marschner.pictures.lobes import luminance

SIZE = 200
RADIUS = 1.5


def arc_strands(xs, half_angle=math.radians(35.0), samples=600):
    """Strands along circular arcs in the y-z plane: at parameter t the point is
    (x, -R sin t, R cos t), so the tangent is (0, -cos t, -sin t) and, seen from
    +z, theta_r = -t at image height y = -R sin t."""
    t = np.linspace(-half_angle, half_angle, samples)
    return [np.stack([np.full_like(t, x), -RADIUS * np.sin(t), RADIUS * np.cos(t)], axis=1)
            for x in xs]


def peak_row(profile):
    """Row of the profile's maximum, refined by a parabola through its neighbours."""
    k = int(np.argmax(profile))
    a, b, c = profile[k - 1], profile[k], profile[k + 1]
    return k + 0.5 * (a - c) / (a - 2 * b + c)


def row_of(y):
    """The (fractional) row of height y in a SIZE-row image of window [-1, 1]."""
    return (1.0 - y) / 2.0 * SIZE - 0.5


def peak_parameter(alpha, beta):
    """t where the front-lit lobe's radiance g(beta; theta_h - alpha) cos(theta_i)
    peaks, with theta_h = theta_i = -t: the root of (-t - alpha) / beta^2 = tan t,
    by bisection."""
    lo, hi = -1.4, 1.4
    f = lambda t: (-t - alpha) / beta ** 2 - math.tan(t)  # noqa: E731
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def test_front_lit_highlights_where_the_model_puts_them():
    with marschner.Model() as m:
        p = m.params
        image = render_module.render_strands(
            m, arc_strands(np.linspace(-0.7, 0.7, 15)), width=SIZE, height=SIZE,
            light=(0.0, 0.0, 1.0))
    # theta_d = 0 and phi = 0 on every strand, so N_p is constant along it and
    # each lobe's profile is M_p(-t) cos t.
    for lobe in (0, 2):
        profile = image.lobes[:, :, lobe, 1].sum(axis=1)
        t = peak_parameter(p.alpha[lobe], p.beta[lobe])
        expected = row_of(-RADIUS * math.sin(t))
        assert abs(peak_row(profile) - expected) < 0.75, (lobe, peak_row(profile), expected)
    # alpha_R < 0 puts R below the middle; TRT (alpha_TRT > 0) above it.
    r_row = peak_row(image.lobes[:, :, 0, 1].sum(axis=1))
    trt_row = peak_row(image.lobes[:, :, 2, 1].sum(axis=1))
    assert trt_row < SIZE / 2 < r_row
    # Front-lit, TT has no path (|phi| = 0 < 2 asin(1/eta)).
    assert np.all(image.lobes[:, :, 1, :] == 0.0)


def straight_strands(xs):
    y = np.linspace(0.8, -0.8, 50)
    return [np.stack([np.full_like(y, x), y, np.zeros_like(y)], axis=1) for x in xs]


def test_back_lit_tt_is_bright():
    strands = straight_strands(np.linspace(-0.7, 0.7, 30))
    with marschner.Model() as m:
        alpha_tt = m.params.alpha[1]
        # Tangent (0, -1, 0), eye +z: a light behind the fiber at
        # theta_i = 2 alpha_TT puts theta_h on the TT lobe's peak, at phi = pi.
        behind = (0.0, -math.sin(2 * alpha_tt), -math.cos(2 * alpha_tt))
        back = render_module.render_strands(m, strands, width=SIZE, height=SIZE,
                                            light=behind)
        front = render_module.render_strands(m, strands, width=SIZE, height=SIZE,
                                             light=(0.0, 0.0, 1.0))
    covered = back.coverage > 0
    tt = back.lobes[:, :, 1, :][covered]
    total = back.radiance[covered]
    assert luminance(tt).sum() > 0.95 * luminance(total).sum()
    # Absorption grows from red to blue (sigma_a 0.5, 0.8, 1.4): so does the loss.
    assert np.all(tt[:, 0] > tt[:, 1]) and np.all(tt[:, 1] > tt[:, 2])
    assert np.all(front.lobes[:, :, 1, :] == 0.0)
    assert luminance(back.radiance).mean() > 20 * luminance(front.radiance).mean()


def render_alone_and_together(m, near, far, light):
    kwargs = dict(width=SIZE, height=SIZE, light=light, supersample=1)
    return (render_module.render_strands(m, [near, far], **kwargs),
            render_module.render_strands(m, [near], **kwargs),
            render_module.render_strands(m, [far], **kwargs))


def test_coverage_and_depth():
    # Through the centres of column 100 and row 100 (pixels are 0.01 wide).
    c = -1.0 + 100.5 * 2.0 / SIZE
    vertical = np.array([[c, 0.9, 0.1], [c, -0.9, 0.1]])
    horizontal = np.array([[-0.9, -c, -0.1], [0.9, -c, -0.1]])
    light = (0.3, 0.5, 0.8)
    with marschner.Model() as m:
        both, v_alone, h_alone = render_alone_and_together(m, vertical, horizontal, light)
        flipped = [s * [1, 1, -1] for s in (horizontal, vertical)]
        both_flipped, _, _ = render_alone_and_together(m, *flipped, light)
    # A one-pixel-wide strand covers one pixel per row (its own column).
    assert np.array_equal(v_alone.coverage[20:180].sum(axis=1), np.ones(160))
    assert np.all(v_alone.coverage[20:180, 100] == 1.0)
    # Where they cross, the nearer strand is seen: vertical at z = +0.1 first,
    # horizontal when the depths are swapped. Their shades differ there.
    assert not np.array_equal(v_alone.radiance[100, 100], h_alone.radiance[100, 100])
    assert np.array_equal(both.radiance[100, 100], v_alone.radiance[100, 100])
    assert np.array_equal(both_flipped.radiance[100, 100], h_alone.radiance[100, 100])


def test_png_and_exr_files(tmp_path):
    from PIL import Image
    with marschner.Model() as m:
        image = render_module.render_strands(
            m, arc_strands(np.linspace(-0.5, 0.5, 9)), width=64, height=48,
            light=(0.2, 0.3, 1.0))
    png = tmp_path / "swatch.png"
    image.save_png(png)
    decoded = np.asarray(Image.open(png).convert("RGB"))
    assert decoded.shape == (48, 64, 3)
    assert np.array_equal(decoded, image.srgb8())
    assert decoded.max() > 150 and decoded[image.coverage == 0].max() == 0
    assert [p.name for p in tmp_path.iterdir()] == ["swatch.png"]
    OpenEXR = pytest.importorskip("OpenEXR", reason="the optional openexr package")
    exr = tmp_path / "swatch.exr"
    image.save_exr(exr)
    with OpenEXR.File(str(exr)) as f:
        pixels = f.channels()["RGB"].pixels
    assert np.array_equal(pixels, image.radiance.astype(np.float32))


def test_swatch_render_is_finite_and_lit(model):
    from marschner.pictures import swatch
    image = render_module.render_strands(model, swatch.hair_swatch(60, "both", seed=3),
                                         width=80, height=80)
    assert np.all(np.isfinite(image.radiance)) and np.all(image.radiance >= 0)
    assert 0.2 < (image.coverage > 0).mean() < 0.95
    assert image.radiance.max() > 0


@pytest.mark.parametrize("kwargs,message", [
    ({"width": 0}, "width"),
    ({"light": (0.0, 0.0, 0.0)}, "light"),
    ({"light": (math.nan, 0.0, 1.0)}, "light"),
    ({"window": (1.0, -1.0, -1.0, 1.0)}, "window"),
    ({"supersample": 0}, "supersample"),
])
def test_bad_render_arguments(model, kwargs, message):
    with pytest.raises(ValueError, match=message):
        render_module.render_strands(model, straight_strands([0.0]), **kwargs)


@pytest.mark.parametrize("strand,message", [
    (np.zeros((1, 3)), "N >= 2"),
    (np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]), "equal consecutive"),
    (np.array([[0.0, 0.0, 0.0], [math.inf, 0.0, 0.0]]), "non-finite"),
])
def test_bad_strands(model, strand, message):
    with pytest.raises(ValueError, match=message):
        render_module.render_strands(model, [strand])


def test_radiance_is_the_radiance_form():
    # L = E S' cos(theta_i) with S' = S / 2 (docs/tracer.md): one straight strand
    # through the centre of column 100, its S taken from eval_dirs here, by hand.
    c = -1.0 + 100.5 * 2.0 / SIZE
    strand = np.array([[c, 0.9, 0.0], [c, -0.9, 0.0]])
    light = np.array([0.3, 0.5, 0.8])
    tangent = np.array([0.0, -1.0, 0.0])
    with marschner.Model() as m:
        image = render_module.render_strands(m, [strand], width=SIZE, height=SIZE,
                                             light=light, supersample=1, irradiance=2.0)
        s = m.eval_dirs(light, [0.0, 0.0, 1.0], tangent)
    sin_i = tangent @ (light / np.linalg.norm(light))
    want = 0.5 * 2.0 * s * math.sqrt(1.0 - sin_i * sin_i)
    assert image.coverage[100, 100] == 1.0
    np.testing.assert_allclose(image.radiance[100, 100], want, rtol=1e-12)
