"""The model's factors, N_p(phi) and M_p(theta_h), and S over (theta_h, phi),
all obtained through the public evaluation call (numpy only, no matplotlib).

S_p = M_p(theta_h) N_p(phi) / cos^2(theta_d), and M_p is the normalised Gaussian
g(beta_p; theta_h - alpha_p), whose peak is 1 / (beta_p sqrt(2 pi)). So:
- N_p(phi) = S_p cos^2(theta_d) beta_p sqrt(2 pi), evaluated at theta_h = alpha_p;
- M_p(theta_h) = S_p(theta_h) / S_p(alpha_p) / (beta_p sqrt(2 pi)) at one fixed
  (theta_d, phi), since N_p does not depend on theta_h.
"""

from __future__ import annotations

import math
from typing import Tuple

import numpy as np
import numpy.typing as npt

from .. import Kind, Model, Params

Array = npt.NDArray[np.float64]

_SQRT_TWO_PI = math.sqrt(2.0 * math.pi)
_HALF_PI = 0.5 * math.pi


def _lobe_count(model: Model) -> int:
    return len(model.params.alpha)


def _require_marschner_kind(params: Params) -> None:
    if params.kind != Kind.MARSCHNER:
        raise ValueError(f"N_p and M_p are factors of the Marschner kind; a {params.kind.name} "
                         "model has none (its S is shown by bcsdf_grid)")


def _check_theta(name: str, theta: npt.ArrayLike) -> None:
    if not np.all(np.abs(theta) <= _HALF_PI):
        raise ValueError(f"{name} leaves [-90, 90] degrees: theta_h and theta_d are too "
                         "large together")


def azimuthal(model: Model, phi: npt.ArrayLike, theta_d: float = 0.0,
              phi_h: float = 0.0) -> Array:
    """N_p(phi) for each lobe at the given theta_d (radians), as an array of shape
    phi.shape + (3, 3): [..., lobe, channel]. phi_h = (phi_i + phi_r) / 2 matters
    for an elliptical fiber only."""
    params = model.params
    _require_marschner_kind(params)
    phi = np.asarray(phi, dtype=np.float64)
    n_lobes = _lobe_count(model)
    out = np.empty(phi.shape + (n_lobes, 3))
    for p in range(n_lobes):
        alpha, beta = params.alpha[p], params.beta[p]
        theta_i, theta_r = alpha - theta_d, alpha + theta_d
        _check_theta("theta_i", theta_i)
        _check_theta("theta_r", theta_r)
        _, lobes = model.eval_angles(theta_i, phi_h - 0.5 * phi, theta_r, phi_h + 0.5 * phi,
                                     lobes=True)
        out[..., p, :] = lobes[..., p, :] * (math.cos(theta_d) ** 2 * beta * _SQRT_TWO_PI)
    return out


def longitudinal(model: Model, theta_h: npt.ArrayLike, theta_d: float = 0.0) -> Array:
    """M_p(theta_h) for each lobe (in 1/radian), as an array of shape
    theta_h.shape + (3,): [..., lobe]. theta_h and theta_d in radians."""
    params = model.params
    _require_marschner_kind(params)
    theta_h = np.asarray(theta_h, dtype=np.float64)
    _check_theta("theta_i", theta_h - theta_d)
    _check_theta("theta_r", theta_h + theta_d)
    n_lobes = _lobe_count(model)
    # For each lobe, an azimuth and channel where N_p is largest, so the ratio
    # S_p(theta_h) / S_p(alpha_p) is taken between well-scaled numbers.
    phi_grid = np.linspace(-math.pi, math.pi, 721)
    n_p = azimuthal(model, phi_grid, theta_d)
    out = np.empty(theta_h.shape + (n_lobes,))
    for p in range(n_lobes):
        k, c = np.unravel_index(np.argmax(n_p[:, p, :]), n_p[:, p, :].shape)
        if not n_p[k, p, c] > 0.0:
            raise ValueError(f"lobe {p} is zero for every phi at this theta_d")
        phi = phi_grid[k]
        alpha, beta = params.alpha[p], params.beta[p]
        _, at_peak = model.eval_angles(alpha - theta_d, -0.5 * phi, alpha + theta_d,
                                       0.5 * phi, lobes=True)
        _, lobes = model.eval_angles(theta_h - theta_d, -0.5 * phi, theta_h + theta_d,
                                     0.5 * phi, lobes=True)
        out[..., p] = lobes[..., p, c] / at_peak[p, c] / (beta * _SQRT_TWO_PI)
    return out


def bcsdf_grid(model: Model, theta_d: float = 0.0, n_theta: int = 181, n_phi: int = 361
               ) -> Tuple[Array, Array, Array, Array]:
    """S over a grid of theta_h (rows, increasing) and phi (columns, -pi to pi)
    at fixed theta_d, as in the paper's pictures of the BCSDF. Returns
    (theta_h, phi, rgb, lobes) with rgb (n_theta, n_phi, 3) and lobes
    (n_theta, n_phi, 3, 3). theta_h spans what |theta_i|, |theta_r| <= pi/2 allow."""
    if not (n_theta >= 2 and n_phi >= 2):
        raise ValueError("n_theta and n_phi must be at least 2")
    limit = _HALF_PI - abs(theta_d)
    if not limit > 0.0:
        raise ValueError("|theta_d| must be below 90 degrees")
    theta_h = np.linspace(-limit, limit, n_theta)
    phi = np.linspace(-math.pi, math.pi, n_phi)
    th, ph = np.meshgrid(theta_h, phi, indexing="ij")
    # Clip the rounding of theta_h +- theta_d at the ends of the range.
    theta_i = np.clip(th - theta_d, -_HALF_PI, _HALF_PI)
    theta_r = np.clip(th + theta_d, -_HALF_PI, _HALF_PI)
    rgb, lobes = model.eval_angles(theta_i, -0.5 * ph, theta_r, 0.5 * ph, lobes=True)
    return theta_h, phi, rgb, lobes


def luminance(rgb: npt.ArrayLike) -> Array:
    """Rec. 709 luminance of linear RGB (..., 3)."""
    linear = np.asarray(rgb, dtype=np.float64)
    weights: Array = np.array([0.2126, 0.7152, 0.0722])
    return linear @ weights
