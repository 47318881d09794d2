"""The reference sampler of baked tables in Python (docs/tables-baked.md).

Reads the OpenEXR files `marschner-bake` writes (through the `openexr` package,
3.3 or later, when it is installed) and evaluates

    S = sum_p M_p(theta_h) N_p(|phi|, |theta_d|) / cos^2 theta_d

with the same bilinear lookups as tools/marschner-bake/sampler.c, vectorised
over numpy arrays that broadcast.
"""

from __future__ import annotations

import math
import os
from typing import Dict, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]
Range = Tuple[float, float]

LOBE_FILES = ("N_R", "N_TT", "N_TRT")


class BakedTexture:
    """Texels on a grid's nodes: texel (x, y) at x_min + (x_max - x_min) x / (W - 1),
    likewise along y (one row for M). `texels` has shape (H, W, channels)."""

    def __init__(self, texels: npt.ArrayLike, x_range: Range,
                 y_range: Optional[Range] = None) -> None:
        self.texels = np.asarray(texels, dtype=np.float64)
        self.x_range = x_range
        self.y_range = y_range

    @staticmethod
    def _coordinate(x: Array, lo: float, hi: float, count: int
                    ) -> Tuple[npt.NDArray[np.int64], Array]:
        u = np.clip((x - lo) * (count - 1) / (hi - lo), 0.0, count - 1)
        i = np.minimum(u.astype(np.int64), count - 2)
        return i, u - i

    def sample(self, x: npt.ArrayLike, y: Optional[npt.ArrayLike] = None) -> Array:
        """Every channel at (x, y), bilinear, clamped: shape x.shape + (channels,)."""
        height, width, _ = self.texels.shape
        x_lo, x_hi = self.x_range
        i, fu = self._coordinate(np.asarray(x, dtype=np.float64), x_lo, x_hi, width)
        fu = fu[..., None]
        if height == 1 or self.y_range is None:
            row = self.texels[0]
            return np.asarray(row[i] + fu * (row[i + 1] - row[i]), dtype=np.float64)
        y_lo, y_hi = self.y_range
        j, fv = self._coordinate(np.asarray(y, dtype=np.float64), y_lo, y_hi, height)
        fv = fv[..., None]
        t = self.texels
        top = t[j, i] + fu * (t[j, i + 1] - t[j, i])
        bottom = t[j + 1, i] + fu * (t[j + 1, i + 1] - t[j + 1, i])
        return np.asarray(top + fv * (bottom - top), dtype=np.float64)


def _read(path: str, channels: Sequence[str]) -> BakedTexture:
    try:
        import OpenEXR
    except ImportError as e:
        raise ImportError("reading baked tables needs the openexr package") from e
    if not hasattr(OpenEXR, "File"):
        raise ImportError("reading baked tables needs openexr 3.3 or later (OpenEXR.File)")
    with OpenEXR.File(path, separate_channels=True) as f:
        header = f.header()
        if header.get("marschner.bake") != 1:
            raise ValueError(f"{path}: not a baked table (attribute marschner.bake = 1 missing)")
        found = f.channels()
        planes = []
        for name in channels:
            if name not in found:
                raise ValueError(f"{path}: channel {name} is missing")
            pixels = np.asarray(found[name].pixels)
            if pixels.dtype != np.float32:
                raise ValueError(f"{path}: channel {name} is not 32-bit float")
            planes.append(pixels.astype(np.float64))
        texels = np.stack(planes, axis=-1)
        if not np.all(np.isfinite(texels)) or np.any(texels < 0):
            raise ValueError(f"{path}: a texel is negative or not finite")

        def axis(prefix: str) -> Range:
            lo, hi = header.get(prefix + ".min"), header.get(prefix + ".max")
            if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ValueError(f"{path}: attributes {prefix}.min and {prefix}.max missing or wrong")
            return (float(lo), float(hi))

        y_range = axis("y") if texels.shape[0] > 1 else None
        return BakedTexture(texels, axis("x"), y_range)


def load_baked(prefix: str) -> Dict[str, BakedTexture]:
    """{"M": texture, "N_R": ..., "N_TT": ..., "N_TRT": ...} for the files that exist."""
    baked = {"M": _read(f"{prefix}-M.exr", ("M_R", "M_TT", "M_TRT"))}
    for key in LOBE_FILES:
        path = f"{prefix}-{key}.exr"
        if os.path.exists(path):
            baked[key] = _read(path, ("Y",) if key == "N_R" else ("R", "G", "B"))
    if len(baked) == 1:
        raise ValueError(f"{prefix}: no N file")
    return baked


def eval_baked(baked: Dict[str, BakedTexture], theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
               theta_r: npt.ArrayLike, phi_r: npt.ArrayLike) -> Tuple[Array, Array]:
    """(S, lobes): S of shape (..., 3) and lobes (..., 3 lobes, 3 channels)."""
    theta_i, phi_i, theta_r, phi_r = np.broadcast_arrays(
        *(np.asarray(a, dtype=np.float64) for a in (theta_i, phi_i, theta_r, phi_r)))
    theta_h = 0.5 * (theta_i + theta_r)
    theta_d = 0.5 * (theta_r - theta_i)
    phi = np.abs(np.remainder(phi_r - phi_i + math.pi, 2.0 * math.pi) - math.pi)
    inv_cos2 = 1.0 / np.cos(theta_d) ** 2
    m = baked["M"].sample(theta_h)
    lobes = np.zeros(theta_h.shape + (3, 3))
    for p, key in enumerate(LOBE_FILES):
        if key not in baked:
            continue
        n = baked[key].sample(phi, np.abs(theta_d))
        lobes[..., p, :] = (m[..., p] * inv_cos2)[..., None] * n  # N_R's one channel broadcasts
    return lobes.sum(axis=-2), lobes
