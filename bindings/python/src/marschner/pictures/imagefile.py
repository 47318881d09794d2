"""Image files: 8-bit sRGB PNG (zlib only), float OpenEXR (with the `openexr`
package), tone mapping, and writing through a temporary file so that a failed
write never leaves a half-written image behind.
"""

import os
import secrets
import struct
import zlib

import numpy as np

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _create_temporary_beside(path):
    """A new, empty file in path's directory, created with the umask's permissions
    (tempfile.mkstemp would make it private to the user)."""
    directory = os.path.dirname(os.path.abspath(path))
    base = os.path.basename(path)
    stem, dot, suffix = base.rpartition(".")
    for _ in range(100):
        tmp = os.path.join(directory, f".{stem or base}.{secrets.token_hex(6)}.tmp{dot}{suffix}")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return tmp
    raise FileExistsError(f"no free temporary name beside {path}")


def replace_atomically(path, write):
    """Calls write(temporary_path) for a file beside `path`, then renames it onto
    `path`; on any error the temporary file is removed and `path` is untouched."""
    path = os.fspath(path)
    tmp = _create_temporary_beside(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def replace_all_atomically(writes):
    """[(path, write), ...]: every write(temporary_path) first, each beside its path,
    then every rename, so a failed write leaves every path untouched. Two paths
    naming one file (after resolving links and ..) are refused."""
    paths = [os.fspath(p) for p, _ in writes]
    real = [os.path.realpath(p) for p in paths]
    for k, r in enumerate(real):
        if real.index(r) != k:
            raise ValueError(f"{paths[k]} and {paths[real.index(r)]} are the same file; "
                             f"each output needs a file of its own")
    temps = []
    try:
        for path, (_, write) in zip(paths, writes):
            temps.append(_create_temporary_beside(path))
            write(temps[-1])
        for path, tmp in zip(paths, temps):
            os.replace(tmp, path)
    except BaseException:
        for tmp in temps:
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise


def srgb_encode(linear):
    """Linear values in [0, 1] to sRGB-encoded values in [0, 1] (IEC 61966-2-1)."""
    x = np.clip(linear, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def to_srgb8(rgb, exposure):
    """Linear radiance (H, W, 3) times `exposure`, clipped and sRGB-encoded, as uint8."""
    rgb = np.asarray(rgb, dtype=np.float64)
    if not np.all(np.isfinite(rgb)):
        raise ValueError("the image has non-finite values")
    return np.round(srgb_encode(rgb * exposure) * 255.0).astype(np.uint8)


def _chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))


def png_bytes(pixels):
    """The PNG file for uint8 pixels of shape (H, W, 3): 8-bit RGB, sRGB chunk."""
    pixels = np.asarray(pixels)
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


def write_png(path, pixels):
    """Writes uint8 (H, W, 3) pixels as a PNG file."""
    data = png_bytes(pixels)

    def write(tmp):
        with open(tmp, "wb") as f:
            f.write(data)

    replace_atomically(path, write)


def exr_available():
    try:
        import OpenEXR  # noqa: F401
    except ImportError:
        return False
    return hasattr(OpenEXR, "File")


def write_exr(path, rgb):
    """Writes linear RGB (H, W, 3) as a 32-bit float OpenEXR file (ZIP compressed)
    with the `openexr` package's File API (openexr 3.3 and later)."""
    try:
        import OpenEXR
    except ImportError as e:
        raise ImportError("OpenEXR output needs the `openexr` package: "
                          "pip install 'marschner[exr]'") from e
    if not hasattr(OpenEXR, "File"):
        raise ImportError("OpenEXR output needs openexr 3.3 or later (OpenEXR.File)")
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"EXR pixels must be (H, W, 3), got {rgb.shape}")
    if not np.all(np.isfinite(rgb)):
        raise ValueError("the image has non-finite values")
    pixels = np.ascontiguousarray(rgb, dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}

    def write(tmp):
        with OpenEXR.File(header, {"RGB": pixels}) as f:
            f.write(tmp)

    replace_atomically(path, write)
