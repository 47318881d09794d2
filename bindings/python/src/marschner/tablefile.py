"""Measured tables in the formats of docs/tables.md, the files marschner-trace,
marschner-compare and marschner-fit read and write: CSV, and OpenEXR through the
optional `openexr` package (3.3 or later).

A table is a SampleTable: n samples of four angles in degrees (fiber frame,
theta in [-90, 90], phi in [-360, 360]), a value per RGB channel, optionally a
standard deviation per channel, and metadata (key = value strings, in order).
The format is picked from the extension, .csv or .exr.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
from typing import Any, Callable, Dict, List, NoReturn, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._outputs import write_outputs

Array = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]
Fail = Callable[[str], NoReturn]
# An axis of an EXR grid: (min, max, count).
Axis = Tuple[float, float, int]

COLUMNS = ("theta_i", "phi_i", "theta_r", "phi_r", "R", "G", "B",
           "sigma_R", "sigma_G", "sigma_B")
ANGLES = COLUMNS[:4]
_KEY = re.compile(r"[A-Za-z0-9._+:-]+\Z")
_DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\Z")
# EXR axes: x first, then y from fastest to slowest (tools/tables/exr.cpp).
_EXR_AXES = ("phi_r", "theta_r", "phi_i", "theta_i")
_EXR_FORMAT = "marschner.table"
_EXR_META = "meta:"


class TableFileError(ValueError):
    """A table file (or a table to write) breaks docs/tables.md; the message names
    the file and the line, sample or pixel."""


@dataclasses.dataclass
class SampleTable:
    """theta_i, phi_i, theta_r, phi_r: float64 arrays of shape (n,), degrees;
    value: (n, 3), the quantity per channel (S in 1/sr or N in 1/rad, see the
    `quantity` and `units` metadata); sigma: (n, 3) standard deviations, or None;
    metadata: {key: value} strings in file order."""

    theta_i: Array
    phi_i: Array
    theta_r: Array
    phi_r: Array
    value: Array
    sigma: Optional[Array] = None
    metadata: Dict[str, str] = dataclasses.field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.theta_i)

    def radians(self) -> Tuple[Array, Array, Array, Array]:
        """(theta_i, phi_i, theta_r, phi_r) in radians, for Model.eval_angles."""
        theta_i, phi_i, theta_r, phi_r = (np.radians(getattr(self, name)) for name in ANGLES)
        return theta_i, phi_i, theta_r, phi_r


def _format(path: PathLike) -> str:
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext in (".csv", ".exr"):
        return ext[1:]
    raise TableFileError(f"{path}: unknown table format (the name must end in .csv or .exr)")


def read_table(path: PathLike) -> SampleTable:
    """The SampleTable in `path` (.csv or .exr); TableFileError on a malformed file."""
    return _read_exr(path) if _format(path) == "exr" else _read_csv(path)


def write_table(path: PathLike, table: SampleTable,
                digits: int = 17) -> None:
    """Writes `table` (a SampleTable) to `path` (.csv or .exr) by the output rule of
    every writer here (_outputs.write_outputs): a temporary file beside it, renamed
    into place, so a failed write leaves an old file as it was; mode 0666 less the
    umask, as the C tools write. CSV values get `digits` significant digits (17
    reproduce every double); EXR needs a full, evenly spaced grid over the four
    angles and stores 32-bit floats."""
    kind = _format(path)
    _validate(table, path)

    def write(tmp: str) -> None:
        if kind == "exr":
            _write_exr(tmp, path, table)
        else:
            _write_csv(tmp, table, digits)

    write_outputs([(path, write)])


# -- checks shared by both formats ----------------------------------------------

def _quoted(field: str) -> str:
    if len(field) <= 40:
        return f"'{field}'"
    return f"'{field[:40]}...' ({len(field)} characters)"


def _value_problem(value: str) -> str:
    """The one rule for metadata values (tools/tables/table.h's
    metadata_value_problem, which the C++ readers and writer apply): one line of
    text that a CSV file holds unchanged, so no control character (below U+0020
    other than tab, or U+007F: NUL, CR, LF among them) and no space or tab at
    either end. "" for a good value, else what is wrong with it."""
    for i, c in enumerate(value):
        if (c >= " " and c != "\x7f") or c == "\t":
            continue
        what = {"\0": "a NUL", "\n": "a line feed", "\r": "a carriage return"}.get(
            c, "a control character")
        return (f"contains {what} (byte 0x{ord(c):02x}) at offset {i}; a value is one line "
                "of text without control characters")
    if value[:1] in (" ", "\t") or value[-1:] in (" ", "\t"):
        return "starts or ends with a space or tab, which a CSV file does not keep"
    return ""


def _validate(table: object, where: PathLike) -> None:
    if not isinstance(table, SampleTable):
        raise TypeError(f"write_table takes a SampleTable, got {type(table).__name__}")
    n = len(table.theta_i)
    if n == 0:
        raise TableFileError(f"{where}: the table has no samples")
    for name in ANGLES:
        if np.shape(getattr(table, name)) != (n,):
            raise TableFileError(f"{where}: {name} has shape {np.shape(getattr(table, name))}"
                                 f", not ({n},)")
    for name in ("value", "sigma"):
        array = getattr(table, name)
        if array is not None and np.shape(array) != (n, 3):
            raise TableFileError(f"{where}: {name} has shape {np.shape(array)}, not ({n}, 3)")
    for key, value in table.metadata.items():
        if not isinstance(key, str) or not _KEY.match(key):
            raise TableFileError(f"{where}: metadata key {key!r} is not made of letters, "
                                 "digits and . _ - + :")
        if not isinstance(value, str):
            raise TableFileError(f"{where}: metadata value of {key!r} is not a string")
        problem = _value_problem(value)
        if problem:
            raise TableFileError(f"{where}: metadata value of '{key}' {problem}")
    for i in range(n):
        thetas = (table.theta_i[i], table.theta_r[i])
        phis = (table.phi_i[i], table.phi_r[i])
        if not all(abs(t) <= 90.0 for t in thetas):
            raise TableFileError(f"{where}: sample {i}: theta must be a number in [-90, 90] "
                                 "degrees")
        if not all(abs(p) <= 360.0 for p in phis):
            raise TableFileError(f"{where}: sample {i}: phi must be a number in [-360, 360] "
                                 "degrees")
    if not np.all(np.isfinite(table.value)):
        raise TableFileError(f"{where}: a value is not a finite number")
    if table.sigma is not None and not np.all(np.isfinite(table.sigma) & (table.sigma >= 0)):
        raise TableFileError(f"{where}: a sigma is not a finite number >= 0")


def _table_from_rows(rows: List[List[float]], has_sigma: bool,
                     metadata: Dict[str, str]) -> SampleTable:
    data = np.array(rows, dtype=np.float64).reshape(-1, 10 if has_sigma else 7)
    return SampleTable(data[:, 0].copy(), data[:, 1].copy(), data[:, 2].copy(),
                       data[:, 3].copy(), value=data[:, 4:7].copy(),
                       sigma=data[:, 7:10].copy() if has_sigma else None, metadata=metadata)


# -- CSV --------------------------------------------------------------------------

def _number(field: str, name: str, fail: Fail) -> float:
    if not _DECIMAL.match(field):
        if field.lower().lstrip("+-") in ("nan", "inf", "infinity"):
            fail(f"column {name}: {_quoted(field)} is not a finite number")
        fail(f"column {name}: {_quoted(field)} is not a number (decimal notation only)")
    value = float(field)
    if not math.isfinite(value):
        fail(f"column {name}: {_quoted(field)} is not a finite number")
    return value


def _read_csv(path: PathLike) -> SampleTable:
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise TableFileError(f"{path}: cannot open: {e.strerror}") from None
    metadata: Dict[str, str] = {}
    columns: Optional[List[str]] = None
    rows: List[List[float]] = []
    line_no = 0

    def fail(what: str) -> NoReturn:
        raise TableFileError(f"{path}:{line_no}: {what}")

    for line_no, line in enumerate(raw.split(b"\n"), start=1):
        if line.endswith(b"\r"):
            line = line[:-1]
        if b"\0" in line:
            fail("contains a NUL byte (not a text file)")
        try:
            text = line.decode("utf-8").strip(" \t\r")
        except UnicodeDecodeError:
            fail("is not UTF-8 text")
        if not text:
            continue
        if text.startswith("#"):
            body = text[1:].strip(" \t\r")
            if "=" not in body:
                continue  # a plain comment
            key, value = (s.strip(" \t\r") for s in body.split("=", 1))
            if not _KEY.match(key):
                fail(f"metadata key '{key}' is not made of letters, digits and . _ - + :")
            if key in metadata:
                fail(f"metadata key '{key}' appears twice")
            problem = _value_problem(value)
            if problem:
                fail(f"metadata value of '{key}' {problem}")
            metadata[key] = value
            continue
        fields = [f.strip(" \t\r") for f in text.split(",")]
        if columns is None:
            columns = _header(fields, fail)
            continue
        if len(fields) != len(columns):
            fail(f"{len(fields)} fields where the header names {len(columns)}")
        sample = [0.0] * (10 if "sigma_R" in columns else 7)
        for field, name in zip(fields, columns):
            sample[COLUMNS.index(name)] = _number(field, name, fail)
        if not (abs(sample[0]) <= 90.0 and abs(sample[2]) <= 90.0):
            fail("theta outside [-90, 90] degrees")
        if not (abs(sample[1]) <= 360.0 and abs(sample[3]) <= 360.0):
            fail("phi outside [-360, 360] degrees")
        if len(sample) == 10 and min(sample[7:]) < 0.0:
            fail("a sigma is negative")
        rows.append(sample)
    if columns is None:
        raise TableFileError(f"{path}: no header line (the file is empty or all comments)")
    if not rows:
        raise TableFileError(f"{path}: the table has no samples")
    return _table_from_rows(rows, "sigma_R" in columns, metadata)


def _header(fields: List[str], fail: Fail) -> List[str]:
    seen: List[str] = []
    for f in fields:
        if f not in COLUMNS:
            fail(f"unknown column {_quoted(f)} in the header")
        if f in seen:
            fail(f"column {_quoted(f)} appears twice in the header")
        seen.append(f)
    for name in COLUMNS[:7]:
        if name not in seen:
            fail(f"the header lacks the column '{name}'")
    sigmas = sum(name in seen for name in COLUMNS[7:])
    if sigmas not in (0, 3):
        fail("the header has some but not all of sigma_R, sigma_G, sigma_B")
    return seen


def _write_csv(tmp: str, table: SampleTable, digits: int) -> None:
    if not 1 <= digits <= 17:
        digits = 17
    columns = COLUMNS if table.sigma is not None else COLUMNS[:7]
    data = np.column_stack([getattr(table, n) for n in ANGLES] + [table.value] +
                           ([table.sigma] if table.sigma is not None else []))
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        for key, value in table.metadata.items():
            f.write(f"# {key} = {value}\n")
        f.write(",".join(columns) + "\n")
        for row in data.tolist():
            f.write(",".join(f"{x:.{digits}g}" for x in row) + "\n")


# -- OpenEXR ----------------------------------------------------------------------

def _openexr() -> Any:
    try:
        import OpenEXR
    except ImportError as e:
        raise ImportError("EXR tables need the `openexr` package from PyPI "
                          "(pip install openexr)") from e
    if not hasattr(OpenEXR, "File"):
        raise ImportError("EXR tables need openexr 3.3 or later (OpenEXR.File)")
    return OpenEXR


def _axis_values(values: Array) -> Optional[Axis]:
    """(min, max, count) of the evenly spaced grid `values` lie on, or None
    (the same tolerances as tools/tables/exr.cpp)."""
    distinct: List[float] = []
    for x in sorted(values.tolist()):
        if not distinct or x - distinct[-1] > 1e-9 * max(1.0, abs(x)):
            distinct.append(x)
    low, high, count = distinct[0], distinct[-1], len(distinct)
    for k, x in enumerate(distinct):
        at = low if count == 1 else low + (high - low) * k / (count - 1)
        if abs(x - at) > 1e-6 * max(1.0, abs(x)):
            return None
    return low, high, count


def _index_on(axis: Axis, x: Array) -> npt.NDArray[np.int64]:
    low, high, count = axis
    if count == 1:
        return np.zeros(x.shape, dtype=np.int64)
    return np.floor((x - low) / (high - low) * (count - 1) + 0.5).astype(np.int64)


def _write_exr(tmp: str, path: PathLike, table: SampleTable) -> None:
    OpenEXR = _openexr()
    axes = []
    for name in _EXR_AXES:
        axis = _axis_values(getattr(table, name))
        if axis is None:
            raise TableFileError(f"{path}: an EXR table needs a full, evenly spaced grid: "
                                 f"the values of {name} are not evenly spaced (write CSV "
                                 "instead)")
        axes.append(axis)
    width = axes[0][2]
    height = axes[1][2] * axes[2][2] * axes[3][2]
    if width * height != len(table):
        raise TableFileError(f"{path}: an EXR table needs a full grid: {len(table)} samples "
                             f"for {width} x {height} cells")
    x = _index_on(axes[0], table.phi_r)
    y = ((_index_on(axes[3], table.theta_i) * axes[2][2] + _index_on(axes[2], table.phi_i))
         * axes[1][2] + _index_on(axes[1], table.theta_r))
    cell = y * width + x
    if len(np.unique(cell)) != len(cell):
        raise TableFileError(f"{path}: an EXR table needs a full grid: two samples share "
                             "one cell")
    planes = {}
    sources = [("R", table.value, 0), ("G", table.value, 1), ("B", table.value, 2)]
    if table.sigma is not None:
        sources += [("sigma_R", table.sigma, 0), ("sigma_G", table.sigma, 1),
                    ("sigma_B", table.sigma, 2)]
    for name, array, c in sources:
        plane = np.zeros(width * height, dtype=np.float32)
        plane[cell] = array[:, c]
        if not np.all(np.isfinite(plane)):
            raise TableFileError(f"{path}: a value does not fit in a 32-bit float")
        planes[name] = plane.reshape(height, width)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage,
              _EXR_FORMAT: 1}
    for name, (low, high, count) in zip(_EXR_AXES, axes):
        # A one-element float64 array is written as a double attribute.
        header[f"{name}.min"] = np.array([low], dtype=np.float64)
        header[f"{name}.max"] = np.array([high], dtype=np.float64)
        header[f"{name}.count"] = int(count)
    for key, value in table.metadata.items():
        header[_EXR_META + key] = value
    with OpenEXR.File(header, planes) as f:
        f.write(tmp)


def _exr_double(header: Dict[str, Any], key: str, path: PathLike) -> Optional[float]:
    value = header.get(key)
    array = np.asarray(value) if value is not None else None
    if array is None or array.dtype != np.float64 or array.shape != (1,):
        return None
    return float(array[0])


def _read_exr(path: PathLike) -> SampleTable:
    OpenEXR = _openexr()
    if not os.path.isfile(path):
        raise TableFileError(f"{path}: cannot open: no such file")
    try:
        f = OpenEXR.File(os.fspath(path), separate_channels=True)
        header = f.header()
        channels = f.channels()
    except Exception as e:  # the binding raises RuntimeError and others
        raise TableFileError(f"{path}: not a readable EXR file: {e}") from None
    if not isinstance(header.get(_EXR_FORMAT), int):
        raise TableFileError(f"{path}: not a table (the attribute {_EXR_FORMAT} is missing)")
    axes = []
    for name in _EXR_AXES:
        low = _exr_double(header, f"{name}.min", path)
        high = _exr_double(header, f"{name}.max", path)
        count = header.get(f"{name}.count")
        if low is None or high is None or not isinstance(count, int):
            raise TableFileError(f"{path}: the range of axis {name} is missing (double "
                                 f"{name}.min, {name}.max, int {name}.count)")
        limit = 90.0 if name.startswith("theta") else 360.0
        if (count < 1 or not abs(low) <= limit or not abs(high) <= limit or high < low
                or (count == 1 and high != low)):
            raise TableFileError(f"{path}: the range of axis {name} is invalid")
        axes.append((low, high, count))
    names = set(channels)
    unknown = sorted(names - set(COLUMNS[4:]))
    if unknown:
        raise TableFileError(f"{path}: unknown channel '{unknown[0]}'")
    if not {"R", "G", "B"} <= names:
        raise TableFileError(f"{path}: the channels R, G, B are not all present")
    sigma_names = names & set(COLUMNS[7:])
    if len(sigma_names) not in (0, 3):
        raise TableFileError(f"{path}: some but not all of sigma_R, sigma_G, sigma_B are "
                             "present")
    width, height = axes[0][2], axes[1][2] * axes[2][2] * axes[3][2]
    planes = {}
    for name in names:
        pixels = np.asarray(channels[name].pixels)
        if pixels.dtype != np.float32:
            raise TableFileError(f"{path}: channel '{name}' is not 32-bit float")
        if pixels.shape != (height, width):
            raise TableFileError(f"{path}: the image is {pixels.shape[1]} x {pixels.shape[0]} "
                                 f"pixels but the axes need {width} x {height}")
        bad = np.argwhere(~np.isfinite(pixels) | ((pixels < 0) if name in sigma_names
                                                  else False))
        if len(bad):
            y, x = bad[0]
            what = "not a finite number" if not np.isfinite(pixels[y, x]) else \
                "a sigma is negative"
            raise TableFileError(f"{path}: pixel ({x}, {y}), channel {name}: {what}")
        planes[name] = pixels.astype(np.float64).reshape(-1)
    metadata = {}
    for key in sorted(k for k in header if k.startswith(_EXR_META)):
        value = header[key]
        if not isinstance(value, str):
            raise TableFileError(f"{path}: metadata attribute '{key}' is not a string")
        if not _KEY.match(key[len(_EXR_META):]):
            raise TableFileError(f"{path}: metadata key '{key[len(_EXR_META):]}' is malformed")
        problem = _value_problem(value)
        if problem:
            raise TableFileError(f"{path}: metadata value of '{key[len(_EXR_META):]}' {problem}")
        metadata[key[len(_EXR_META):]] = value
    y, x = np.divmod(np.arange(width * height), width)

    def at(axis: Axis, k: npt.NDArray[np.int64]) -> Array:
        low, high, count = axis
        return np.full(k.shape, low) if count == 1 else low + (high - low) * k / (count - 1)

    rest, i_theta_r = np.divmod(y, axes[1][2])
    i_theta_i, i_phi_i = np.divmod(rest, axes[2][2])
    value = np.column_stack([planes[c] for c in "RGB"])
    sigma = (np.column_stack([planes[f"sigma_{c}"] for c in "RGB"]) if sigma_names else None)
    return SampleTable(at(axes[3], i_theta_i), at(axes[2], i_phi_i), at(axes[1], i_theta_r),
                       at(axes[0], x), value=value, sigma=sigma, metadata=metadata)
