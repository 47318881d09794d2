"""A preview render of hair strands: orthographic camera, one directional light,
the BCSDF per pixel from the strand's tangent there.

The camera looks along -z, so the direction to the eye is +z everywhere; the
window (x_min, x_max, y_min, y_max) of the plane z = 0 fills the image. Strands
are rasterised with a depth test as lines `strand_width` pixels wide on a grid
`supersample` times finer, then box-filtered. The radiance of a strand pixel is
L = E S'(omega_i, omega_r) cos(theta_i) for a directional light of irradiance E,
with S' = S / 2 the radiance-form BCSDF (docs/tracer.md) that every renderer of the
library's S uses. There is no shadowing and no multiple scattering: it is
a picture of the single-scattering BCSDF, not of a hair volume.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from .. import Model
from . import imagefile
from .._outputs import PathLike
from .lobes import luminance

Array = npt.NDArray[np.float64]

DEFAULT_LIGHT = (-0.3, 0.25, 0.92)
TO_EYE = np.array([0.0, 0.0, 1.0])


@dataclass(eq=False)
class Render:
    """Linear results, row 0 at the top: radiance (H, W, 3), per-lobe radiance
    (H, W, 3, 3) [..., lobe, channel], and coverage (H, W) in [0, 1]."""
    radiance: Array
    lobes: Array
    coverage: Array

    def auto_exposure(self, percentile: float = 99.0, target: float = 0.8) -> float:
        """The scale that maps the `percentile` of the covered pixels' luminance
        to `target` (1.0 when nothing is lit)."""
        y = luminance(self.radiance)[self.coverage > 0]
        level = np.percentile(y, percentile) if y.size else 0.0
        return float(target / level) if level > 0 else 1.0

    def srgb8(self, exposure: Optional[float] = None) -> npt.NDArray[np.uint8]:
        return imagefile.to_srgb8(self.radiance,
                                  self.auto_exposure() if exposure is None else exposure)

    def save_png(self, path: PathLike, exposure: Optional[float] = None) -> None:
        imagefile.write_png(path, self.srgb8(exposure))

    def save_exr(self, path: PathLike) -> None:
        imagefile.write_exr(path, self.radiance)


def _unit(vectors: Array) -> Array:
    norm = np.linalg.norm(vectors, axis=-1, keepdims=True)
    unit: Array = vectors / norm
    return unit


def _resample(polyline: npt.ArrayLike, step: float) -> Tuple[Array, Array]:
    """The polyline resampled at arc-length spacing <= step, and unit tangents."""
    strand = np.asarray(polyline, dtype=np.float64)
    if strand.ndim != 2 or strand.shape[1] != 3 or strand.shape[0] < 2:
        raise ValueError(f"a strand must be an (N >= 2, 3) array, got {strand.shape}")
    if not np.all(np.isfinite(strand)):
        raise ValueError("a strand has non-finite points")
    seg = np.linalg.norm(np.diff(strand, axis=0), axis=1)
    if np.any(seg == 0.0):
        raise ValueError("a strand has two equal consecutive points")
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    count = max(2, int(math.ceil(arc[-1] / step)) + 1)
    at = np.linspace(0.0, arc[-1], count)
    points = np.stack([np.interp(at, arc, strand[:, k]) for k in range(3)], axis=1)
    tangents = _unit(np.gradient(points, axis=0))
    return points, tangents


def _cross_section_axes(tangents: Array, angle: float) -> Array:
    """A unit v per point, perpendicular to the tangent, turned by `angle` about it."""
    reference = np.where(np.abs(tangents[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    v = _unit(reference - np.sum(reference * tangents, axis=1, keepdims=True) * tangents)
    w = np.cross(tangents, v)
    axes: Array = math.cos(angle) * v + math.sin(angle) * w
    return axes


def render_strands(model: Model, strands: Sequence[npt.ArrayLike], *, width: int = 320,
                   height: int = 320, light: npt.ArrayLike = DEFAULT_LIGHT,
                   irradiance: float = 1.0,
                   window: Tuple[float, float, float, float] = (-1.0, 1.0, -1.0, 1.0),
                   strand_width: float = 1.0, supersample: int = 2, seed: int = 0) -> Render:
    """Renders `strands` (a sequence of (N, 3) polylines, root first) lit from the
    direction `light` (towards the light). Returns a Render."""
    if not (isinstance(width, int) and isinstance(height, int) and width > 0 and height > 0):
        raise ValueError("width and height must be positive integers")
    if not (isinstance(supersample, int) and supersample >= 1):
        raise ValueError("supersample must be a positive integer")
    if not (strand_width > 0 and math.isfinite(strand_width)):
        raise ValueError("strand_width must be positive")
    if not (irradiance >= 0 and math.isfinite(irradiance)):
        raise ValueError("irradiance must be finite and >= 0")
    x_min, x_max, y_min, y_max = map(float, window)
    if not (x_max > x_min and y_max > y_min):
        raise ValueError("window must be (x_min, x_max, y_min, y_max) with min < max")
    light = np.asarray(light, dtype=np.float64)
    if light.shape != (3,) or not np.all(np.isfinite(light)) or not np.any(light):
        raise ValueError("light must be a finite, non-zero 3-vector")
    light = light / np.linalg.norm(light)

    W, H = width * supersample, height * supersample
    scale_x, scale_y = W / (x_max - x_min), H / (y_max - y_min)
    step = 0.5 / max(scale_x, scale_y)  # at most half a fine pixel between points
    rng = np.random.default_rng(seed)

    point_parts: List[Array] = []
    tangent_parts: List[Array] = []
    axis_parts: List[Array] = []
    for strand in strands:
        p, t = _resample(strand, step)
        point_parts.append(p)
        tangent_parts.append(t)
        axis_parts.append(_cross_section_axes(t, rng.uniform(0.0, 2.0 * math.pi)))
    if not point_parts:
        raise ValueError("no strands to render")
    points, tangents, axes = (np.concatenate(a) for a in (point_parts, tangent_parts, axis_parts))

    # Splat a disc of radius r (fine pixels) at every point, keep the nearest.
    px = (points[:, 0] - x_min) * scale_x
    py = (y_max - points[:, 1]) * scale_y
    r = 0.5 * strand_width * supersample
    reach = int(math.ceil(r)) + 1
    base_x, base_y = np.floor(px).astype(np.int64), np.floor(py).astype(np.int64)
    pixel_parts: List[npt.NDArray[np.int64]] = []
    point_id_parts: List[npt.NDArray[np.int64]] = []
    depth_parts: List[Array] = []
    index = np.arange(points.shape[0])
    for dy in range(-reach, reach + 1):
        for dx in range(-reach, reach + 1):
            cx, cy = base_x + dx, base_y + dy
            near = ((cx + 0.5 - px) ** 2 + (cy + 0.5 - py) ** 2 <= r * r)
            near &= (cx >= 0) & (cx < W) & (cy >= 0) & (cy < H)
            pixel_parts.append(cy[near] * W + cx[near])
            point_id_parts.append(index[near])
            depth_parts.append(points[near, 2])
    pixel_ids = np.concatenate(pixel_parts)
    point_ids = np.concatenate(point_id_parts)
    depths = np.concatenate(depth_parts)
    order = np.lexsort((-depths, pixel_ids))
    pixel_ids, point_ids = pixel_ids[order], point_ids[order]
    first = np.ones(pixel_ids.size, dtype=bool)
    first[1:] = pixel_ids[1:] != pixel_ids[:-1]
    pixels, winners = pixel_ids[first], point_ids[first]

    u = tangents[winners]
    elliptical = model.params.eccentricity < 1.0
    rgb, lobes = model.eval_dirs(light, TO_EYE, u, axes[winners] if elliptical else None,
                                 lobes=True)
    sin_theta_i = u @ light
    cos_theta_i = np.sqrt(np.maximum(0.0, 1.0 - sin_theta_i * sin_theta_i))
    factor = (0.5 * irradiance * cos_theta_i)[:, None]  # S' = S / 2

    fine_rgb = np.zeros((H * W, 3))
    fine_lobes = np.zeros((H * W, lobes.shape[1], 3))
    fine_cover = np.zeros(H * W)
    fine_rgb[pixels] = rgb * factor
    fine_lobes[pixels] = lobes * factor[:, :, None]
    fine_cover[pixels] = 1.0

    def box(a: Array) -> Array:
        fine = a.reshape((height, supersample, width, supersample) + a.shape[1:])
        mean: Array = fine.mean(axis=(1, 3))
        return mean

    return Render(radiance=box(fine_rgb), lobes=box(fine_lobes), coverage=box(fine_cover))
