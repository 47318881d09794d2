"""Table: N_p of a circular fiber tabulated over (|theta_d|, |phi|), S evaluated
with N_p interpolated bilinearly (table.h, docs/tables-baked.md; since 1.2).

    with marschner.Model() as model, marschner.Table(model, tolerance=1e-3) as table:
        rgb = table.eval_angles(theta_i, phi_i, theta_r, phi_r)
        n_tt = table.plane("TT")     # float32, (theta_d_count, phi_count, 3), 1/rad
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from typing import TYPE_CHECKING, Any, Iterable, Literal, Optional, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from . import _arrays
from ._handle import Owned
from ._native import ffi, lib
from .enums import Feature, Lobe
from .errors import InvalidTableError, check, check_batch
from .model import want_lobes

if TYPE_CHECKING:
    from .model import Model

_DESC = "marschner_table_desc_t"
_INFO = "marschner_table_info_t"
_CHANNELS = lib.MARSCHNER_CHANNEL_COUNT
_LOBES = lib.MARSCHNER_LOBE_COUNT
_LOBE_FEATURE = {Lobe.R: Feature.R, Lobe.TT: Feature.TT, Lobe.TRT: Feature.TRT}
# The desc's fields after `size` and `lobes`, with their kinds.
_COUNTS = ("theta_d_count", "phi_count", "max_count")
_REALS = ("theta_d_min", "theta_d_max", "tolerance", "floor")
_LOBE_NAMES = ", ".join(lobe.name for lobe in Lobe)
# table.h's limits on the counts.
_AXIS_LIMIT = 65537
_NODE_LIMIT = 1 << 24

Array = npt.NDArray[np.float64]
LobeLike = Union[Lobe, str]


def _lobe(value: object) -> Lobe:
    if isinstance(value, Lobe):
        return value
    if isinstance(value, str):
        try:
            return Lobe[value.upper()]
        except KeyError:
            raise ValueError(f"no lobe {value!r}; the lobes are {_LOBE_NAMES}") from None
    raise TypeError(f"a lobe is a Lobe or its name ({_LOBE_NAMES}), got {value!r}")


def _lobe_bits(lobes: object) -> int:
    """The MARSCHNER_FEATURE_* bits of `lobes`: an iterable of Lobe members or names,
    or one name."""
    if isinstance(lobes, str):
        if lobes.upper() not in Lobe.__members__:
            raise ValueError(f"lobes takes lobes, Lobe members or their names {_LOBE_NAMES} "
                             f"(as a list: [\"R\", \"TT\"]), got {lobes!r}")
        return int(_LOBE_FEATURE[Lobe[lobes.upper()]])
    if isinstance(lobes, (int, Lobe)) or not isinstance(lobes, Iterable):
        raise TypeError(f"lobes takes an iterable of lobes, Lobe members or their names "
                        f"{_LOBE_NAMES}, got {lobes!r}")
    bits = 0
    for lobe in lobes:
        bits |= int(_LOBE_FEATURE[_lobe(lobe)])
    return bits


@dataclasses.dataclass(frozen=True)
class TableInfo:
    """What a table holds (marschner_table_info_t); per-lobe tuples are indexed
    by Lobe (R, TT, TRT), 0 for a lobe not tabulated."""

    lobes: Tuple[Lobe, ...]           # the tabulated lobes
    theta_d_count: Tuple[int, ...]    # nodes along |theta_d| per lobe
    phi_count: Tuple[int, ...]        # nodes along |phi| over [0, pi] per lobe
    theta_d_min: float                # radians
    theta_d_max: float
    memory: int                       # bytes of the planes (32-bit floats)
    probe_error: Tuple[float, ...]    # largest probed |N_table - N| / max(N, floor N_max)
    node_max: Tuple[float, ...]       # N_max per lobe, 1/rad


class Table(Owned):
    """The table of `model` (a Model; the table keeps its own copy of it).

    Keywords (None keeps marschner_table_desc_init's value): lobes, an iterable of
    Lobe members or their names (R, TT, TRT), every lobe by default; each must be
    on in the model. theta_d_count and phi_count, the nodes per axis (both 0:
    chosen from tolerance and floor); theta_d_min, theta_d_max, the |theta_d|
    range in radians within [0, pi/2]; tolerance (> 0, relative), floor (in
    [0, 1), relative to each lobe's largest value), max_count (>= 2).
    InvalidTableError (naming the field), TableUnsupportedError (Kajiya-Kay or
    elliptical model) or TableToleranceError as table.h says."""

    _kind = "Table"

    def __init__(self, model: "Model", *, lobes: Optional[Iterable[LobeLike]] = None,
                 theta_d_count: Optional[int] = None, phi_count: Optional[int] = None,
                 theta_d_min: Optional[float] = None, theta_d_max: Optional[float] = None,
                 tolerance: Optional[float] = None, floor: Optional[float] = None,
                 max_count: Optional[int] = None) -> None:
        from .model import Model
        if not isinstance(model, Model):
            raise TypeError(f"model must be a Model, got {type(model).__name__}")
        desc = {"theta_d_count": theta_d_count, "phi_count": phi_count,
                "theta_d_min": theta_d_min, "theta_d_max": theta_d_max,
                "tolerance": tolerance, "floor": floor, "max_count": max_count}
        struct = ffi.new(f"{_DESC} *")
        check(lib.marschner_table_desc_init(struct, ffi.sizeof(_DESC)),
              "marschner_table_desc_init")
        if lobes is not None:
            struct.lobes = _lobe_bits(lobes)
        for name, value in desc.items():
            if value is not None:
                _set_desc_field(struct, name, value)
        out = ffi.new("marschner_table_t **")
        handle = model._acquire()
        try:
            code = lib.marschner_table_create(handle, struct, out)
            on = int(model.params.features) if code == lib.MARSCHNER_ERROR_INVALID_TABLE else 0
        finally:
            model._release()
        if code == lib.MARSCHNER_ERROR_INVALID_TABLE:
            culprit = _desc_culprit(struct, on)
            if culprit:
                raise InvalidTableError(f"marschner_table_create: {culprit}", code=int(code),
                                        name="MARSCHNER_ERROR_INVALID_TABLE")
        check(code, "marschner_table_create")
        self._model_repr = repr(model)
        self._own(out[0], lib.marschner_table_destroy)

    @property
    def info(self) -> TableInfo:
        """The TableInfo of marschner_table_get_info."""
        info = ffi.new(f"{_INFO} *")
        info.size = ffi.sizeof(_INFO)
        check(self._call(lib.marschner_table_get_info, info), "marschner_table_get_info")
        return TableInfo(
            lobes=tuple(lobe for lobe in Lobe if info.lobes & int(_LOBE_FEATURE[lobe])),
            theta_d_count=tuple(info.theta_d_count), phi_count=tuple(info.phi_count),
            theta_d_min=info.theta_d_min, theta_d_max=info.theta_d_max,
            memory=int(info.memory), probe_error=tuple(info.probe_error),
            node_max=tuple(info.node_max))

    def plane(self, lobe: LobeLike) -> npt.NDArray[np.float32]:
        """The tabulated N_p of `lobe` (a Lobe or its name) in 1/rad, float32 of
        shape (theta_d_count, phi_count, channels), channels 1 for R and 3 for
        TT and TRT; node (i, j) is at |theta_d| = theta_d_min + (theta_d_max -
        theta_d_min) i / (theta_d_count - 1) and |phi| = pi j / (phi_count - 1).
        InvalidTableError for a lobe not tabulated."""
        lobe = _lobe(lobe)
        info = self.info
        rows, cols = info.theta_d_count[lobe], info.phi_count[lobe]
        channels = 1 if lobe == Lobe.R else _CHANNELS
        out = np.empty((rows, cols, channels), dtype=np.float32)
        # A zero-size buffer still needs a valid pointer for the error path.
        buffer = ffi.from_buffer("float[]", out if out.size else np.empty(1, np.float32),
                                 require_writable=True)
        check(self._call(lib.marschner_table_get, int(lobe), buffer, out.size),
              "marschner_table_get")
        return out

    @overload
    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: Literal[False] = False) -> Array:
        ...

    @overload
    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: Literal[True]) -> Tuple[Array, Array]:
        ...

    @overload
    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: bool) -> Union[Array, Tuple[Array, Array]]:
        ...

    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: bool = False) -> Union[Array, Tuple[Array, Array]]:
        """S (1/sr) as Model.eval_angles, with each tabulated N_p interpolated:
        angles in radians broadcast to a shape B; rgb of shape B + (3,), with
        lobes=True the pair (rgb, lobes), lobes B + (3, 3). OutsideTableError
        where |theta_d| is outside the table's range."""
        lobes = want_lobes(lobes)
        shape, flats = _arrays.angle_inputs((theta_i, phi_i, theta_r, phi_r))
        n = int(np.prod(shape, dtype=np.int64))
        rgb = np.empty(shape + (_CHANNELS,))
        lobes_arr: Optional[Array] = np.empty(shape + (_LOBES, _CHANNELS)) if lobes else None
        ins = _arrays.angle_buffers(flats, n)
        rgb_buffer = _arrays.double_buffer("rgb", rgb.reshape(-1), n * _CHANNELS, True)
        lobes_buffer = ffi.NULL
        if lobes_arr is not None:
            lobes_buffer = _arrays.double_buffer("lobes", lobes_arr.reshape(-1),
                                                 n * _LOBES * _CHANNELS, True)
        code = self._call(lib.marschner_table_eval_angles_batch, n, *ins, rgb_buffer,
                          lobes_buffer)

        def locate() -> Tuple[int, int]:
            index = ffi.new("size_t *")
            found = self._call(lib.marschner_table_check_angles_batch, n, *ins, index)
            return int(found), int(index[0])

        check_batch(code, "marschner_table_eval_angles_batch", locate, shape)
        if lobes_arr is not None:
            return rgb, lobes_arr
        return rgb

    def __repr__(self) -> str:
        if self.closed:
            return f"<marschner.Table closed, of {self._model_repr}>"
        info = self.info
        grids = ", ".join(f"{lobe.name} {info.theta_d_count[lobe]}x{info.phi_count[lobe]}"
                          for lobe in info.lobes)
        return (f"<marschner.Table {grids or 'no lobe'} over |theta_d| in "
                f"[{info.theta_d_min:.4g}, {info.theta_d_max:.4g}] rad, probe error "
                f"{max(info.probe_error):.3g}, of {self._model_repr}>")


def _desc_culprit(struct: Any, model_features: int) -> Optional[str]:
    """Which field of the desc the library refuses (its code says only
    INVALID_TABLE), with its value and unit: table.h's bounds."""
    counts = (struct.theta_d_count, struct.phi_count)
    lobes = int(struct.lobes)
    known = sum(int(f) for f in _LOBE_FEATURE.values())
    if lobes == 0 or lobes & ~known:
        return f"lobes = {lobes:#x}: give one or more of {_LOBE_NAMES}"
    off = [lobe.name for lobe, bit in _LOBE_FEATURE.items()
           if lobes & int(bit) and not model_features & int(bit)]
    if off:
        return f"lobes: {', '.join(off)} is off in the model's features"
    if (counts[0] == 0) != (counts[1] == 0):
        return (f"theta_d_count = {counts[0]}, phi_count = {counts[1]}: give both (each "
                ">= 2) or neither (0: chosen from the tolerance)")
    for name, count in zip(("theta_d_count", "phi_count"), counts):
        if count == 1:
            return f"{name} = 1: a grid needs at least 2 nodes along each axis"
    low, high = struct.theta_d_min, struct.theta_d_max
    if not (0.0 <= low < high <= math.pi / 2):
        hint = (f" (if those are degrees: ({math.radians(low):.4g}, {math.radians(high):.4g}) "
                "radians)" if max(abs(low), abs(high)) > math.pi / 2 and
                all(math.isfinite(x) for x in (low, high)) else "")
        return (f"theta_d_min, theta_d_max = ({low:g}, {high:g}): radians with "
                f"0 <= min < max <= pi/2{hint}")
    if not (0.0 < struct.tolerance < math.inf):
        return f"tolerance = {struct.tolerance!r} must be > 0 and finite"
    if not (0.0 <= struct.floor < 1.0):
        return f"floor = {struct.floor!r} must be in [0, 1)"
    if not 2 <= struct.max_count <= _AXIS_LIMIT:
        return f"max_count = {struct.max_count} must be in [2, {_AXIS_LIMIT}]"
    for name, count in zip(("theta_d_count", "phi_count"), counts):
        if count > _AXIS_LIMIT:
            return f"{name} = {count} must be at most {_AXIS_LIMIT}"
    if counts[0] * counts[1] > _NODE_LIMIT:
        return (f"theta_d_count * phi_count = {counts[0] * counts[1]}: at most {_NODE_LIMIT} "
                "nodes")
    return None


def _set_desc_field(struct: Any, name: str, value: object) -> None:
    if isinstance(value, bool):
        raise TypeError(f"{name} takes a number, got a bool")
    if name in _COUNTS:
        if not isinstance(value, numbers.Integral):
            raise TypeError(f"{name} takes an integer, got {value!r}")
        count = int(value)
        if not 0 <= count < 2**32:
            raise ValueError(f"{name} must be in [0, 2**32), got {count}")
        setattr(struct, name, count)
    elif name in _REALS:
        if not isinstance(value, numbers.Real):
            raise TypeError(f"{name} takes a real number, got {value!r}")
        setattr(struct, name, float(value))
    else:
        raise TypeError(f"unknown table field {name!r}; the fields are lobes, "
                        f"{', '.join(_COUNTS + _REALS)}")


