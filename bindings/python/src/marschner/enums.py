"""The header's enums as IntEnums, their values taken from the compiled module
(so from the header), never written out here."""

import enum

from ._native import ffi


def _from_header(name, c_enum, prefix):
    members = {key[len(prefix):]: value
               for key, value in sorted(ffi.typeof(c_enum).relements.items(),
                                        key=lambda item: item[1])
               if key.startswith(prefix) and not key.endswith("_COUNT")}
    return enum.IntEnum(name, members, module=__name__)


Kind = _from_header("Kind", "enum marschner_kind", "MARSCHNER_KIND_")
Kind.__doc__ = "Which model to evaluate: MARSCHNER (2003) or KAJIYA_KAY (1989)."
Azimuthal = _from_header("Azimuthal", "enum marschner_azimuthal", "MARSCHNER_AZIMUTHAL_")
Azimuthal.__doc__ = ("How the Marschner kind finds exit paths: CUBIC (the paper's "
                     "cubic, closed form) or EXACT (exact Snell, numerical roots).")
Lobe = _from_header("Lobe", "enum marschner_lobe", "MARSCHNER_LOBE_")
Lobe.__doc__ = "Lobe indices of the per-lobe arrays: R, TT, TRT."
Channel = _from_header("Channel", "enum marschner_channel", "MARSCHNER_CHANNEL_")
Channel.__doc__ = "Colour channels: R, G, B."

Longitudinal = _from_header("Longitudinal", "enum marschner_longitudinal",
                            "MARSCHNER_LONGITUDINAL_")
Longitudinal.__doc__ = ("The longitudinal function M_p: GAUSSIAN (the paper's) or DEON "
                        "(d'Eon et al. 2011, energy-conserving).")
GlintMode = _from_header("GlintMode", "enum marschner_glint_mode", "MARSCHNER_GLINT_")
GlintMode.__doc__ = ("How the TRT glint's height is set: SCALE (k_G, the paper's) or "
                     "CONSERVE (adds back the power the caustic's suppression removes).")

# Params fields that hold one of these enums (int32_t in the struct).
FIELD_ENUMS = {"kind": Kind, "azimuthal": Azimuthal, "longitudinal": Longitudinal,
               "glint_mode": GlintMode}

Param = _from_header("Param", "enum marschner_param", "MARSCHNER_PARAM_")
Param.__doc__ = ("The parameters of a gradient, in marschner_params_t's order: the index "
                 "of the last axis of Model.gradient's result (since 1.2).")


def _feature_flags():
    members = {key[len("MARSCHNER_FEATURE_"):]: value
               for key, value in ffi.typeof("enum marschner_feature").relements.items()}
    return enum.IntFlag("Feature", members, module=__name__)


Feature = _feature_flags()
Feature.__doc__ = ("The bits of Params.features: R, TT, TRT, GLINTS, ECCENTRICITY, ALL "
                   "(the default), RESIDUAL (since 1.3) and ALL_1_3.")
