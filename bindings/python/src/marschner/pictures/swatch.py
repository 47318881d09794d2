"""Geometry of a hair swatch: strands hanging from a row of roots.

World space: x to the right, y up, z towards the camera. A strand is a
polyline of shape (N, 3), root first, so its tangent points root to tip.
"""

from __future__ import annotations

import math
from typing import List, Tuple

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]
Point = Tuple[float, float, float]

STYLES = ("straight", "wavy", "both")


def _over_arc(root: Point, length: float, s: Array, radius: float) -> Tuple[Array, Array]:
    """Points along a circular arc in the y-z plane, as hair lying over a head:
    the strand starts going away from the camera and ends coming towards it, so
    its angle to the camera sweeps and a highlight band crosses the swatch."""
    half = 0.5 * length / radius
    angle = -half + 2.0 * half * s
    y = root[1] - radius * (np.sin(angle) + math.sin(half))
    z = root[2] + radius * (np.cos(angle) - math.cos(half))
    return y, z


def _straight(rng: np.random.Generator, root: Point, length: float, s: Array,
              radius: float) -> Array:
    # A slight lean, so that straight hair is not a ruled grid.
    lean = rng.normal(0.0, 0.03)
    y, z = _over_arc(root, length, s, radius)
    x = root[0] + lean * s * length
    return np.stack([x, y, z], axis=1)


def _wavy(rng: np.random.Generator, root: Point, length: float, s: Array, radius: float,
          wavelength: float, amplitude: float) -> Array:
    # A helix about the arc: its tangent turns out of the image plane and back,
    # so the highlights break up along the strand.
    lam = wavelength * rng.uniform(0.85, 1.15)
    amp = amplitude * rng.uniform(0.8, 1.2)
    phase = rng.uniform(0.0, 2.0 * math.pi)
    turn = 2.0 * math.pi * s * length / lam + phase
    lean = rng.normal(0.0, 0.03)
    y, z = _over_arc(root, length, s, radius)
    x = root[0] + lean * s * length + amp * np.sin(turn)
    z = z + 0.5 * amp * np.cos(turn)
    return np.stack([x, y, z], axis=1)


def hair_swatch(count: int = 300, style: str = "both", seed: int = 1, length: float = 1.7,
                samples: int = 400, radius: float = 2.0, wavelength: float = 0.45,
                amplitude: float = 0.03) -> List[Array]:
    """`count` strands with roots spread along y = 0.85, x in [-0.85, 0.85].

    style: "straight", "wavy", or "both" (straight on the left half, wavy on the
    right). Each strand follows an arc of `radius` (towards the camera); wavy
    strands wind about it with the given wavelength and amplitude. Returns a
    list of (samples, 3) float64 arrays."""
    if style not in STYLES:
        raise ValueError(f"unknown style {style!r}; one of {', '.join(STYLES)}")
    if not (isinstance(count, int) and count >= 1):
        raise ValueError("count must be a positive integer")
    if not (isinstance(samples, int) and samples >= 2):
        raise ValueError("samples must be an integer >= 2")
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, samples)
    strands: List[Array] = []
    for k in range(count):
        x0 = -0.85 + 1.7 * (k + rng.uniform(0.0, 1.0)) / count
        root = (x0, 0.85, rng.uniform(-0.15, 0.15))
        strand_length = length * rng.uniform(0.94, 1.0)
        wavy = style == "wavy" or (style == "both" and x0 > 0.0)
        if wavy:
            strands.append(_wavy(rng, root, strand_length, s, radius, wavelength, amplitude))
        else:
            strands.append(_straight(rng, root, strand_length, s, radius))
    return strands
