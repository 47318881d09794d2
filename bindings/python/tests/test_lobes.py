"""N_p and M_p as the pictures module extracts them through the public API.

References: N_R in closed form (the exact 3D Fresnel factor at the true
incidence angle, over |2 dphi/dh| = 4 / cos(gamma_i); docs/model.md, "Fresnel"
and "Exit angles and their roots") and the normalised Gaussian M_p with the
parameters' alpha_p and beta_p."""

import math

import numpy as np
import pytest

import marschner
from marschner.pictures import lobes

DEG = math.pi / 180


def fresnel_unpolarised(eta, cos_chi):
    """Exact dielectric Fresnel reflectance for unpolarised light."""
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_chi ** 2)) / eta
    cos_t = np.sqrt(1.0 - sin_t ** 2)
    rs = (cos_chi - eta * cos_t) / (cos_chi + eta * cos_t)
    rp = (eta * cos_chi - cos_t) / (eta * cos_chi + cos_t)
    return 0.5 * (rs ** 2 + rp ** 2)


@pytest.mark.parametrize("theta_d_deg", [0.0, 30.0, 60.0])
@pytest.mark.parametrize("eta", [1.55, 2.2])
def test_azimuthal_r_closed_form(theta_d_deg, eta):
    theta_d = math.radians(theta_d_deg)
    phi = np.linspace(-math.pi, math.pi, 2001)[1:-1]
    with marschner.Model(eta=eta) as m:
        n_p = lobes.azimuthal(m, phi, theta_d)
    gamma = np.abs(phi) / 2  # phi(0, h) = -2 gamma_i
    expected = fresnel_unpolarised(eta, math.cos(theta_d) * np.cos(gamma)) * np.cos(gamma) / 4
    assert n_p.shape == phi.shape + (3, 3)
    for c in range(3):
        np.testing.assert_allclose(n_p[:, 0, c], expected, rtol=1e-11)


def test_azimuthal_tt_is_zero_where_no_path_exits():
    # TT exits at phi = 2 gamma_t - 2 gamma_i + pi; at theta_d = 0 and eta = 1.55
    # its edge is |phi| = 2 asin(1 / 1.55) (h = +-1): nothing reaches inside it.
    edge = 2 * math.asin(1 / 1.55)
    phi = np.linspace(-edge + 1e-3, edge - 1e-3, 101)
    with marschner.Model() as m:
        n_p = lobes.azimuthal(m, phi, 0.0)
        outside = lobes.azimuthal(m, np.array([math.pi]), 0.0)
    assert np.all(n_p[:, 1, :] == 0.0)
    assert np.all(outside[:, 1, :] > 0.0)


@pytest.mark.parametrize("theta_d_deg", [0.0, 25.0])
def test_longitudinal_is_the_gaussian(theta_d_deg):
    theta_d = math.radians(theta_d_deg)
    limit = math.pi / 2 - theta_d
    theta_h = np.linspace(-limit, limit, 501)
    with marschner.Model() as m:
        m_p = lobes.longitudinal(m, theta_h, theta_d)
        p = m.params
    for k in range(3):
        g = (np.exp(-((theta_h - p.alpha[k]) ** 2) / (2 * p.beta[k] ** 2))
             / (p.beta[k] * math.sqrt(2 * math.pi)))
        np.testing.assert_allclose(m_p[:, k], g, rtol=1e-10, atol=1e-300)


def test_out_of_range_angles_are_refused(model):
    with pytest.raises(ValueError, match="theta"):
        lobes.longitudinal(model, np.array([1.5]), 0.5)


def test_bcsdf_grid(model):
    theta_h, phi, rgb, lob = lobes.bcsdf_grid(model, 0.0, 181, 361)
    assert rgb.shape == (181, 361, 3) and lob.shape == (181, 361, 3, 3)
    p = model.params
    step = theta_h[1] - theta_h[0]
    # At phi = 0, R dominates and peaks at theta_h = alpha_R.
    column = lobes.luminance(rgb[:, 180])
    assert abs(theta_h[np.argmax(column)] - p.alpha[0]) <= step
    # TT is brightest in forward scattering, |phi| = pi, at theta_h = alpha_TT.
    tt = lobes.luminance(lob[:, :, 1, :])
    i, j = np.unravel_index(np.argmax(tt), tt.shape)
    assert abs(abs(phi[j]) - math.pi) < 1e-12
    assert abs(theta_h[i] - p.alpha[1]) <= step


def test_exact_mode_factors():
    # The extraction holds for the exact mode too: same N_R closed form.
    phi = np.linspace(-3.0, 3.0, 301)
    with marschner.Model(azimuthal="exact") as m:
        n_p = lobes.azimuthal(m, phi, 0.0)
        m_p = lobes.longitudinal(m, np.array([m.params.alpha[0]]))
    gamma = np.abs(phi) / 2
    np.testing.assert_allclose(n_p[:, 0, 0],
                               fresnel_unpolarised(1.55, np.cos(gamma)) * np.cos(gamma) / 4,
                               rtol=1e-11)
    assert m_p[0, 0] == pytest.approx(1 / (7.5 * DEG * math.sqrt(2 * math.pi)), rel=1e-12)


def test_kajiya_kay_has_no_factors():
    with marschner.Model(kind="kajiya_kay") as m:
        with pytest.raises(ValueError, match="Marschner kind"):
            lobes.azimuthal(m, np.zeros(3))
        with pytest.raises(ValueError, match="Marschner kind"):
            lobes.longitudinal(m, np.zeros(3))
        _, _, rgb, lob = lobes.bcsdf_grid(m, 0.3, 19, 37)
    assert np.all(lob[..., 2, :] == 0.0)  # TRT is 0 for Kajiya-Kay
    assert np.all(rgb > 0)  # its diffuse term is everywhere
