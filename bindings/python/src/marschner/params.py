"""Params: the fiber's parameters, a marschner_params_t owned by Python.

The fields, their types and array lengths are read from the cffi struct type,
which the compiler checked against the header, and the struct is filled by
marschner_params_init with ffi.sizeof, the header's own size. A field added at
the struct's end becomes an attribute here once ffi/declarations.h lists it; a
field it does not list yet still gets the library's default.

Angles are in radians and lengths in fiber radii, as in C.
"""

import enum
import numbers
import os

import numpy as np

from ._native import ffi, lib
from .enums import FIELD_ENUMS
from .errors import check

_STRUCT = "marschner_params_t"


class _Field:
    """One struct field: a scalar (double or integer) or a fixed-length array."""

    def __init__(self, name, ctype):
        self.name = name
        self.is_array = ctype.kind == "array"
        item = ctype.item if self.is_array else ctype
        self.length = ctype.length if self.is_array else None
        self.is_float = item.cname in ("double", "float")
        self.enum = FIELD_ENUMS.get(name)
        self.doc = f"{item.cname}[{self.length}]" if self.is_array else item.cname
        if self.enum is not None:
            self.doc += f", a {self.enum.__name__}: " + ", ".join(m.name for m in self.enum)

    def convert(self, value):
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

    def _scalar(self, x):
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

    def read(self, struct):
        value = getattr(struct, self.name)
        if self.is_array:
            return tuple(value[k] for k in range(self.length))
        if self.enum is not None:
            try:
                return self.enum(value)
            except ValueError:  # not a member: validation will refuse it
                return value
        return value

    def write(self, struct, value):
        try:
            setattr(struct, self.name, value)
        except OverflowError:
            raise ValueError(f"{self.name}: {value!r} does not fit its C type "
                             f"{self.doc}") from None


def _struct_fields():
    return {name: _Field(name, f.type) for name, f in ffi.typeof(_STRUCT).fields
            if name != "size"}


FIELDS = _struct_fields()


def _new_struct():
    struct = ffi.new(f"{_STRUCT} *")
    check(lib.marschner_params_init(struct, ffi.sizeof(_STRUCT)), "marschner_params_init")
    return struct


class Params:
    """The parameters of one fiber, with the library's defaults.

    Params(eta=1.6, sigma_a=(0.3, 0.6, 1.2)) starts from the defaults and sets
    the given fields. Every assignment is validated by the library at once: a bad
    value raises an InvalidParameterError (a ValueError) carrying the library's
    message, and the old value stays. Fields: see Params.field_names(). The
    enum fields (kind, azimuthal) take a Kind/Azimuthal, its value, or its name
    ("kajiya_kay", "exact"); the bounds of eta depend on azimuthal, so change
    the two together with Params(...) or replace(...).
    """

    __slots__ = ("_struct",)

    def __init__(self, **fields: object) -> None:
        object.__setattr__(self, "_struct", _new_struct())
        self._set_all(fields)

    @staticmethod
    def field_names():
        """The struct's fields (after `size`), in struct order."""
        return tuple(FIELDS)

    @classmethod
    def _from_struct(cls, struct):
        params = cls.__new__(cls)
        object.__setattr__(params, "_struct", struct)
        return params

    @classmethod
    def from_json(cls, path: "os.PathLike[str] | str") -> "Params":
        """The parameters in a file written by marschner-fit (docs/fit.md): the
        model's fields in library units (or "melanin": [eumelanin, pheomelanin] in
        place of sigma_a); its stddev_* and fit_* entries, the fit's record, are
        left aside. Format versions 1 and 2 (2: the record's sigma may be null, for
        a parameter the data do not determine). ValueError names the file and the
        problem."""
        import json

        def no_duplicates(pairs):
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
                  if k not in ("format", "format_version")
                  and not k.startswith(("stddev_", "fit_"))}
        try:
            if "melanin" in fields:
                # [eumelanin, pheomelanin] in place of sigma_a (docs/fit.md).
                if "sigma_a" in fields:
                    raise ValueError("melanin and sigma_a both given: give one")
                melanin = fields.pop("melanin")
                if not isinstance(melanin, list) or len(melanin) != 2:
                    raise ValueError("melanin takes [eumelanin, pheomelanin]")
                fields["sigma_a"] = sigma_a_from_melanin(*melanin)
            return cls(**fields)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{path}: {e}") from None

    def to_json(self, path: "os.PathLike[str] | str | None" = None) -> str:
        """The parameter file of docs/fit.md as marschner-fit writes it (its
        write_params_json, without the fit's stddev_* and fit_* record): the same
        keys in the same order, every number with 17 significant digits, so that
        from_json gives back every field bit for bit. The Kajiya-Kay fields are not
        in the format (a Kajiya-Kay kind raises ValueError; from_json gives the
        kk_* fields their defaults). Returns the text, and writes it to `path`
        when given. ValueError for a value JSON cannot hold (inf, NaN)."""
        from .enums import Azimuthal, GlintMode, Kind, Longitudinal
        if self.kind != Kind.MARSCHNER:
            raise ValueError("the marschner-params format holds the Marschner kind only")

        def number(x):
            if not np.isfinite(x):
                raise ValueError(f"{x!r} has no JSON number")
            return f"{x:.17g}"

        def triple(v):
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
        text = "{\n" + ",\n".join(f'  "{k}": {v}' for k, v in entries) + "\n}\n"
        if path is not None:
            _write_text_atomically(path, text)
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

    def replace(self, **fields: object) -> "Params":
        """A copy with the given fields changed together (validated once, so that
        fields whose bounds depend on each other can change at once)."""
        params = self.copy()
        params._set_all(fields)
        return params

    def _set_all(self, fields):
        unknown = sorted(set(fields) - set(FIELDS))
        if unknown:
            raise TypeError(f"unknown parameter(s) {', '.join(unknown)}; the fields are "
                            f"{', '.join(FIELDS)}")
        converted = {name: FIELDS[name].convert(value) for name, value in fields.items()}
        for name, value in converted.items():
            FIELDS[name].write(self._struct, value)
        self.validate()

    def to_dict(self) -> dict:
        """{field: value}; enum fields as their IntEnum, arrays as tuples."""
        return {name: field.read(self._struct) for name, field in FIELDS.items()}

    def __setattr__(self, name, value):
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

    def __eq__(self, other):
        if not isinstance(other, Params):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None

    def __repr__(self):
        def show(v):
            if isinstance(v, enum.Enum):
                return f"{type(v).__name__}.{v.name}"
            if isinstance(v, tuple):
                return "(" + ", ".join(show(x) for x in v) + ")"
            return repr(v)
        inner = ", ".join(f"{k}={show(v)}" for k, v in self.to_dict().items())
        return f"Params({inner})"

    def __reduce__(self):
        return (_params_from_dict, (self.to_dict(),))

    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo):
        return self.copy()


def _params_from_dict(fields):
    return Params(**fields)


def _field_property(field):
    # Assignment goes through Params.__setattr__, which validates.
    def get(self):
        return field.read(self._struct)

    return property(get, doc=f"{field.name} ({field.doc})")


for _field in FIELDS.values():
    setattr(Params, _field.name, _field_property(_field))
del _field



def _write_text_atomically(path, text):
    """`text` into `path` through a temporary file beside it renamed into place."""
    import tempfile
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".tmp-", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def sigma_a_from_melanin(eumelanin: float, pheomelanin: float) -> "tuple[float, float, float]":
    """sigma_a (RGB, 1/radius) from melanin concentrations, as a tuple of 3 floats:
    eumelanin (0.419, 0.697, 1.37) + pheomelanin (0.187, 0.4, 1.05) (d'Eon et al.
    2011). Negative or non-finite concentrations raise InvalidMelaninError."""
    for name, x in (("eumelanin", eumelanin), ("pheomelanin", pheomelanin)):
        if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
            raise TypeError(f"{name} takes a real number, got {type(x).__name__}")
    out = ffi.new("double[3]")
    check(lib.marschner_sigma_a_from_melanin(float(eumelanin), float(pheomelanin), out),
          "marschner_sigma_a_from_melanin")
    return tuple(out[k] for k in range(3))
