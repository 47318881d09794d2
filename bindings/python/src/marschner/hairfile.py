"""Cem Yuksel's `.hair` files (the format of the public hair models that pbrt and
other renderers read), read and written, and turned into Mitsuba 3 curves.

    hair = marschner.hairfile.read("straight.hair")
    hair.write_mitsuba_curves("straight.txt")  # a bsplinecurve's "filename"

The format, little-endian: a 128-byte header
    bytes 0-3     the signature "HAIR"
    4-7           uint32: strands
    8-11          uint32: points, all strands together
    12-15         uint32: which arrays follow, bits 1 segments, 2 points, 4 thickness,
                  8 transparency, 16 colour
    16-19         uint32: default segments a strand (where there is no segments array)
    20-23         float32: default thickness (where there is no thickness array)
    24-27         float32: default transparency
    28-39         float32 x 3: default colour
    40-127        88 bytes of text, NUL-padded
then, in this order and only where its bit is set: segments (uint16 a strand; a
strand of s segments has s + 1 points), points (float32 x 3 a point), thickness
(float32 a point), transparency (float32 a point), colour (float32 x 3 a point).

Every count is checked against the others and the file's size before anything is
allocated: a file whose size is not exactly what its header says (truncated, or
with bytes after its arrays), segments that do not add up to its points, unknown
flag bits, no points array, or a non-finite point, thickness, transparency or
colour is refused with HairFileError naming what was wrong.
"""

import dataclasses
import os
import struct
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from ._outputs import PathLike, write_outputs

HEADER_SIZE = 128
SIGNATURE = b"HAIR"
SEGMENTS, POINTS, THICKNESS, TRANSPARENCY, COLOR = 1, 2, 4, 8, 16
_KNOWN = SEGMENTS | POINTS | THICKNESS | TRANSPARENCY | COLOR
_HEADER = struct.Struct("<4sIIIIff3f88s")
assert _HEADER.size == HEADER_SIZE


class HairFileError(ValueError):
    """A .hair file that cannot be read as its header describes it."""


@dataclasses.dataclass(frozen=True)
class Hair:
    """A hair model: `segments[k]` the segments of strand k (its points are
    points[offsets[k]:offsets[k + 1]], segments[k] + 1 of them), per-point
    thickness (the strand's diameter, in the points' units), transparency and
    colour, each the file's array or its default repeated; `info` the header's
    text; `arrays` the file's flags (which arrays it had)."""

    segments: "npt.NDArray[np.int64]"       # (strands,)
    points: "npt.NDArray[np.float32]"       # (points, 3)
    thickness: "npt.NDArray[np.float32]"    # (points,)
    transparency: "npt.NDArray[np.float32]"  # (points,)
    color: "npt.NDArray[np.float32]"        # (points, 3)
    info: str = ""
    arrays: int = SEGMENTS | POINTS | THICKNESS

    @property
    def offsets(self) -> "npt.NDArray[np.int64]":
        """(strands + 1,): where each strand's points start, and the total."""
        return np.concatenate(([0], np.cumsum(self.segments + 1)))

    def strands(self) -> "List[npt.NDArray[np.float32]]":
        """Each strand's points, (segments + 1, 3) arrays, root first."""
        offsets = self.offsets
        return [self.points[a:b] for a, b in zip(offsets[:-1], offsets[1:])]

    def write_mitsuba_curves(self, path: PathLike, scale: float = 1.0,
                             radius_scale: float = 1.0, kind: str = "bsplinecurve") -> int:
        """Writes Mitsuba 3's curve file (x y z radius a control point, a blank line
        between curves) for a `kind` shape ("bsplinecurve" or "linearcurve"):
        points times `scale`, radius thickness / 2 times `scale * radius_scale`.
        A B-spline does not pass through its end points, so each strand's first and
        last points are repeated once (every strand of 2 or more points then has the 4
        control points a bsplinecurve needs); strands of one point are left out.
        Returns the number of curves written. The file is written whole or not at all."""
        if kind not in ("bsplinecurve", "linearcurve"):
            raise ValueError(f"kind must be 'bsplinecurve' or 'linearcurve', got {kind!r}")
        for name, value in (("scale", scale), ("radius_scale", radius_scale)):
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        offsets = self.offsets
        radius = self.thickness.astype(np.float64) * (0.5 * scale * radius_scale)
        lines, curves = [], 0
        for a, b in zip(offsets[:-1], offsets[1:]):
            if b - a < 2:
                continue
            index = np.arange(a, b)
            if kind == "bsplinecurve":
                index = np.concatenate(([a], index, [b - 1]))
            for k in index:
                x, y, z = self.points[k].astype(np.float64) * scale
                lines.append(f"{x:.7g} {y:.7g} {z:.7g} {radius[k]:.7g}")
            lines.append("")
            curves += 1
        if curves == 0:
            raise HairFileError("the hair has no strand of two or more points to write")
        if kind == "bsplinecurve":
            # Mitsuba 3.9.1's bsplinecurve reads one segment past the end for a hit at
            # the very end of its last curve: a tiny curve far away ends the file.
            far = 1e4 * max(1.0, float(np.abs(self.points).max()) * scale)
            lines += [f"{far:.7g} {far + 0.1 * k:.7g} {far:.7g} 1e-06" for k in range(4)]
            lines.append("")
        _write_whole(path, "\n".join(lines).encode("ascii"))
        return curves


def _write_whole(path: PathLike, data: bytes, inputs: Sequence[PathLike] = ()) -> None:
    """Writes data to path as every writer of the package does (_outputs): through a
    temporary file beside it, never over one of `inputs`, so a failure leaves no
    half-written file."""
    def write(tmp: str) -> None:
        with open(tmp, "wb") as f:
            f.write(data)
    write_outputs([(path, write)], inputs=inputs)


def _finite(name: str, array: "npt.NDArray[Any]", per_point: str) -> None:
    bad = ~np.isfinite(array)
    if bad.any():
        k = int(np.flatnonzero(bad.reshape(len(array), -1).any(axis=1))[0])
        raise HairFileError(f"{name} of point {k} is not finite ({array[k]}){per_point}")


def read(path: PathLike) -> Hair:
    """Reads a .hair file (module docstring), checking every count first."""
    with open(path, "rb") as f:
        data = f.read()
    return parse(data, name=os.fspath(path))


def parse(data: bytes, name: str = "the data") -> Hair:
    """A Hair from the bytes of a .hair file; HairFileError if they are not one."""
    size = len(data)
    if size < HEADER_SIZE:
        raise HairFileError(f"{name}: {size} bytes, shorter than the {HEADER_SIZE}-byte "
                            f".hair header")
    (signature, strands, points, arrays, default_segments, default_thickness,
     default_transparency, r, g, b, info) = _HEADER.unpack_from(data)
    if signature != SIGNATURE:
        raise HairFileError(f"{name}: the signature is {signature!r}, not {SIGNATURE!r}: "
                            f"not a .hair file")
    if arrays & ~_KNOWN:
        raise HairFileError(f"{name}: unknown array flags 0x{arrays & ~_KNOWN:x} in the "
                            f"header (known: 1 segments, 2 points, 4 thickness, 8 "
                            f"transparency, 16 colour)")
    if not arrays & POINTS:
        raise HairFileError(f"{name}: the header says there is no points array")
    # The sizes the header promises, in Python integers (no overflow), against the
    # file's size before any array is made.
    expected = HEADER_SIZE + (2 * strands if arrays & SEGMENTS else 0) + 12 * points
    expected += (4 * points if arrays & THICKNESS else 0)
    expected += (4 * points if arrays & TRANSPARENCY else 0)
    expected += (12 * points if arrays & COLOR else 0)
    if expected != size:
        what = "truncated" if size < expected else "longer than its header says"
        raise HairFileError(f"{name}: {size} bytes, but its header ({strands} strands, "
                            f"{points} points, arrays 0x{arrays:x}) makes {expected}: the "
                            f"file is {what}")
    offset = HEADER_SIZE

    def take(dtype: str, count: int, width: int = 1) -> "npt.NDArray[Any]":
        nonlocal offset
        array = np.frombuffer(data, dtype=dtype, count=count * width, offset=offset)
        offset += array.nbytes
        return array.reshape(count, width) if width > 1 else array

    if arrays & SEGMENTS:
        segments = take("<u2", strands).astype(np.int64)
    else:
        segments = np.full(strands, default_segments, dtype=np.int64)
    total = int(segments.sum()) + strands
    if total != points:
        source = "segments array" if arrays & SEGMENTS else \
            f"default of {default_segments} segments a strand"
        raise HairFileError(f"{name}: the {source} makes {total} points for {strands} "
                            f"strands, but the header says {points}")
    xyz = take("<f4", points, 3).astype(np.float32)
    _finite(f"{name}: the position", xyz, "")
    if arrays & THICKNESS:
        thickness = take("<f4", points).astype(np.float32)
    else:
        thickness = np.full(points, default_thickness, dtype=np.float32)
    if arrays & TRANSPARENCY:
        transparency = take("<f4", points).astype(np.float32)
    else:
        transparency = np.full(points, default_transparency, dtype=np.float32)
    if arrays & COLOR:
        color = take("<f4", points, 3).astype(np.float32)
    else:
        color = np.tile(np.array((r, g, b), dtype=np.float32), (points, 1))
    for label, bit, array in (("thickness", THICKNESS, thickness),
                              ("transparency", TRANSPARENCY, transparency),
                              ("colour", COLOR, color)):
        if points:
            _finite(f"{name}: the {label}", array,
                    "" if arrays & bit else " (the header's default)")
    if points and not np.all(thickness > 0):
        k = int(np.flatnonzero(~(thickness > 0))[0])
        raise HairFileError(f"{name}: the thickness of point {k} is {thickness[k]}, not > 0"
                            + ("" if arrays & THICKNESS else " (the header's default)"))
    text = info.split(b"\0", 1)[0].decode("utf-8", errors="replace")
    return Hair(segments, xyz, thickness, transparency, color, text, arrays)


def write(path: PathLike, strands: "Sequence[npt.ArrayLike]",
          thickness: "Optional[npt.ArrayLike]" = None,
          transparency: "Optional[npt.ArrayLike]" = None,
          color: "Optional[npt.ArrayLike]" = None, info: str = "",
          default_thickness: float = 1.0, default_transparency: float = 0.0,
          default_color: Tuple[float, float, float] = (1.0, 1.0, 1.0)) -> None:
    """Writes a .hair file: `strands` a list of (n_k, 3) point arrays (n_k >= 1,
    at most 65536 points a strand), `thickness` and `transparency` None or one value
    a point (all strands' points in order), `color` None or (points, 3); the arrays
    given are written, the others left to the header's defaults. Written whole or
    not at all."""
    strands = [np.asarray(s, dtype=np.float64).reshape(-1, 3) for s in strands]
    counts = np.array([len(s) for s in strands], dtype=np.int64)
    if len(strands) == 0 or counts.min() < 1 or counts.max() > 65536:
        raise ValueError("strands must be one or more arrays of 1 to 65536 points each")
    points = np.concatenate(strands)
    if not np.all(np.isfinite(points)):
        raise ValueError("the strands' points must be finite")
    n = len(points)
    arrays = POINTS
    body = []
    uniform = bool(np.all(counts == counts[0]))
    if not uniform:
        arrays |= SEGMENTS
        body.append((counts - 1).astype("<u2").tobytes())
    body.append(points.astype("<f4").tobytes())
    for bit, values, width in ((THICKNESS, thickness, 1), (TRANSPARENCY, transparency, 1),
                               (COLOR, color, 3)):
        if values is None:
            continue
        values = np.asarray(values, dtype=np.float64).reshape(n, width) if width > 1 \
            else np.asarray(values, dtype=np.float64).reshape(n)
        if not np.all(np.isfinite(values)):
            raise ValueError("thickness, transparency and color must be finite")
        arrays |= bit
        body.append(values.astype("<f4").tobytes())
    text = info.encode("utf-8")[:87]
    header = _HEADER.pack(SIGNATURE, len(strands), n, arrays,
                          int(counts[0] - 1) if uniform else 0, float(default_thickness),
                          float(default_transparency), *map(float, default_color),
                          text.ljust(88, b"\0"))
    _write_whole(path, header + b"".join(body))
