"""Image files: 8-bit sRGB PNG (zlib only), float OpenEXR (with the `openexr`
package) and tone mapping. Files are written through marschner's output rule
(_outputs.write_outputs): a temporary file beside each, renamed into place, so a
failed write never leaves a half-written image behind, and never over an input.
"""

from __future__ import annotations

import struct
import zlib
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

from .._outputs import PathLike, write_outputs

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def srgb_encode(linear: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Linear values in [0, 1] to sRGB-encoded values in [0, 1] (IEC 61966-2-1)."""
    x = np.clip(linear, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def to_srgb8(rgb: npt.ArrayLike, exposure: float) -> npt.NDArray[np.uint8]:
    """Linear radiance (H, W, 3) times `exposure`, clipped and sRGB-encoded, as uint8."""
    linear = np.asarray(rgb, dtype=np.float64)
    if not np.all(np.isfinite(linear)):
        raise ValueError("the image has non-finite values")
    encoded: npt.NDArray[np.uint8] = np.round(srgb_encode(linear * exposure) * 255.0).astype(
        np.uint8)
    return encoded


def _chunk(kind: bytes, data: bytes) -> bytes:
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))


def png_bytes(image: npt.ArrayLike) -> bytes:
    """The PNG file for uint8 pixels of shape (H, W, 3): 8-bit RGB, sRGB chunk."""
    pixels = np.asarray(image)
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] != 3:
        raise ValueError(f"PNG pixels must be uint8 (H, W, 3), got {pixels.dtype} "
                         f"{pixels.shape}")
    height, width, _ = pixels.shape
    if height == 0 or width == 0:
        raise ValueError("a PNG needs at least one pixel")
    # Filter type 0 (none) before every row.
    rows = np.concatenate([np.zeros((height, 1), np.uint8),
                           np.ascontiguousarray(pixels).reshape(height, width * 3)], axis=1)
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (_PNG_SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"sRGB", b"\x00")
            + _chunk(b"IDAT", zlib.compress(rows.tobytes(), 9)) + _chunk(b"IEND", b""))


def png_writer(pixels: npt.ArrayLike) -> Callable[[str], None]:
    """A writer of uint8 (H, W, 3) pixels as a PNG file at the path it is given;
    the PNG is made now, before any file is."""
    data = png_bytes(pixels)

    def write(tmp: str) -> None:
        with open(tmp, "wb") as f:
            f.write(data)

    return write


def write_png(path: PathLike, pixels: npt.ArrayLike) -> None:
    """Writes uint8 (H, W, 3) pixels as a PNG file, all or nothing."""
    write_outputs([(path, png_writer(pixels))])


def exr_available() -> bool:
    try:
        import OpenEXR
    except ImportError:
        return False
    return hasattr(OpenEXR, "File")


def require_openexr() -> Any:
    """The OpenEXR module (3.3 or later), or ImportError naming what to install."""
    try:
        import OpenEXR
    except ImportError as e:
        raise ImportError("OpenEXR output needs the `openexr` package from PyPI "
                          "(pip install openexr)") from e
    if not hasattr(OpenEXR, "File"):
        raise ImportError("OpenEXR output needs openexr 3.3 or later (OpenEXR.File): "
                          "pip install 'openexr>=3.3'")
    return OpenEXR


def exr_writer(rgb: npt.ArrayLike) -> Callable[[str], None]:
    """A writer of linear RGB (H, W, 3) as a 32-bit float OpenEXR file (ZIP
    compressed) at the path it is given, with the `openexr` package's File API
    (3.3 and later); the checks run now, before any file is made."""
    OpenEXR = require_openexr()
    array = np.asarray(rgb)
    if array.ndim != 3 or array.shape[2] != 3:
        raise ValueError(f"EXR pixels must be (H, W, 3), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError("the image has non-finite values")
    pixels = np.ascontiguousarray(array, dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}

    def write(tmp: str) -> None:
        with OpenEXR.File(header, {"RGB": pixels}) as f:
            f.write(tmp)

    return write


def write_exr(path: PathLike, rgb: npt.ArrayLike) -> None:
    """Writes linear RGB (H, W, 3) as a 32-bit float OpenEXR file, all or nothing."""
    write_outputs([(path, exr_writer(rgb))])
