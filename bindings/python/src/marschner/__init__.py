"""libmarschner from Python: the Marschner et al. 2003 hair BCSDF over numpy arrays.

    import numpy as np, marschner
    with marschner.Model(eta=1.55, sigma_a=(0.4, 0.7, 1.3)) as model:
        rgb = model.eval_angles(np.radians(20), 0.0, np.radians(-10),
                                np.radians(np.linspace(-180, 180, 361)))

Pictures (plots of the lobes, a preview render of a hair swatch) are in
marschner.pictures; `python -m marschner plot|render --help` makes them from a shell.
"""

from ._library import ABI_VERSION, HEADER_VERSION, LIBRARY_VERSION, LIBRARY_VERSION_STRING
from .errors import (
    InvalidAlphaError,
    InvalidAngleError,
    InvalidBetaError,
    InvalidDirectionError,
    InvalidEccentricityError,
    InvalidEtaError,
    InvalidFrameError,
    InvalidGlintFadeError,
    InvalidGlintLimitError,
    InvalidGlintScaleError,
    InvalidGlintWidthError,
    InvalidParameterError,
    InvalidSigmaAError,
    LibraryVersionError,
    MarschnerError,
    MarschnerInputError,
    NullArgumentError,
    OutOfMemoryError,
    StructSizeError,
    UnknownResultError,
)
from .model import Model
from .params import Params

__version__ = "1.0.0"

LOBES = ("R", "TT", "TRT")
CHANNELS = ("R", "G", "B")


def library_version():
    """The loaded library's version string, such as "1.0.0"."""
    return LIBRARY_VERSION_STRING


__all__ = [
    "ABI_VERSION", "HEADER_VERSION", "LIBRARY_VERSION", "LIBRARY_VERSION_STRING",
    "LOBES", "CHANNELS", "Model", "Params", "library_version",
    "MarschnerError", "MarschnerInputError", "NullArgumentError", "StructSizeError",
    "OutOfMemoryError", "InvalidParameterError", "InvalidEtaError", "InvalidSigmaAError",
    "InvalidEccentricityError", "InvalidAlphaError", "InvalidBetaError",
    "InvalidGlintScaleError", "InvalidGlintWidthError", "InvalidGlintFadeError",
    "InvalidGlintLimitError", "InvalidAngleError", "InvalidDirectionError",
    "InvalidFrameError", "UnknownResultError", "LibraryVersionError",
]
