"""Params: the fiber's parameters, a marschner_params_t owned by Python.

The fields, their types and array lengths are read from the cffi struct type,
which the compiler checked against the header, and the struct is filled by
marschner_params_init with ffi.sizeof, the header's own size. A field added at
the struct's end needs its line in ffi/declarations.h, and its keyword and
annotation here (tests/test_signatures.py checks that they agree).

Angles are in radians and lengths in fiber radii, as in C.
"""

from __future__ import annotations

import enum
import numbers
import os
from typing import Any, Dict, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from ._native import ffi, lib
from ._outputs import write_outputs
from .enums import FIELD_ENUMS, Azimuthal, Feature, GlintMode, Kind, Longitudinal
from .errors import InvalidMelaninError, check

# What a field's keyword takes: a real number, three of them (a sequence or an
# array), or an enum member, its value or its name.
Real = float
Triple = Union[Sequence[float], "npt.NDArray[Any]"]
Pair = Union[Sequence[float], "npt.NDArray[Any]"]
KindLike = Union[Kind, int, str]
AzimuthalLike = Union[Azimuthal, int, str]
LongitudinalLike = Union[Longitudinal, int, str]
GlintModeLike = Union[GlintMode, int, str]
FeatureLike = Union[Feature, int]

_STRUCT = "marschner_params_t"


class _Field:
    """One struct field: a scalar (double or integer) or a fixed-length array."""

    def __init__(self, name: str, ctype: Any) -> None:
        self.name = name
        self.is_array = ctype.kind == "array"
        item = ctype.item if self.is_array else ctype
        self.length = ctype.length if self.is_array else None
        self.is_float = item.cname in ("double", "float")
        self.enum = FIELD_ENUMS.get(name)
        self.doc = f"{item.cname}[{self.length}]" if self.is_array else item.cname
        if self.enum is not None:
            self.doc += f", a {self.enum.__name__}: " + ", ".join(m.name for m in self.enum)

    def convert(self, value: object) -> Any:
        """The Python value to store, or TypeError/ValueError naming the field."""
        if self.is_array:
            array = np.asarray(value)
            if array.dtype.kind not in ("fiu" if self.is_float else "iu"):
                raise TypeError(f"{self.name} takes {self.length} real numbers, got dtype "
                                f"{array.dtype}")
            if array.shape != (self.length,):
                raise ValueError(f"{self.name} takes {self.length} values, got shape "
                                 f"{array.shape}")
            return [self._scalar(x) for x in array.tolist()]
        return self._scalar(value)

    def _scalar(self, x: object) -> Any:
        if self.enum is not None and isinstance(x, str):
            try:
                return int(self.enum[x.upper().replace("-", "_")])
            except KeyError:
                raise ValueError(f"{self.name} is one of "
                                 f"{', '.join(m.name for m in self.enum)}, got {x!r}") from None
        if isinstance(x, (bool, np.bool_)):
            raise TypeError(f"{self.name} takes a number, got a bool")
        if self.is_float:
            if not isinstance(x, numbers.Real):
                raise TypeError(f"{self.name} takes a real number, got {type(x).__name__}")
            return float(x)
        if not isinstance(x, numbers.Integral):
            raise TypeError(f"{self.name} takes an integer, got {type(x).__name__}")
        return int(x)

    def read(self, struct: Any) -> Any:
        value = getattr(struct, self.name)
        if self.is_array:
            return tuple(value[k] for k in range(self.length or 0))
        if self.enum is not None:
            try:
                return self.enum(value)
            except ValueError:  # not a member: validation will refuse it
                return value
        return value

    def write(self, struct: Any, value: Any) -> None:
        try:
            setattr(struct, self.name, value)
        except OverflowError:
            raise ValueError(f"{self.name}: {value!r} does not fit its C type "
                             f"{self.doc}") from None


def _struct_fields() -> Dict[str, _Field]:
    return {name: _Field(name, f.type) for name, f in ffi.typeof(_STRUCT).fields
            if name != "size"}


FIELDS = _struct_fields()


def _new_struct() -> Any:
    struct = ffi.new(f"{_STRUCT} *")
    check(lib.marschner_params_init(struct, ffi.sizeof(_STRUCT)), "marschner_params_init")
    return struct


class Params:
    """The parameters of one fiber, with the library's defaults.

    Params(eta=1.6, sigma_a=(0.3, 0.6, 1.2)) starts from the defaults and sets
    the given fields (a keyword left at None keeps the default). Every assignment
    is validated by the library at once: a bad value raises an
    InvalidParameterError (a ValueError) carrying the library's message, and the
    old value stays. Fields: see Params.field_names(). The enum fields (kind,
    azimuthal, longitudinal, glint_mode) take a member, its value, or its name
    ("kajiya_kay", "exact"); the bounds of eta depend on azimuthal, so change the
    two together with Params(...) or replace(...). melanin=(eumelanin,
    pheomelanin) gives sigma_a from melanin concentrations
    (sigma_a_from_melanin), as parameter files and the Mitsuba plugin take it;
    it is not stored, and giving it with sigma_a is a ValueError.
    """

    __slots__ = ("_struct",)
    _struct: Any  # the marschner_params_t, at the header's sizeof

    # The fields as attributes (properties made from the struct below): their
    # types when read. Assigning any value the keyword takes validates it.
    eta: float
    sigma_a: Tuple[float, float, float]
    eccentricity: float
    alpha: Tuple[float, float, float]
    beta: Tuple[float, float, float]
    glint_scale: float
    glint_width: float
    glint_fade: float
    glint_limit: float
    kind: Kind
    azimuthal: Azimuthal
    kk_diffuse: Tuple[float, float, float]
    kk_specular: Tuple[float, float, float]
    kk_exponent: float
    features: int
    longitudinal: Longitudinal
    glint_mode: GlintMode

    def __init__(self, *, eta: Optional[Real] = None, sigma_a: Optional[Triple] = None,
                 eccentricity: Optional[Real] = None, alpha: Optional[Triple] = None,
                 beta: Optional[Triple] = None, glint_scale: Optional[Real] = None,
                 glint_width: Optional[Real] = None, glint_fade: Optional[Real] = None,
                 glint_limit: Optional[Real] = None, kind: Optional[KindLike] = None,
                 azimuthal: Optional[AzimuthalLike] = None,
                 kk_diffuse: Optional[Triple] = None, kk_specular: Optional[Triple] = None,
                 kk_exponent: Optional[Real] = None, features: Optional[FeatureLike] = None,
                 longitudinal: Optional[LongitudinalLike] = None,
                 glint_mode: Optional[GlintModeLike] = None,
                 melanin: Optional[Pair] = None) -> None:
        arguments = locals()  # before anything else is bound
        object.__setattr__(self, "_struct", _new_struct())
        self._set_all({k: v for k, v in arguments.items() if k in FIELDS and v is not None},
                      melanin)

    @staticmethod
    def field_names() -> Tuple[str, ...]:
        """The struct's fields (after `size`), in struct order."""
        return tuple(FIELDS)

    @classmethod
    def _from_struct(cls, struct: Any) -> "Params":
        params = cls.__new__(cls)
        object.__setattr__(params, "_struct", struct)
        return params

    @classmethod
    def from_json(cls, path: "os.PathLike[str] | str") -> "Params":
        """The parameters in a file written by marschner-fit or to_json
        (docs/fit.md): the model's fields in library units (or "melanin":
        [eumelanin, pheomelanin] in place of sigma_a; 1e999, a JSON number past
        the double range, is an opaque channel's +inf); its stddev_* and fit_*
        entries, the fit's record, are left aside. Format versions 1 and 2 (2: the
        record's sigma may be null, for a parameter the data do not determine).
        ValueError names the file and the problem."""
        import json

        def no_duplicates(pairs: Sequence[Tuple[str, Any]]) -> Dict[str, Any]:
            keys = [k for k, _ in pairs]
            for k in keys:
                if keys.count(k) > 1:
                    raise ValueError(f"{path}: key {k!r} given twice")
            return dict(pairs)

        if os.path.isdir(path):
            raise ValueError(f"{path}: is a directory, not a parameter file")
        with open(path, encoding="utf-8") as f:
            try:
                entries = json.load(f, object_pairs_hook=no_duplicates)
            except json.JSONDecodeError as e:
                raise ValueError(f"{path}: not JSON: {e}") from None
        if not isinstance(entries, dict) or entries.get("format") != "marschner-params":
            raise ValueError(f"{path}: not a marschner-params file (no \"format\": "
                             f"\"marschner-params\")")
        # 2 (1.4) differs from 1 only in the fit's record (null sigmas, strings).
        if entries.get("format_version") not in (1, 2):
            raise ValueError(f"{path}: format_version {entries.get('format_version')!r}; "
                             f"this reader knows 1 and 2")
        fields = {k: v for k, v in entries.items()
                  if k not in ("format", "format_version", "melanin")
                  and not k.startswith(("stddev_", "fit_"))}
        try:
            unknown = sorted(set(fields) - set(FIELDS))
            if unknown:
                raise ValueError(f"unknown key(s) {', '.join(unknown)}")
            params = cls()
            params._set_all(fields, entries.get("melanin"))
            return params
        except (TypeError, ValueError) as e:
            raise ValueError(f"{path}: {e}") from None

    def to_json(self, path: "os.PathLike[str] | str | None" = None) -> str:
        """The parameter file of docs/fit.md as marschner-fit writes it (its
        write_params_json, without the fit's stddev_* and fit_* record): the same
        keys in the same order, every number with 17 significant digits, so that
        from_json gives back every field bit for bit. An opaque channel's
        sigma_a = +inf is written 1e999, a valid JSON number beyond the double
        range that JSON readers (Python's json, JavaScript's) read as infinity.
        A Kajiya-Kay model adds "kind": "kajiya_kay" and its kk_diffuse,
        kk_specular and kk_exponent (the fit's file, of the Marschner kind, has
        neither). Returns the text, and writes it to `path` when given, by the
        output rule of the C tools (a temporary file renamed into place, mode
        0666 less the umask: 0644 under the usual 022)."""

        def number(x: float) -> str:
            if x == float("inf"):
                return "1e999"
            if not np.isfinite(x):
                raise ValueError(f"{x!r} has no JSON number")
            return f"{x:.17g}"

        def triple(v: Sequence[float]) -> str:
            return "[" + ", ".join(number(x) for x in v) + "]"

        entries = [
            ("format", '"marschner-params"'), ("format_version", "1"),
            ("azimuthal", '"exact"' if self.azimuthal == Azimuthal.EXACT else '"cubic"'),
            ("eta", number(self.eta)), ("sigma_a", triple(self.sigma_a)),
            ("eccentricity", number(self.eccentricity)), ("alpha", triple(self.alpha)),
            ("beta", triple(self.beta)), ("glint_scale", number(self.glint_scale)),
            ("glint_width", number(self.glint_width)), ("glint_fade", number(self.glint_fade)),
            ("glint_limit", number(self.glint_limit)),
            ("longitudinal",
             '"deon"' if self.longitudinal == Longitudinal.DEON else '"gaussian"'),
            ("glint_mode", '"conserve"' if self.glint_mode == GlintMode.CONSERVE else '"scale"'),
            ("features", str(int(self.features))),
        ]
        if self.kind != Kind.MARSCHNER:
            entries += [("kind", f'"{Kind(self.kind).name.lower()}"'),
                        ("kk_diffuse", triple(self.kk_diffuse)),
                        ("kk_specular", triple(self.kk_specular)),
                        ("kk_exponent", number(self.kk_exponent))]
        text = "{\n" + ",\n".join(f'  "{k}": {v}' for k, v in entries) + "\n}\n"
        if path is not None:
            def write(tmp: str) -> None:
                with open(tmp, "w", encoding="utf-8", newline="\n") as f:
                    f.write(text)
            write_outputs([(path, write)])
        return text

    def validate(self) -> None:
        """Raises the library's error for the first wrong field, if any."""
        check(lib.marschner_params_validate(self._struct), "marschner_params_validate")

    def tie_lobes(self) -> "Params":
        """Ties TT and TRT to R as the paper does (alpha_TT = -alpha_R / 2,
        alpha_TRT = -3 alpha_R / 2, beta_TT = beta_R / 2, beta_TRT = 2 beta_R);
        returns self."""
        trial = self.copy()
        check(lib.marschner_params_tie_lobes(trial._struct), "marschner_params_tie_lobes")
        trial.validate()
        ffi.memmove(self._struct, trial._struct, ffi.sizeof(_STRUCT))
        return self

    def copy(self) -> "Params":
        struct = ffi.new(f"{_STRUCT} *")
        ffi.memmove(struct, self._struct, ffi.sizeof(_STRUCT))
        return Params._from_struct(struct)

    def replace(self, *, eta: Optional[Real] = None, sigma_a: Optional[Triple] = None,
                eccentricity: Optional[Real] = None, alpha: Optional[Triple] = None,
                beta: Optional[Triple] = None, glint_scale: Optional[Real] = None,
                glint_width: Optional[Real] = None, glint_fade: Optional[Real] = None,
                glint_limit: Optional[Real] = None, kind: Optional[KindLike] = None,
                azimuthal: Optional[AzimuthalLike] = None,
                kk_diffuse: Optional[Triple] = None, kk_specular: Optional[Triple] = None,
                kk_exponent: Optional[Real] = None, features: Optional[FeatureLike] = None,
                longitudinal: Optional[LongitudinalLike] = None,
                glint_mode: Optional[GlintModeLike] = None,
                melanin: Optional[Pair] = None) -> "Params":
        """A copy with the given fields changed together (validated once, so that
        fields whose bounds depend on each other can change at once); None keeps a
        field's value."""
        arguments = locals()
        params = self.copy()
        params._set_all({k: v for k, v in arguments.items() if k in FIELDS and v is not None},
                        melanin)
        return params

    def _set_all(self, fields: Dict[str, Any], melanin: object = None) -> None:
        unknown = sorted(set(fields) - set(FIELDS))
        if unknown:
            raise TypeError(f"unknown parameter(s) {', '.join(unknown)}; the fields are "
                            f"{', '.join(FIELDS)}")
        if melanin is not None:
            if "sigma_a" in fields:
                raise ValueError("melanin and sigma_a both given: give one")
            fields = dict(fields, sigma_a=_melanin_pair(melanin))
        converted = {name: FIELDS[name].convert(value) for name, value in fields.items()}
        for name, value in converted.items():
            FIELDS[name].write(self._struct, value)
        self.validate()

    def _replaced(self, fields: Dict[str, Any]) -> "Params":
        """replace() for fields named at run time (the CLI's, a scene's)."""
        params = self.copy()
        params._set_all(fields)
        return params

    def to_dict(self) -> Dict[str, Any]:
        """{field: value}; enum fields as their IntEnum, arrays as tuples."""
        return {name: field.read(self._struct) for name, field in FIELDS.items()}

    def __setattr__(self, name: str, value: object) -> None:
        field = FIELDS.get(name)
        if field is None:
            raise AttributeError(f"Params has no field {name!r}; the fields are "
                                 f"{', '.join(FIELDS)}")
        converted = field.convert(value)
        old = field.read(self._struct)
        field.write(self._struct, converted)
        try:
            self.validate()
        except Exception:
            field.write(self._struct, list(old) if field.is_array else old)
            raise

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Params):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def changed(self) -> Dict[str, Any]:
        """{field: value} of the fields that differ from the library's defaults."""
        defaults = _DEFAULTS.to_dict()
        return {k: v for k, v in self.to_dict().items() if defaults[k] != v}

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={_show(v)}" for k, v in self.to_dict().items())
        return f"Params({inner})"

    def __reduce__(self) -> Tuple[Any, Tuple[Dict[str, Any]]]:
        return (_params_from_dict, (self.to_dict(),))

    def __copy__(self) -> "Params":
        return self.copy()

    def __deepcopy__(self, memo: object) -> "Params":
        return self.copy()


def _show(v: object) -> str:
    """A field's value as its repr shows it: enum members by name, floats short."""
    if isinstance(v, enum.Enum):
        return f"{type(v).__name__}.{v.name}"
    if isinstance(v, tuple):
        return "(" + ", ".join(_show(x) for x in v) + ")"
    return repr(v)


def _params_from_dict(fields: Dict[str, Any]) -> Params:
    params = Params()
    params._set_all(fields)
    return params


def _field_property(field: _Field) -> property:
    # Assignment goes through Params.__setattr__, which validates.
    def get(self: Params) -> Any:
        return field.read(self._struct)

    return property(get, doc=f"{field.name} ({field.doc})")


for _field in FIELDS.values():
    setattr(Params, _field.name, _field_property(_field))
del _field

_DEFAULTS = Params()  # for changed()


def _melanin_pair(melanin: object) -> Tuple[float, float, float]:
    """sigma_a for melanin=(eumelanin, pheomelanin) as Params takes it."""
    pair = list(melanin) if isinstance(melanin, (tuple, list, np.ndarray)) else None
    if pair is None or len(pair) != 2:
        raise ValueError(f"melanin takes (eumelanin, pheomelanin), two numbers, got "
                         f"{melanin!r}")
    eumelanin, pheomelanin = pair
    for name, x in (("eumelanin", eumelanin), ("pheomelanin", pheomelanin)):
        if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
            raise TypeError(f"melanin: {name} takes a real number, got {x!r}")
    return sigma_a_from_melanin(float(eumelanin), float(pheomelanin))


@overload
def sigma_a_from_melanin(eumelanin: float, pheomelanin: float) -> Tuple[float, float, float]:
    ...


@overload
def sigma_a_from_melanin(eumelanin: "npt.NDArray[Any] | Sequence[float]",
                         pheomelanin: "float | npt.NDArray[Any] | Sequence[float]"
                         ) -> "npt.NDArray[np.float64]":
    ...


@overload
def sigma_a_from_melanin(eumelanin: float,
                         pheomelanin: "npt.NDArray[Any] | Sequence[float]"
                         ) -> "npt.NDArray[np.float64]":
    ...


def sigma_a_from_melanin(eumelanin: "float | npt.ArrayLike",
                         pheomelanin: "float | npt.ArrayLike"
                         ) -> "Tuple[float, float, float] | npt.NDArray[np.float64]":
    """sigma_a (RGB, 1/radius) from melanin concentrations: eumelanin (0.419,
    0.697, 1.37) + pheomelanin (0.187, 0.4, 1.05) (d'Eon et al. 2011), by the
    library's marschner_sigma_a_from_melanin for each item.

    Two numbers give a tuple of 3 floats; arrays (or sequences) broadcast together
    to a shape B and give a float64 array of shape B + (3,). A channel whose sum
    passes the largest double is +inf (opaque). A negative or non-finite
    concentration raises InvalidMelaninError naming the item."""
    from ._arrays import as_real_array, broadcast_shape
    scalar = all(isinstance(x, numbers.Real) for x in (eumelanin, pheomelanin))
    for name, x in (("eumelanin", eumelanin), ("pheomelanin", pheomelanin)):
        if isinstance(x, (bool, np.bool_, str, bytes)):
            raise TypeError(f"{name} takes real numbers, got {x!r}")
    eu = as_real_array("eumelanin", eumelanin)
    pheo = as_real_array("pheomelanin", pheomelanin)
    shape = broadcast_shape(("eumelanin", "pheomelanin"), (eu.shape, pheo.shape))
    eu_flat = np.broadcast_to(eu, shape).astype(np.float64).reshape(-1)
    pheo_flat = np.broadcast_to(pheo, shape).astype(np.float64).reshape(-1)
    out = np.empty(shape + (3,))
    flat = out.reshape(-1, 3)
    buffer = ffi.new("double[3]")
    for k in range(eu_flat.size):
        code = lib.marschner_sigma_a_from_melanin(float(eu_flat[k]), float(pheo_flat[k]),
                                                  buffer)
        if code != lib.MARSCHNER_SUCCESS:
            where = "" if scalar else f" at item {tuple(int(i) for i in np.unravel_index(k, shape))}"
            try:
                check(code, "marschner_sigma_a_from_melanin")
            except InvalidMelaninError as e:
                raise InvalidMelaninError(
                    f"sigma_a_from_melanin: eumelanin {float(eu_flat[k])!r}, pheomelanin "
                    f"{float(pheo_flat[k])!r}{where}: {e}", code=e.code, name=e.name) from None
        flat[k] = (buffer[0], buffer[1], buffer[2])
    if scalar:
        return (float(flat[0, 0]), float(flat[0, 1]), float(flat[0, 2]))
    return out
