"""Params: the library's defaults, its validation, field names from the struct.

References: the defaults as params.h documents them, and as the library writes
them into a ctypes struct (c_reference.default_params)."""

import copy
import math
import pickle

import numpy as np
import pytest

import marschner
from marschner._native import ffi
import c_reference

DEG = math.pi / 180


def test_defaults_are_the_librarys():
    p = marschner.Params()
    assert p.to_dict() == c_reference.default_params()
    # As params.h documents them.
    assert p.eta == 1.55
    assert p.sigma_a == (0.5, 0.8, 1.4)
    assert p.eccentricity == 1.0
    assert p.alpha[0] == pytest.approx(-7.5 * DEG, rel=1e-15)
    assert p.beta[0] == pytest.approx(7.5 * DEG, rel=1e-15)
    assert p.alpha[1:] == pytest.approx((3.75 * DEG, 11.25 * DEG), rel=1e-15)
    assert p.beta[1:] == pytest.approx((3.75 * DEG, 15 * DEG), rel=1e-15)
    assert (p.glint_scale, p.glint_fade, p.glint_limit) == (0.5, 0.3, 0.5)
    assert p.glint_width == pytest.approx(15 * DEG, rel=1e-15)
    # Since 1.1.
    assert p.kind is marschner.Kind.MARSCHNER and p.azimuthal is marschner.Azimuthal.CUBIC
    assert p.kk_diffuse == (0.1, 0.07, 0.05) and p.kk_specular == (0.3, 0.3, 0.3)
    assert p.kk_exponent == 40.0


def test_a_1_0_sized_struct_gets_the_same_defaults():
    old = c_reference.default_params(c_reference.Params10)
    new = marschner.Params().to_dict()
    assert {k: new[k] for k in old} == old


def test_enum_fields():
    p = marschner.Params(kind="kajiya-kay", azimuthal=marschner.Azimuthal.EXACT)
    assert p.kind is marschner.Kind.KAJIYA_KAY and p.azimuthal is marschner.Azimuthal.EXACT
    p.kind = 0
    assert p.kind is marschner.Kind.MARSCHNER
    with pytest.raises(ValueError, match="kind is one of MARSCHNER, KAJIYA_KAY"):
        p.kind = "phong"
    with pytest.raises(marschner.InvalidKindError, match="kind must be"):
        p.kind = 2
    with pytest.raises(TypeError, match="kind takes an integer"):
        p.kind = 1.0
    with pytest.raises(ValueError, match="does not fit"):
        p.azimuthal = 2 ** 40
    assert p.kind is marschner.Kind.MARSCHNER
    assert "kind=Kind.MARSCHNER" in repr(p)
    assert pickle.loads(pickle.dumps(p)) == p
    # The enums' values are the header's.
    assert int(marschner.Kind.KAJIYA_KAY) == ffi.integer_const("MARSCHNER_KIND_KAJIYA_KAY")
    assert int(marschner.Azimuthal.EXACT) == ffi.integer_const("MARSCHNER_AZIMUTHAL_EXACT")


def test_fields_whose_bounds_depend_on_each_other():
    # eta in (1, 2/sqrt(3)] is valid for the exact mode only.
    p = marschner.Params()
    with pytest.raises(marschner.InvalidEtaError):
        p.eta = 1.1
    q = p.replace(eta=1.1, azimuthal="exact")
    assert (q.eta, q.azimuthal) == (1.1, marschner.Azimuthal.EXACT)
    with pytest.raises(marschner.InvalidEtaError):
        q.azimuthal = "cubic"
    assert q.azimuthal is marschner.Azimuthal.EXACT
    assert marschner.Params(azimuthal="exact", eta=1.05).eta == 1.05


def test_struct_is_initialised_with_the_headers_size():
    p = marschner.Params()
    assert p._struct.size == ffi.sizeof("marschner_params_t")
    assert p._struct.size >= ffi.integer_const("MARSCHNER_PARAMS_SIZE_1_0")


def test_field_names_come_from_the_struct():
    from_struct = [name for name, _ in ffi.typeof("marschner_params_t").fields
                   if name != "size"]
    assert list(marschner.Params.field_names()) == from_struct
    # The 1.0 fields at least, in struct order.
    assert from_struct[:9] == ["eta", "sigma_a", "eccentricity", "alpha", "beta",
                               "glint_scale", "glint_width", "glint_fade", "glint_limit"]
    for name in from_struct:
        assert hasattr(marschner.Params, name)


def test_every_field_of_the_header_is_declared():
    # The cdef's struct ends in `...;`, so the compiler gives the real size; a
    # field the header has and ffi/declarations.h lacks leaves a gap at the end
    # larger than the struct's alignment padding.
    struct = ffi.typeof("marschner_params_t")
    last_name, last = struct.fields[-1]
    end = last.offset + ffi.sizeof(last.type)
    assert ffi.sizeof(struct) - end < ffi.alignof(struct), \
        f"fields after {last_name} are missing from ffi/declarations.h"
    assert end == ffi.integer_const("MARSCHNER_PARAMS_SIZE_1_3")


def test_keywords_and_assignment():
    p = marschner.Params(eta=1.6, sigma_a=[0.1, 0.2, 0.3], eccentricity=np.float32(0.875))
    assert (p.eta, p.sigma_a, p.eccentricity) == (1.6, (0.1, 0.2, 0.3), 0.875)
    p.sigma_a = np.array([1, 2, 3])
    assert p.sigma_a == (1.0, 2.0, 3.0)
    p.sigma_a = (0.0, math.inf, 1.0)  # +inf is opaque, accepted
    assert p.sigma_a[1] == math.inf


def test_bad_assignment_keeps_the_old_value():
    p = marschner.Params(eta=1.7)
    with pytest.raises(marschner.InvalidEtaError) as info:
        p.eta = 1.1
    assert "eta must be finite and in (1.155, 1e6]" in str(info.value)
    assert p.eta == 1.7
    with pytest.raises(marschner.InvalidSigmaAError):
        p.sigma_a = (0.1, math.nan, 0.1)
    assert p.sigma_a == (0.5, 0.8, 1.4)
    p.validate()


@pytest.mark.parametrize("name,value,error", [
    ("eta", "1.5", TypeError),
    ("eta", 1.5 + 0j, TypeError),
    ("eta", True, TypeError),
    ("eta", None, TypeError),
    ("eta", [1.5], TypeError),
    ("sigma_a", (0.1, 0.2), ValueError),
    ("sigma_a", 0.5, ValueError),
    ("sigma_a", ("a", "b", "c"), TypeError),
    ("sigma_a", (True, False, True), TypeError),
    ("sigma_a", (1j, 0, 0), TypeError),
])
def test_wrong_types_and_lengths(name, value, error):
    p = marschner.Params()
    before = p.to_dict()
    with pytest.raises(error, match=name):
        setattr(p, name, value)
    assert p.to_dict() == before


def test_unknown_fields():
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        marschner.Params(colour=1)  # type: ignore[call-arg]
    p = marschner.Params()
    with pytest.raises(AttributeError, match="no field 'colour'"):
        p.colour = 1


def test_tie_lobes():
    p = marschner.Params(alpha=(-5 * DEG, 0.0, 0.0), beta=(10 * DEG, 1e-3, 1e-3))
    assert p.tie_lobes() is p
    assert p.alpha == (-5 * DEG, 2.5 * DEG, 7.5 * DEG)
    assert p.beta == (10 * DEG, 5 * DEG, 20 * DEG)


def test_tie_lobes_that_would_be_invalid_changes_nothing():
    p = marschner.Params(beta=(2.0, 1.0, 1.0))  # 2 beta_R = 4 > pi
    with pytest.raises(marschner.InvalidBetaError):
        p.tie_lobes()
    assert p.beta == (2.0, 1.0, 1.0)


def test_copies_equality_and_pickle():
    p = marschner.Params(eta=1.6)
    q = p.copy()
    assert q == p and q is not p
    q.eta = 1.7
    assert q != p and p.eta == 1.6
    assert p.replace(eta=1.7) == q
    assert copy.copy(p) == p and copy.deepcopy(p) == p
    assert pickle.loads(pickle.dumps(p)) == p
    assert "eta=1.6" in repr(p)


def test_model_params_roundtrip():
    p = marschner.Params(eta=1.62, sigma_a=(0.3, 0.5, 0.9), eccentricity=0.9)
    with marschner.Model(p) as m:
        assert m.params == p
    with marschner.Model(p, eta=1.5) as m:
        assert m.params == p.replace(eta=1.5)
    with marschner.Model(eta=2.0) as m:
        assert m.params.eta == 2.0
    with pytest.raises(TypeError):
        marschner.Model({"eta": 1.5})
