"""Table: N_p of a circular fiber tabulated over (|theta_d|, |phi|), S evaluated
with N_p interpolated bilinearly (table.h, docs/tables-baked.md; since 1.2).

    with marschner.Model() as model, marschner.Table(model, tolerance=1e-3) as table:
        rgb = table.eval_angles(theta_i, phi_i, theta_r, phi_r)
        n_tt = table.plane("TT")     # float32, (theta_d_count, phi_count, 3), 1/rad
"""

import dataclasses
import numbers
from typing import Tuple

import numpy as np

from . import _arrays
from ._handle import Owned
from ._native import ffi, lib
from .enums import Feature, Lobe
from .errors import check, check_batch

_DESC = "marschner_table_desc_t"
_INFO = "marschner_table_info_t"
_CHANNELS = lib.MARSCHNER_CHANNEL_COUNT
_LOBES = lib.MARSCHNER_LOBE_COUNT
_LOBE_FEATURE = {Lobe.R: Feature.R, Lobe.TT: Feature.TT, Lobe.TRT: Feature.TRT}
# The desc's fields after `size` and `lobes`, with their kinds.
_COUNTS = ("theta_d_count", "phi_count", "max_count")
_REALS = ("theta_d_min", "theta_d_max", "tolerance", "floor")


def _lobe(value):
    if isinstance(value, str):
        try:
            return Lobe[value.upper()]
        except KeyError:
            raise ValueError(f"no lobe {value!r}; the lobes are R, TT, TRT") from None
    if isinstance(value, Lobe):
        return value
    raise TypeError(f"a lobe is a Lobe or its name, got {value!r}")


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

    Keywords (each defaults to marschner_table_desc_init's value): lobes, an
    iterable of Lobe or names ("R", "TT", "TRT"), every lobe by default; each
    must be on in the model. theta_d_count and phi_count, the nodes per axis
    (both 0: chosen from tolerance and floor); theta_d_min, theta_d_max, the
    |theta_d| range in radians within [0, pi/2]; tolerance (> 0, relative),
    floor (in [0, 1), relative to each lobe's largest value), max_count.
    InvalidTableError, TableUnsupportedError (Kajiya-Kay or elliptical model)
    or TableToleranceError as table.h says."""

    _kind = "Table"

    def __init__(self, model, *, lobes=None, **desc):
        from .model import Model
        if not isinstance(model, Model):
            raise TypeError(f"model must be a Model, got {type(model).__name__}")
        struct = ffi.new(f"{_DESC} *")
        check(lib.marschner_table_desc_init(struct, ffi.sizeof(_DESC)),
              "marschner_table_desc_init")
        if lobes is not None:
            if isinstance(lobes, (str, int)):
                raise TypeError("lobes takes an iterable of Lobe or names")
            struct.lobes = 0
            for lobe in lobes:
                struct.lobes |= int(_LOBE_FEATURE[_lobe(lobe)])
        for name, value in desc.items():
            _set_desc_field(struct, name, value)
        out = ffi.new("marschner_table_t **")
        handle = model._acquire()
        try:
            code = lib.marschner_table_create(handle, struct, out)
        finally:
            model._release()
        check(code, "marschner_table_create")
        self._own(out[0], lib.marschner_table_destroy)

    @property
    def info(self):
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

    def plane(self, lobe: "Lobe | str") -> np.ndarray:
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

    def eval_angles(self, theta_i, phi_i, theta_r, phi_r, *, lobes=False):
        """S (1/sr) as Model.eval_angles, with each tabulated N_p interpolated:
        angles in radians broadcast to a shape B; rgb of shape B + (3,), with
        lobes=True the pair (rgb, lobes), lobes B + (3, 3). OutsideTableError
        where |theta_d| is outside the table's range."""
        shape, flats = _arrays.angle_inputs((theta_i, phi_i, theta_r, phi_r))
        n = int(np.prod(shape, dtype=np.int64))
        rgb = np.empty(shape + (_CHANNELS,))
        lobes_arr = np.empty(shape + (_LOBES, _CHANNELS)) if lobes else None
        ins = _arrays.angle_buffers(flats, n)
        rgb_buffer = _arrays.double_buffer("rgb", rgb.reshape(-1), n * _CHANNELS, True)
        lobes_buffer = ffi.NULL
        if lobes:
            lobes_buffer = _arrays.double_buffer("lobes", lobes_arr.reshape(-1),
                                                 n * _LOBES * _CHANNELS, True)
        code = self._call(lib.marschner_table_eval_angles_batch, n, *ins, rgb_buffer,
                          lobes_buffer)

        def locate():
            index = ffi.new("size_t *")
            found = self._call(lib.marschner_table_check_angles_batch, n, *ins, index)
            return found, index[0]

        check_batch(code, "marschner_table_eval_angles_batch", locate, shape)
        return (rgb, lobes_arr) if lobes else rgb

    def __repr__(self):
        return f"<marschner.Table {'closed' if self.closed else 'open'}>"


def _set_desc_field(struct, name, value):
    if isinstance(value, bool):
        raise TypeError(f"{name} takes a number, got a bool")
    if name in _COUNTS:
        if not isinstance(value, numbers.Integral):
            raise TypeError(f"{name} takes an integer, got {value!r}")
        if not 0 <= value < 2**32:
            raise ValueError(f"{name} must be in [0, 2**32), got {value}")
        setattr(struct, name, int(value))
    elif name in _REALS:
        if not isinstance(value, numbers.Real):
            raise TypeError(f"{name} takes a real number, got {value!r}")
        setattr(struct, name, float(value))
    else:
        raise TypeError(f"unknown table field {name!r}; the fields are lobes, "
                        f"{', '.join(_COUNTS + _REALS)}")


