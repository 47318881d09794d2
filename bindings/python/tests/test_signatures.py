"""Real signatures, kept in step with the header: every keyword of Params, replace,
Model, Plan.model, Plan and Table is a field of the cffi struct type (which the
compiler checked against the header), in struct order, and every enum has the
header's enumerators with their values. (1.3 took **kwargs, which a type checker
cannot see: mypy --strict reported `Call to untyped function "Table"`.)"""

import enum
import inspect

import pytest

import marschner
from marschner._native import ffi
from marschner.params import FIELDS

PARAM_KEYWORDS = list(FIELDS) + ["melanin"]


def keywords(function, skip=("self",)):
    return [name for name, p in inspect.signature(function).parameters.items()
            if name not in skip]


@pytest.mark.parametrize("function,skip", [
    (marschner.Params.__init__, ("self",)),
    (marschner.Params.replace, ("self",)),
    (marschner.Model.__init__, ("self", "params")),
    (marschner.Plan.model, ("self", "params")),
])
def test_parameter_keywords_are_the_struct_fields(function, skip):
    assert keywords(function, skip) == PARAM_KEYWORDS
    for name in PARAM_KEYWORDS:
        p = inspect.signature(function).parameters[name]
        assert p.kind is inspect.Parameter.KEYWORD_ONLY and p.default is None, name
        assert p.annotation is not inspect.Parameter.empty, name


def test_params_attributes_are_annotated():
    annotated = [name for name in marschner.Params.__annotations__ if not name.startswith("_")]
    assert annotated == list(FIELDS)


def test_plan_and_table_keywords_are_their_structs_fields():
    scene = [name for name, _ in ffi.typeof("marschner_scene_t").fields if name != "size"]
    assert keywords(marschner.Plan.__init__) == scene
    desc = [name for name, _ in ffi.typeof("marschner_table_desc_t").fields if name != "size"]
    assert keywords(marschner.Table.__init__, ("self", "model")) == desc
    for function in (marschner.Plan.__init__, marschner.Table.__init__):
        for p in list(inspect.signature(function).parameters.values())[1:]:
            assert p.annotation is not inspect.Parameter.empty, (function, p.name)


@pytest.mark.parametrize("cls,c_enum,prefix", [
    (marschner.Kind, "enum marschner_kind", "MARSCHNER_KIND_"),
    (marschner.Azimuthal, "enum marschner_azimuthal", "MARSCHNER_AZIMUTHAL_"),
    (marschner.Lobe, "enum marschner_lobe", "MARSCHNER_LOBE_"),
    (marschner.Channel, "enum marschner_channel", "MARSCHNER_CHANNEL_"),
    (marschner.Longitudinal, "enum marschner_longitudinal", "MARSCHNER_LONGITUDINAL_"),
    (marschner.GlintMode, "enum marschner_glint_mode", "MARSCHNER_GLINT_"),
    (marschner.Param, "enum marschner_param", "MARSCHNER_PARAM_"),
    (marschner.Feature, "enum marschner_feature", "MARSCHNER_FEATURE_"),
])
def test_enums_are_the_headers(cls, c_enum, prefix):
    header = {key[len(prefix):]: value for key, value in ffi.typeof(c_enum).relements.items()
              if not key.endswith("_COUNT")}
    members = {name: int(member) for name, member in cls.__members__.items()}
    assert members == header
    assert issubclass(cls, enum.IntFlag if cls is marschner.Feature else enum.IntEnum)
