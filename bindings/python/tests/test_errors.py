"""Every result code of the header has its own exception class, with the
library's own message and name (reference: marschner_result_message and
marschner_result_name called through ctypes), and input errors are ValueErrors."""

import math

import numpy as np
import pytest

import marschner
from marschner import errors
from marschner._native import ffi, lib
import c_reference

INPUT_ERRORS = {
    "MARSCHNER_ERROR_NULL_ARGUMENT", "MARSCHNER_ERROR_INVALID_ETA",
    "MARSCHNER_ERROR_INVALID_SIGMA_A", "MARSCHNER_ERROR_INVALID_ECCENTRICITY",
    "MARSCHNER_ERROR_INVALID_ALPHA", "MARSCHNER_ERROR_INVALID_BETA",
    "MARSCHNER_ERROR_INVALID_GLINT_SCALE", "MARSCHNER_ERROR_INVALID_GLINT_WIDTH",
    "MARSCHNER_ERROR_INVALID_GLINT_FADE", "MARSCHNER_ERROR_INVALID_GLINT_LIMIT",
    "MARSCHNER_ERROR_INVALID_ANGLE", "MARSCHNER_ERROR_INVALID_DIRECTION",
    "MARSCHNER_ERROR_INVALID_FRAME", "MARSCHNER_ERROR_INVALID_KIND",
    "MARSCHNER_ERROR_INVALID_AZIMUTHAL", "MARSCHNER_ERROR_INVALID_KAJIYA_KAY",
    "MARSCHNER_ERROR_INVALID_FEATURES", "MARSCHNER_ERROR_INVALID_SCENE",
    "MARSCHNER_ERROR_OUTSIDE_SCENE", "MARSCHNER_ERROR_INVALID_TABLE",
    "MARSCHNER_ERROR_TABLE_UNSUPPORTED", "MARSCHNER_ERROR_OUTSIDE_TABLE",
    "MARSCHNER_ERROR_INVALID_LONGITUDINAL", "MARSCHNER_ERROR_INVALID_GLINT_MODE",
    "MARSCHNER_ERROR_INVALID_MELANIN", "MARSCHNER_ERROR_UNSUPPORTED_OPTION",
    "MARSCHNER_ERROR_INVALID_UNIFORM",
}


def test_every_code_of_the_header_is_mapped():
    codes = errors.result_codes()
    assert codes["MARSCHNER_SUCCESS"] == 0
    assert len(codes) >= 16
    for name, code in codes.items():
        if name == "MARSCHNER_SUCCESS":
            continue
        assert name in errors.ERROR_CLASSES, f"{name} has no exception class"
        e = errors.error_for(code)
        assert type(e) is errors.ERROR_CLASSES[name]
        assert isinstance(e, marschner.MarschnerError)
        assert e.code == code and e.name == name
        assert e.name == c_reference.result_name(code)
        assert str(e) == c_reference.result_message(code)
        assert isinstance(e, ValueError) == (name in INPUT_ERRORS), name
    # Classes for codes the header no longer has would be dead.
    assert set(errors.ERROR_CLASSES) == set(codes) - {"MARSCHNER_SUCCESS"}


def test_classes_are_distinct_and_exported():
    classes = list(errors.ERROR_CLASSES.values())
    assert len(set(classes)) == len(classes)
    for cls in classes:
        assert getattr(marschner, cls.__name__) is cls


def test_out_of_memory_is_a_memory_error():
    e = errors.error_for(lib.MARSCHNER_ERROR_OUT_OF_MEMORY)
    assert isinstance(e, MemoryError) and not isinstance(e, ValueError)


def test_unknown_code():
    e = errors.error_for(9999)
    assert type(e) is marschner.UnknownResultError
    assert str(e) == c_reference.result_message(9999) == "unknown result code"
    assert e.name == "MARSCHNER_UNKNOWN_RESULT"
    assert not isinstance(e, ValueError)


def test_success_raises_nothing():
    errors.check(lib.MARSCHNER_SUCCESS)


def test_context_prefixes_the_message():
    e = errors.error_for(lib.MARSCHNER_ERROR_INVALID_ETA, "marschner_model_create")
    assert str(e) == ("marschner_model_create: "
                      + c_reference.result_message(lib.MARSCHNER_ERROR_INVALID_ETA))


# Each code raised by a real call that produces it.

def test_null_argument_from_the_library():
    with pytest.raises(marschner.NullArgumentError):
        errors.check(lib.marschner_params_validate(ffi.NULL))


def test_struct_size_from_the_library():
    struct = ffi.new("marschner_params_t *")
    with pytest.raises(marschner.StructSizeError, match="below its first released size"):
        errors.check(lib.marschner_params_init(struct, 8))
    with pytest.raises(marschner.StructSizeError):
        errors.check(lib.marschner_params_init(struct, ffi.sizeof(struct[0]) + 8))


@pytest.mark.parametrize("fields,cls", [
    ({"eta": 1.0}, marschner.InvalidEtaError),
    ({"eta": math.nan}, marschner.InvalidEtaError),
    ({"sigma_a": (0.1, -1.0, 0.1)}, marschner.InvalidSigmaAError),
    ({"eccentricity": 0.5}, marschner.InvalidEccentricityError),
    ({"alpha": (0.0, 0.0, 2.0)}, marschner.InvalidAlphaError),
    ({"beta": (0.1, 0.0, 0.1)}, marschner.InvalidBetaError),
    ({"glint_scale": -1.0}, marschner.InvalidGlintScaleError),
    ({"glint_width": math.inf}, marschner.InvalidGlintWidthError),
    ({"glint_fade": 0.0}, marschner.InvalidGlintFadeError),
    ({"glint_limit": 3.0}, marschner.InvalidGlintLimitError),
    ({"kind": 7}, marschner.InvalidKindError),
    ({"azimuthal": -1}, marschner.InvalidAzimuthalError),
    ({"kk_diffuse": (0.1, -0.1, 0.1)}, marschner.InvalidKajiyaKayError),
    ({"kk_exponent": 0.5}, marschner.InvalidKajiyaKayError),
])
def test_parameter_errors(fields, cls):
    code = c_reference.validate(**fields)
    assert code != 0
    with pytest.raises(cls) as info:
        marschner.Params(**fields)
    assert info.value.code == code
    assert str(info.value).endswith(c_reference.result_message(code))
    assert isinstance(info.value, ValueError)
    assert isinstance(info.value, marschner.InvalidParameterError)


def test_angle_error(model):
    for bad in (math.nan, math.inf, math.pi / 2 + 1e-9):
        with pytest.raises(marschner.InvalidAngleError, match="an angle is not finite"):
            model.eval_angles(bad, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError):
        model.eval_angles(0.0, math.inf, 0.0, 0.0)


def test_direction_error(model):
    with pytest.raises(marschner.InvalidDirectionError):
        model.eval_dirs([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
    with pytest.raises(marschner.InvalidDirectionError):
        model.eval_dirs([1.0, 0.0, 0.0], [math.nan, 0.0, 1.0], [0.0, 1.0, 0.0])


def test_frame_errors(model):
    with pytest.raises(marschner.InvalidFrameError):
        model.eval_dirs([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    with pytest.raises(marschner.InvalidFrameError):
        model.eval_dirs([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], v=[0.0, 2.0, 0.0])
    with marschner.Model(eccentricity=0.9) as elliptical:
        with pytest.raises(marschner.InvalidFrameError, match="v is NULL"):
            elliptical.eval_dirs([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
        rgb = elliptical.eval_dirs([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0],
                                   v=[1.0, 0.0, 0.0])
        assert np.all(np.isfinite(rgb))
