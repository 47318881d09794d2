"""libmarschner from Python: the Marschner et al. 2003 hair BCSDF over numpy arrays.

    import numpy as np, marschner
    with marschner.Model(eta=1.55, sigma_a=(0.4, 0.7, 1.3)) as model:
        rgb = model.eval_angles(np.radians(20), 0.0, np.radians(-10),
                                np.radians(np.linspace(-180, 180, 361)))

Pictures (plots of the lobes, a preview render of a hair swatch) are in
marschner.pictures; `python -m marschner plot|render --help` makes them from a shell.
"""

from ._bundled import BUNDLED_LIBRARY  # first: before the extension loads a library
from ._library import ABI_VERSION, HEADER_VERSION, LIBRARY_VERSION, LIBRARY_VERSION_STRING
from .enums import Azimuthal, Channel, Feature, GlintMode, Kind, Lobe, Longitudinal, Param
from .errors import (
    InvalidAlphaError,
    InvalidAngleError,
    InvalidAzimuthalError,
    InvalidBetaError,
    InvalidDirectionError,
    InvalidEccentricityError,
    InvalidEtaError,
    InvalidFeaturesError,
    InvalidFrameError,
    InvalidGlintFadeError,
    InvalidGlintModeError,
    InvalidGlintLimitError,
    InvalidGlintScaleError,
    InvalidGlintWidthError,
    InvalidKajiyaKayError,
    InvalidKindError,
    InvalidLongitudinalError,
    InvalidMelaninError,
    InvalidSceneError,
    InvalidTableError,
    InvalidParameterError,
    InvalidSigmaAError,
    LibraryVersionError,
    MarschnerError,
    MarschnerInputError,
    NullArgumentError,
    OutOfMemoryError,
    OutsideSceneError,
    OutsideTableError,
    StructSizeError,
    TableToleranceError,
    TableUnsupportedError,
    UnknownResultError,
    UnsupportedOptionError,
    InvalidUniformError,
)
from .model import Model
from .params import Params, sigma_a_from_melanin
from .plan import Plan, PlanInfo
from .table import Table, TableInfo
from .tablefile import SampleTable, TableFileError, read_table, write_table

from ._version import __version__

LOBES = tuple(lobe.name for lobe in Lobe)
CHANNELS = tuple(channel.name for channel in Channel)


def library_version() -> str:
    """The loaded library's version string, such as "1.3.0" (marschner_version_string);
    a wheel's own library reports the package's __version__."""
    return LIBRARY_VERSION_STRING


__all__ = [
    "ABI_VERSION", "HEADER_VERSION", "LIBRARY_VERSION", "LIBRARY_VERSION_STRING",
    "LOBES", "CHANNELS", "Model", "Params", "library_version", "sigma_a_from_melanin",
    "Kind", "Azimuthal", "Lobe", "Channel", "Longitudinal", "GlintMode",
    "MarschnerError", "MarschnerInputError", "NullArgumentError", "StructSizeError",
    "OutOfMemoryError", "InvalidParameterError", "InvalidEtaError", "InvalidSigmaAError",
    "InvalidEccentricityError", "InvalidAlphaError", "InvalidBetaError",
    "InvalidGlintScaleError", "InvalidGlintWidthError", "InvalidGlintFadeError",
    "InvalidGlintLimitError", "InvalidAngleError", "InvalidDirectionError",
    "InvalidFrameError", "InvalidKindError", "InvalidAzimuthalError",
    "InvalidKajiyaKayError", "InvalidFeaturesError", "InvalidSceneError",
    "OutsideSceneError", "InvalidTableError", "TableUnsupportedError", "TableToleranceError",
    "OutsideTableError", "UnknownResultError", "LibraryVersionError",
    "InvalidLongitudinalError", "InvalidGlintModeError", "InvalidMelaninError",
    "UnsupportedOptionError", "InvalidUniformError", "Feature", "Param", "Plan", "PlanInfo", "Table", "TableInfo",
    "SampleTable", "TableFileError", "read_table", "write_table", "__version__",
]
