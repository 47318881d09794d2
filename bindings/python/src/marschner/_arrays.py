"""numpy arrays to C double buffers, never by reinterpreting memory.

ffi.from_buffer hands C whatever bytes an array holds: a float32 array read as
double is garbage, and a strided view hands over the wrong elements. Every
input is therefore converted with np.ascontiguousarray(..., dtype=np.float64),
which copies unless the array already is C-contiguous float64, and every buffer
is checked for dtype, contiguity and length right before the call.
"""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from ._native import ffi

Shape = Tuple[int, ...]
Array = npt.NDArray[Any]

# Real dtypes converted to float64 exactly (every float16/float32 value, and
# integers up to 2**53). longdouble would be rounded, so it is refused too.
_ACCEPTED_KINDS = "fiu"


def as_real_array(name: str, value: object) -> Array:
    """`value` as an ndarray of a real dtype that float64 holds; TypeError if not."""
    if isinstance(value, np.ma.MaskedArray):
        raise TypeError(f"{name}: masked arrays are not accepted; fill or compress it first")
    array = np.asarray(value)
    kind = array.dtype.kind
    if kind not in _ACCEPTED_KINDS:
        raise TypeError(f"{name}: dtype {array.dtype} is not accepted; give real numbers "
                        "(floating point or integer)")
    if kind == "f" and array.dtype.itemsize > 8:
        raise TypeError(f"{name}: dtype {array.dtype} would be rounded to float64; "
                        "convert it explicitly if that is intended")
    return array


def broadcast_shape(names: Sequence[str], shapes: Sequence[Shape]) -> Shape:
    """np.broadcast_shapes with an error that names the arguments."""
    try:
        return np.broadcast_shapes(*shapes)
    except ValueError:
        described = ", ".join(f"{n} {s}" for n, s in zip(names, shapes))
        raise ValueError(f"shapes do not broadcast: {described}") from None


def flat_float64(array: Array, shape: Shape) -> npt.NDArray[np.float64]:
    """`array` broadcast to `shape`, as a new or existing C-contiguous float64
    array, flattened."""
    if array.shape != tuple(shape):
        array = np.broadcast_to(array, shape)
    return np.ascontiguousarray(array, dtype=np.float64).reshape(-1)


def check_output(name: str, out: object, shape: Shape) -> npt.NDArray[np.float64]:
    """Checks a caller's output array; returns it flattened (a view)."""
    if not isinstance(out, np.ndarray):
        raise TypeError(f"{name} must be a numpy.ndarray, got {type(out).__name__}")
    if out.dtype != np.float64:
        raise TypeError(f"{name} must have dtype float64, got {out.dtype}")
    if out.shape != tuple(shape):
        raise ValueError(f"{name} must have shape {tuple(shape)}, got {out.shape}")
    if not out.flags.c_contiguous:
        raise ValueError(f"{name} must be C-contiguous")
    if not out.flags.writeable:
        raise ValueError(f"{name} is read-only")
    return out.reshape(-1)


def double_buffer(name: str, flat: Array, count: int, writable: bool = False) -> Any:
    """A `double *` onto `flat` after checking that it holds exactly `count`
    C-contiguous float64 values."""
    if flat.dtype != np.float64 or not flat.flags.c_contiguous or flat.size != count:
        raise AssertionError(f"{name}: internal buffer is {flat.dtype}, "
                             f"contiguous={flat.flags.c_contiguous}, size {flat.size} "
                             f"for {count}")
    return ffi.from_buffer("double[]", flat, require_writable=writable)


ANGLE_NAMES = ("theta_i", "phi_i", "theta_r", "phi_r")


def angle_inputs(values: Sequence[npt.ArrayLike]
                 ) -> Tuple[Shape, List[npt.NDArray[np.float64]]]:
    """The four angle arguments (theta_i, phi_i, theta_r, phi_r) broadcast
    together: (shape B, four flat C-contiguous float64 arrays of B's size)."""
    inputs = [as_real_array(n, x) for n, x in zip(ANGLE_NAMES, values)]
    shape = broadcast_shape(ANGLE_NAMES, [a.shape for a in inputs])
    return shape, [flat_float64(a, shape) for a in inputs]


def angle_buffers(flats: Sequence[Array], n: int) -> List[Any]:
    """`double *` onto each of angle_inputs' arrays."""
    return [double_buffer(name, f, n) for name, f in zip(ANGLE_NAMES, flats)]


def vector_inputs(named: Sequence[Tuple[str, Optional[npt.ArrayLike], int]]
                  ) -> Tuple[Shape, List[str], List[npt.NDArray[np.float64]], List[int]]:
    """Arguments of shape (..., k), as (name, value, k) triples (value None is left
    out), broadcast over their leading shapes: (shape B, names, flat C-contiguous
    float64 arrays of B's size times k, and the k of each)."""
    named = [(n, x, k) for n, x, k in named if x is not None]
    arrays = [as_real_array(n, x) for n, x, _ in named]
    for (n, _, k), a in zip(named, arrays):
        if a.ndim == 0 or a.shape[-1] != k:
            raise ValueError(f"{n} must have shape (..., {k}), got {a.shape}")
    names = [n for n, _, _ in named]
    shape = broadcast_shape(names, [a.shape[:-1] for a in arrays])
    flats = [flat_float64(a, shape + (k,)) for (_, _, k), a in zip(named, arrays)]
    return shape, names, flats, [k for _, _, k in named]
