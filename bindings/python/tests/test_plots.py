"""The plots show the model's data where it belongs: checked on the figures'
own artists (line and image data) and on the saved files, decoded by Pillow.
References: the lobes module's arrays (tested against closed forms in
test_lobes.py) and the parameters' alpha_p."""

import math

import numpy as np
import pytest
from PIL import Image

import marschner
from marschner.pictures import lobes, plots


def test_azimuthal_figure_lines_are_the_data(model):
    fig = plots.figure("azimuthal", model, math.radians(10))
    ax = fig.axes[0]
    n_p = lobes.azimuthal(model, np.radians(ax.lines[0].get_xdata()), math.radians(10))
    by_label = {line.get_label(): line for line in ax.lines}
    assert set(by_label) == {"R", "TT (R)", "TT (G)", "TT (B)", "TRT (R)", "TRT (G)",
                             "TRT (B)"}
    # x is in degrees, so phi comes back to within rounding.
    for label, p, c in [("R", 0, 0), ("TT (B)", 1, 2), ("TRT (G)", 2, 1)]:
        np.testing.assert_allclose(by_label[label].get_ydata(), n_p[:, p, c], rtol=1e-9,
                                   atol=0)
    assert ax.get_yscale() == "log"


def test_longitudinal_figure_peaks_at_alpha(model):
    fig = plots.figure("longitudinal", model)
    p = model.params
    for k, line in enumerate(fig.axes[0].lines):
        x, y = line.get_xdata(), line.get_ydata()
        assert abs(x[np.argmax(y)] - math.degrees(p.alpha[k])) <= x[1] - x[0]
        assert y.max() == pytest.approx(1 / (p.beta[k] * math.sqrt(2 * math.pi)), rel=1e-3)


def test_bcsdf_figure_image(model):
    fig = plots.figure("bcsdf", model)
    image = fig.axes[0].images[0]
    data = np.asarray(image.get_array())
    x0, x1, y0, y1 = image.get_extent()
    assert (x0, x1) == (-180, 180) and y0 == pytest.approx(-90) and y1 == pytest.approx(90)
    rows, cols = data.shape
    theta_h = np.linspace(y0, y1, rows)
    # Column phi = 0: the R lobe's peak, at alpha_R.
    assert abs(theta_h[np.argmax(data[:, cols // 2])] - math.degrees(model.params.alpha[0])) \
        <= theta_h[1] - theta_h[0]
    # Forward scattering (|phi| = 180) is brighter than backward (phi = 0).
    assert data[:, 0].max() > data[:, cols // 2].max()


@pytest.mark.parametrize("kind", plots.KINDS)
def test_saved_plot_files(model, tmp_path, kind):
    path = tmp_path / f"{kind}.png"
    plots.save_figure(plots.figure(kind, model), path, dpi=50)
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]
    with Image.open(path) as im:
        pixels = np.asarray(im.convert("RGB")).astype(int)
    width = {"lobes": 13.5}.get(kind, 5.0)
    assert pixels.shape[1] == round(width * 50) and pixels.shape[0] == round(3.6 * 50)
    # Not blank: a white page with dark ink.
    assert (pixels.sum(axis=2) == 765).mean() > 0.3 and (pixels.sum(axis=2) < 200).any()


def test_unknown_plot(model):
    with pytest.raises(ValueError, match="unknown plot"):
        plots.figure("polar", model)


def test_elliptical_fiber_plots(tmp_path):
    phi = np.linspace(-math.pi, math.pi, 361)
    with marschner.Model(eccentricity=0.85) as m:
        # An elliptical fiber's TRT depends on phi_h through eta*(phi_h); R and TT do not.
        a = lobes.azimuthal(m, phi, 0.2, phi_h=0.0)
        b = lobes.azimuthal(m, phi, 0.2, phi_h=math.pi / 2)
        assert not np.allclose(a[:, 2], b[:, 2], rtol=1e-3, atol=0)
        np.testing.assert_allclose(a[:, :2], b[:, :2], rtol=1e-12, atol=0)
        plots.save_figure(plots.figure("lobes", m), tmp_path / "e.svg")
    assert (tmp_path / "e.svg").read_text().lstrip().startswith("<?xml")
