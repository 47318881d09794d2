"""Exceptions: every libmarschner result code has its own class.

MarschnerError is the family. Errors caused by a wrong input (a parameter, an
angle, a direction, a frame, a NULL pointer) also derive from ValueError, so
`except ValueError` catches them as it catches any bad value in Python. The
message is the library's own (marschner_result_message).
"""

from __future__ import annotations

from typing import Callable, Dict, Iterator, Optional, Sequence, Tuple, Type

from ._native import ffi, lib


class MarschnerError(Exception):
    """An error reported by libmarschner, or raised on its behalf.

    `code` is the library's result code (None for errors the library did not
    return, such as a version mismatch) and `name` its C name. `index` is, for
    a batch refused over one bad item, that item's index into the inputs'
    broadcast shape (a tuple; the first bad item in C order), else None."""

    def __init__(self, message: str, code: Optional[int] = None, name: Optional[str] = None,
                 index: Optional[Tuple[int, ...]] = None) -> None:
        super().__init__(message)
        self.code = code
        self.name = name
        self.index = index


class MarschnerInputError(MarschnerError, ValueError):
    """An argument was wrong."""


class NullArgumentError(MarschnerInputError):
    """A required pointer was NULL."""


class StructSizeError(MarschnerError):
    """A struct's size is outside what the loaded library accepts (params.h's size
    rule)."""


class OutOfMemoryError(MarschnerError, MemoryError):
    """The library could not allocate."""


class InvalidParameterError(MarschnerInputError):
    """A field of the parameters is out of its range."""


class InvalidEtaError(InvalidParameterError):
    """eta, the index of refraction."""


class InvalidSigmaAError(InvalidParameterError):
    """sigma_a, the absorption per channel."""


class InvalidEccentricityError(InvalidParameterError):
    """a, the eccentricity of the cross section."""


class InvalidAlphaError(InvalidParameterError):
    """alpha, a lobe's longitudinal shift."""


class InvalidBetaError(InvalidParameterError):
    """beta, a lobe's longitudinal width."""


class InvalidGlintScaleError(InvalidParameterError):
    """k_G, the glint scale."""


class InvalidGlintWidthError(InvalidParameterError):
    """w_c, the glint width."""


class InvalidGlintFadeError(InvalidParameterError):
    """d_eta', the glint fade range."""


class InvalidGlintLimitError(InvalidParameterError):
    """dh_M, the glint intensity limit."""


class InvalidKindError(InvalidParameterError):
    """kind, which model to evaluate (since 1.1)."""


class InvalidAzimuthalError(InvalidParameterError):
    """azimuthal, how the Marschner kind finds exit paths (since 1.1)."""


class InvalidKajiyaKayError(InvalidParameterError):
    """A Kajiya-Kay coefficient or exponent (since 1.1)."""


class InvalidFeaturesError(InvalidParameterError):
    """features has a bit its struct's release does not define (since 1.2)."""


class InvalidLongitudinalError(InvalidParameterError):
    """longitudinal is not a Longitudinal (since 1.3)."""


class InvalidGlintModeError(InvalidParameterError):
    """glint_mode is not a GlintMode (since 1.3)."""


class InvalidMelaninError(MarschnerInputError):
    """A melanin concentration is negative or not finite (since 1.3)."""


class UnsupportedOptionError(MarschnerInputError):
    """The call cannot serve an option the model uses (since 1.3)."""


class InvalidUniformError(MarschnerInputError):
    """A sampling uniform is NaN or outside [0, 1) (since 1.3)."""


class InvalidSceneError(MarschnerInputError):
    """A scene range is NaN, reversed or out of range, or its tolerance or floor
    is wrong (since 1.2)."""


class OutsideSceneError(MarschnerInputError):
    """Parameters outside a plan's scene (since 1.2)."""


class InvalidTableError(MarschnerInputError):
    """A table description is wrong, or a table has no such lobe (since 1.2)."""


class TableUnsupportedError(MarschnerInputError):
    """Tables are made of circular fibers of the Marschner kind only, without the residual lobe (since 1.2; the residual since 1.3)."""


class TableToleranceError(MarschnerError):
    """A table's tolerance needs more nodes than its max_count allows (since 1.2)."""


class OutsideTableError(MarschnerInputError):
    """A direction pair's |theta_d| lies outside a table's range (since 1.2)."""


class InvalidAngleError(MarschnerInputError):
    """An angle is not finite, or a theta is outside [-pi/2, pi/2]."""


class InvalidDirectionError(MarschnerInputError):
    """A direction is not finite or has zero length."""


class InvalidFrameError(MarschnerInputError):
    """The tangent or the v axis cannot make a fiber frame."""


class UnknownResultError(MarschnerError):
    """A result code this package does not know (a newer library)."""


class LibraryVersionError(MarschnerError, ImportError):
    """The loaded library's major version differs from the header's."""


# C name of every result code -> its class. tests/test_errors.py checks that
# every code of the header's enum is here.
ERROR_CLASSES: Dict[str, Type[MarschnerError]] = {
    "MARSCHNER_ERROR_NULL_ARGUMENT": NullArgumentError,
    "MARSCHNER_ERROR_STRUCT_SIZE": StructSizeError,
    "MARSCHNER_ERROR_OUT_OF_MEMORY": OutOfMemoryError,
    "MARSCHNER_ERROR_INVALID_ETA": InvalidEtaError,
    "MARSCHNER_ERROR_INVALID_SIGMA_A": InvalidSigmaAError,
    "MARSCHNER_ERROR_INVALID_ECCENTRICITY": InvalidEccentricityError,
    "MARSCHNER_ERROR_INVALID_ALPHA": InvalidAlphaError,
    "MARSCHNER_ERROR_INVALID_BETA": InvalidBetaError,
    "MARSCHNER_ERROR_INVALID_GLINT_SCALE": InvalidGlintScaleError,
    "MARSCHNER_ERROR_INVALID_GLINT_WIDTH": InvalidGlintWidthError,
    "MARSCHNER_ERROR_INVALID_GLINT_FADE": InvalidGlintFadeError,
    "MARSCHNER_ERROR_INVALID_GLINT_LIMIT": InvalidGlintLimitError,
    "MARSCHNER_ERROR_INVALID_ANGLE": InvalidAngleError,
    "MARSCHNER_ERROR_INVALID_DIRECTION": InvalidDirectionError,
    "MARSCHNER_ERROR_INVALID_FRAME": InvalidFrameError,
    "MARSCHNER_ERROR_INVALID_KIND": InvalidKindError,
    "MARSCHNER_ERROR_INVALID_AZIMUTHAL": InvalidAzimuthalError,
    "MARSCHNER_ERROR_INVALID_KAJIYA_KAY": InvalidKajiyaKayError,
    "MARSCHNER_ERROR_INVALID_FEATURES": InvalidFeaturesError,
    "MARSCHNER_ERROR_INVALID_SCENE": InvalidSceneError,
    "MARSCHNER_ERROR_OUTSIDE_SCENE": OutsideSceneError,
    "MARSCHNER_ERROR_INVALID_TABLE": InvalidTableError,
    "MARSCHNER_ERROR_TABLE_UNSUPPORTED": TableUnsupportedError,
    "MARSCHNER_ERROR_TABLE_TOLERANCE": TableToleranceError,
    "MARSCHNER_ERROR_OUTSIDE_TABLE": OutsideTableError,
    "MARSCHNER_ERROR_INVALID_LONGITUDINAL": InvalidLongitudinalError,
    "MARSCHNER_ERROR_INVALID_GLINT_MODE": InvalidGlintModeError,
    "MARSCHNER_ERROR_INVALID_MELANIN": InvalidMelaninError,
    "MARSCHNER_ERROR_UNSUPPORTED_OPTION": UnsupportedOptionError,
    "MARSCHNER_ERROR_INVALID_UNIFORM": InvalidUniformError,
}

_SUCCESS = lib.MARSCHNER_SUCCESS


def result_codes() -> Dict[str, int]:
    """{C name: value} of every result code in the header the module was built with."""
    return dict(ffi.typeof("enum marschner_result_code").relements)


def error_for(code: int, context: Optional[str] = None) -> MarschnerError:
    """The exception for a non-success result code, with the library's message
    (prefixed by `context`, such as the call, when given)."""
    name = ffi.string(lib.marschner_result_name(code)).decode("ascii")
    message = ffi.string(lib.marschner_result_message(code)).decode("utf-8")
    if context:
        message = f"{context}: {message}"
    cls = ERROR_CLASSES.get(name, UnknownResultError)
    return cls(message, code=int(code), name=name)


def check(code: int, context: Optional[str] = None) -> None:
    """Raises the exception for `code` unless it is MARSCHNER_SUCCESS."""
    if code != _SUCCESS:
        raise error_for(code, context)


def check_batch(code: int, context: str, locate: Callable[[], Tuple[int, int]],
                shape: Sequence[int]) -> None:
    """As check, for a batch call: on an error, `locate()` runs the library's
    checker over the same inputs and returns (code, flat index); an index below
    the batch's size names the first bad item, which goes into the message and
    the exception's `index` (as an index into `shape`)."""
    if code == _SUCCESS:
        return
    n = 1
    for extent in shape:
        n *= extent
    found, flat = locate()
    if found != code or flat >= n:
        raise error_for(code, context)
    index = tuple(int(k) for k in _unravel(flat, shape))
    error = error_for(code, f"{context}: item {index}" if shape else context)
    error.index = index
    raise error


def _unravel(flat: int, shape: Sequence[int]) -> Iterator[int]:
    """The C-order index into `shape` of flat position `flat`."""
    index: list[int] = []
    for extent in reversed(shape):
        flat, k = divmod(flat, extent)
        index.append(k)
    return reversed(index)
