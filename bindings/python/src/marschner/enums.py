"""The header's enums as IntEnums (and the feature bits as an IntFlag), their values
taken from the compiled module (so from the header), never written out here.

The members are spelt out so that type checkers and editors know them;
tests/test_signatures.py checks that each enum has exactly the header's
enumerators.
"""

from __future__ import annotations

import enum
from typing import Dict, Type

from ._native import lib


class Kind(enum.IntEnum):
    """Which model to evaluate: MARSCHNER (2003) or KAJIYA_KAY (1989)."""

    MARSCHNER = lib.MARSCHNER_KIND_MARSCHNER
    KAJIYA_KAY = lib.MARSCHNER_KIND_KAJIYA_KAY


class Azimuthal(enum.IntEnum):
    """How the Marschner kind finds exit paths: CUBIC (the paper's cubic, closed
    form) or EXACT (exact Snell, numerical roots)."""

    CUBIC = lib.MARSCHNER_AZIMUTHAL_CUBIC
    EXACT = lib.MARSCHNER_AZIMUTHAL_EXACT


class Lobe(enum.IntEnum):
    """Lobe indices of the per-lobe arrays: R, TT, TRT."""

    R = lib.MARSCHNER_LOBE_R
    TT = lib.MARSCHNER_LOBE_TT
    TRT = lib.MARSCHNER_LOBE_TRT


class Channel(enum.IntEnum):
    """Colour channels: R, G, B."""

    R = lib.MARSCHNER_CHANNEL_R
    G = lib.MARSCHNER_CHANNEL_G
    B = lib.MARSCHNER_CHANNEL_B


class Longitudinal(enum.IntEnum):
    """The longitudinal function M_p: GAUSSIAN (the paper's) or DEON (d'Eon et al.
    2011, energy-conserving)."""

    GAUSSIAN = lib.MARSCHNER_LONGITUDINAL_GAUSSIAN
    DEON = lib.MARSCHNER_LONGITUDINAL_DEON


class GlintMode(enum.IntEnum):
    """How the TRT glint's height is set: SCALE (k_G, the paper's) or CONSERVE
    (adds back the power the caustic's suppression removes)."""

    SCALE = lib.MARSCHNER_GLINT_SCALE
    CONSERVE = lib.MARSCHNER_GLINT_CONSERVE


# Params fields that hold one of these enums (int32_t in the struct).
FIELD_ENUMS: Dict[str, Type[enum.IntEnum]] = {
    "kind": Kind, "azimuthal": Azimuthal, "longitudinal": Longitudinal,
    "glint_mode": GlintMode}


class Param(enum.IntEnum):
    """The parameters of a gradient, in marschner_params_t's order: the index of the
    last axis of Model.gradient's result (since 1.2)."""

    ETA = lib.MARSCHNER_PARAM_ETA
    SIGMA_A_R = lib.MARSCHNER_PARAM_SIGMA_A_R
    SIGMA_A_G = lib.MARSCHNER_PARAM_SIGMA_A_G
    SIGMA_A_B = lib.MARSCHNER_PARAM_SIGMA_A_B
    ECCENTRICITY = lib.MARSCHNER_PARAM_ECCENTRICITY
    ALPHA_R = lib.MARSCHNER_PARAM_ALPHA_R
    ALPHA_TT = lib.MARSCHNER_PARAM_ALPHA_TT
    ALPHA_TRT = lib.MARSCHNER_PARAM_ALPHA_TRT
    BETA_R = lib.MARSCHNER_PARAM_BETA_R
    BETA_TT = lib.MARSCHNER_PARAM_BETA_TT
    BETA_TRT = lib.MARSCHNER_PARAM_BETA_TRT
    GLINT_SCALE = lib.MARSCHNER_PARAM_GLINT_SCALE
    GLINT_WIDTH = lib.MARSCHNER_PARAM_GLINT_WIDTH
    GLINT_FADE = lib.MARSCHNER_PARAM_GLINT_FADE
    GLINT_LIMIT = lib.MARSCHNER_PARAM_GLINT_LIMIT


class Feature(enum.IntFlag):
    """The bits of Params.features: R, TT, TRT, GLINTS, ECCENTRICITY, ALL (the
    default, the 1.2 bits), RESIDUAL (since 1.3) and ALL_1_3."""

    R = lib.MARSCHNER_FEATURE_R
    TT = lib.MARSCHNER_FEATURE_TT
    TRT = lib.MARSCHNER_FEATURE_TRT
    GLINTS = lib.MARSCHNER_FEATURE_GLINTS
    ECCENTRICITY = lib.MARSCHNER_FEATURE_ECCENTRICITY
    ALL = lib.MARSCHNER_FEATURE_ALL
    RESIDUAL = lib.MARSCHNER_FEATURE_RESIDUAL
    ALL_1_3 = lib.MARSCHNER_FEATURE_ALL_1_3
