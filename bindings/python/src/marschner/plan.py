"""Plan: which lobes and features a scene can leave out, with a proven bound on
the error (plan.h, docs/plan.md; since 1.2).

    with marschner.Plan(eta=(1.5, 1.6), sigma_a=(0.2, 1.5), tolerance=1e-3) as plan:
        print(plan.info.features, plan.info.error_bound)
        model = plan.model(eta=1.55, sigma_a=(0.3, 0.6, 1.2))

A range is a number (one value) or a (min, max) pair; angles in radians,
sigma_a in 1/radius. The error is |S_plan - S_full| / max(S_full, floor), per
channel and direction pair.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._handle import Owned
from ._native import ffi, lib
from .enums import Azimuthal, Feature
from .errors import InvalidSceneError, MarschnerError, check
from .model import Model
from .params import (AzimuthalLike, FeatureLike, GlintModeLike, KindLike, LongitudinalLike,
                     Pair, Params, Real, Triple)

_SCENE = "marschner_scene_t"
_INFO = "marschner_plan_info_t"

# A range: one number, or a (min, max) pair.
Range = Union[float, Sequence[float]]
# sigma_a's: one range for every channel, or three.
ChannelRanges = Union[Range, Sequence[Range]]


def _range(name: str, value: object) -> Tuple[float, float]:
    """(min, max) from a number or a pair of real numbers."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return (float(value), float(value))
    pair = list(value) if isinstance(value, (tuple, list, np.ndarray)) else None
    if pair is None or len(pair) != 2:
        raise TypeError(f"{name} takes a number or a (min, max) pair, got {value!r}")
    low, high = pair
    for x in (low, high):
        if isinstance(x, bool) or not isinstance(x, numbers.Real):
            raise TypeError(f"{name} takes real numbers, got {x!r}")
    return (float(low), float(high))


def _scene_ranges() -> Dict[str, Optional[int]]:
    """{field: channel count (None for a single range)} of the scene struct."""
    out: Dict[str, Optional[int]] = {}
    for name, field in ffi.typeof(_SCENE).fields:
        if field.type.kind == "array":
            out[name] = field.type.length
        elif field.type.kind == "struct":
            out[name] = None
    return out


RANGES = _scene_ranges()

# What each range holds, for messages: its unit and the interval the library
# accepts (plan.h: directions in these, parameters as marschner_params_validate).
_ANGLE_LIMITS = {"theta_i": (-math.pi / 2, math.pi / 2, "[-pi/2, pi/2]"),
                 "theta_r": (-math.pi / 2, math.pi / 2, "[-pi/2, pi/2]"),
                 "phi": (0.0, math.pi, "[0, pi]")}
_UNITS = {"theta_i": "radians", "theta_r": "radians", "phi": "radians", "alpha_r": "radians",
          "beta_r": "radians", "glint_width": "radians", "sigma_a": "1/radius"}
# The Params field each parameter range is checked as (R's lobe for alpha, beta).
_AS_PARAM = {"eta": "eta", "sigma_a": "sigma_a", "eccentricity": "eccentricity",
             "alpha_r": "alpha", "beta_r": "beta", "glint_scale": "glint_scale",
             "glint_width": "glint_width", "glint_fade": "glint_fade",
             "glint_limit": "glint_limit"}


@dataclasses.dataclass(frozen=True)
class PlanInfo:
    """What a plan chose (marschner_plan_info_t)."""

    features: Feature         # the MARSCHNER_FEATURE_* bits the scene keeps
    error_bound: float        # bound on the plan's error over the scene, <= tolerance
    omit_bound: Tuple[float, ...]  # per bit R, TT, TRT, glints, eccentricity; inf if unknown
    cost_full: float          # modelled ns per evaluation of the full model
    cost_plan: float          # modelled ns per evaluation of the plan's model
    memory: int               # bytes the plan's models take beyond a full model's
    cells: int                # cells of the domain the bound was taken over


class Plan(Owned):
    """The plan of a scene given as keyword ranges (each a number, one value, or
    a (min, max) pair): azimuthal (the models' mode), eta, sigma_a (1/radius; one
    range for every channel, or three), eccentricity, alpha_r, beta_r (radians;
    R's, TT and TRT take the tied ranges), glint_scale, glint_width (radians),
    glint_fade, glint_limit, theta_i, theta_r (radians in [-pi/2, pi/2]), phi
    (|phi_r - phi_i|, radians in [0, pi]), tolerance (> 0) and floor (>= 0). A
    field not given (None) keeps marschner_scene_init's value: the default
    parameters, every direction, tolerance 1e-3, floor 0. A wrong range raises
    InvalidSceneError naming the field, its value and its unit."""

    _kind = "Plan"

    def __init__(self, *, azimuthal: Optional[AzimuthalLike] = None,
                 eta: Optional[Range] = None, sigma_a: Optional[ChannelRanges] = None,
                 eccentricity: Optional[Range] = None, alpha_r: Optional[Range] = None,
                 beta_r: Optional[Range] = None, glint_scale: Optional[Range] = None,
                 glint_width: Optional[Range] = None, glint_fade: Optional[Range] = None,
                 glint_limit: Optional[Range] = None, theta_i: Optional[Range] = None,
                 theta_r: Optional[Range] = None, phi: Optional[Range] = None,
                 tolerance: Optional[Real] = None, floor: Optional[Real] = None) -> None:
        arguments = locals()
        given = {k: v for k, v in arguments.items()
                 if k not in ("self", "__class__") and v is not None}
        struct = ffi.new(f"{_SCENE} *")
        check(lib.marschner_scene_init(struct, ffi.sizeof(_SCENE)), "marschner_scene_init")
        for name, value in given.items():
            _set_scene_field(struct, name, value)
        self._scene = struct
        self._given = tuple(given)
        out = ffi.new("marschner_plan_t **")
        code = lib.marschner_plan_create(struct, out)
        if code == lib.MARSCHNER_ERROR_INVALID_SCENE:
            culprit = _scene_culprit(struct, self._given)
            if culprit:
                raise InvalidSceneError(f"marschner_plan_create: {culprit}", code=int(code),
                                        name="MARSCHNER_ERROR_INVALID_SCENE")
        check(code, "marschner_plan_create")
        self._own(out[0], lib.marschner_plan_destroy)

    @property
    def scene(self) -> Dict[str, Any]:
        """The scene as given: {field: (min, max), sigma_a: three pairs, ...}."""
        s = self._scene
        out: Dict[str, Any] = {"azimuthal": Azimuthal(s.azimuthal)}
        for name, channels in RANGES.items():
            r = getattr(s, name)
            out[name] = ((r.min, r.max) if channels is None
                         else tuple((r[c].min, r[c].max) for c in range(channels)))
        out["tolerance"] = s.tolerance
        out["floor"] = s.floor
        return out

    @property
    def info(self) -> PlanInfo:
        """The PlanInfo of marschner_plan_get_info."""
        info = ffi.new(f"{_INFO} *")
        info.size = ffi.sizeof(_INFO)
        check(self._call(lib.marschner_plan_get_info, info), "marschner_plan_get_info")
        return PlanInfo(features=Feature(info.features), error_bound=info.error_bound,
                        omit_bound=tuple(info.omit_bound), cost_full=info.cost_full,
                        cost_plan=info.cost_plan, memory=int(info.memory),
                        cells=int(info.cells))

    def model(self, params: Optional[Params] = None, *, eta: Optional[Real] = None,
              sigma_a: Optional[Triple] = None, eccentricity: Optional[Real] = None,
              alpha: Optional[Triple] = None, beta: Optional[Triple] = None,
              glint_scale: Optional[Real] = None, glint_width: Optional[Real] = None,
              glint_fade: Optional[Real] = None, glint_limit: Optional[Real] = None,
              kind: Optional[KindLike] = None, azimuthal: Optional[AzimuthalLike] = None,
              kk_diffuse: Optional[Triple] = None, kk_specular: Optional[Triple] = None,
              kk_exponent: Optional[Real] = None, features: Optional[FeatureLike] = None,
              longitudinal: Optional[LongitudinalLike] = None,
              glint_mode: Optional[GlintModeLike] = None,
              melanin: Optional[Pair] = None) -> Model:
        """The Model of `params` (or of keyword fields over the defaults, or both)
        with the plan's features. OutsideSceneError if a parameter is outside the
        scene's ranges or the azimuthal mode differs; the d'Eon longitudinal
        raises UnsupportedOptionError."""
        arguments = locals()
        fields = {k: v for k, v in arguments.items()
                  if k not in ("self", "params", "__class__") and v is not None}
        if params is None:
            params = Params(**fields)
        elif not isinstance(params, Params):
            raise TypeError(f"params must be a Params, got {type(params).__name__}")
        elif fields:
            params = params.replace(**fields)
        out = ffi.new("marschner_model_t **")
        check(self._call(lib.marschner_plan_model_create, params._struct, out),
              "marschner_plan_model_create")
        return Model._adopt(out[0])

    def __repr__(self) -> str:
        scene = self.scene
        shown = ", ".join(f"{name}={_show_range(scene[name])}" for name in self._given)
        if self.closed:
            return f"<marschner.Plan closed: {shown or 'the default scene'}>"
        info = self.info
        kept = "|".join(f.name for f in Feature if f.name in _BITS and f in info.features)
        return (f"<marschner.Plan {shown or 'the default scene'}: keeps {kept or 'nothing'}, "
                f"error bound {info.error_bound:.3g}>")


_BITS = ("R", "TT", "TRT", "GLINTS", "ECCENTRICITY")


def _show_range(value: object) -> str:
    if isinstance(value, tuple) and len(value) == 2 and all(isinstance(x, float) for x in value):
        low, high = value
        return f"{low:g}" if low == high else f"({low:g}, {high:g})"
    if isinstance(value, tuple):
        return "(" + ", ".join(_show_range(v) for v in value) + ")"
    if isinstance(value, Azimuthal):
        return value.name.lower()
    return f"{value:g}" if isinstance(value, float) else repr(value)


def _scene_culprit(struct: Any, given: Sequence[str]) -> Optional[str]:
    """Which given field makes the library refuse the scene, with its value and
    unit (the library's code says only INVALID_SCENE): each range NaN or reversed,
    then each parameter range's ends as marschner_params_validate takes them (R's
    lobe with TT and TRT tied), then the directions, tolerance and floor."""
    def unit(name: str) -> str:
        return f" ({_UNITS[name]})" if name in _UNITS else ""

    if struct.azimuthal not in (int(a) for a in Azimuthal):
        return (f"azimuthal = {struct.azimuthal} is none of "
                f"{', '.join(a.name.lower() for a in Azimuthal)}")
    ranges: List[Tuple[str, float, float]] = []
    for name in RANGES:
        if name not in given:
            continue
        r = getattr(struct, name)
        pairs = ([(name, r.min, r.max)] if RANGES[name] is None else
                 [(f"{name}[{c}]", r[c].min, r[c].max) for c in range(RANGES[name] or 0)])
        ranges += pairs
    for label, low, high in ranges:
        if math.isnan(low) or math.isnan(high):
            return f"{label} = ({low}, {high}) has a NaN"
        if low > high:
            return f"{label} = ({low:g}, {high:g}): min > max"
    for label, low, high in ranges:
        name = label.split("[")[0]
        if name in _ANGLE_LIMITS:
            lo, hi, text = _ANGLE_LIMITS[name]
            if not (lo <= low and high <= hi):
                hint = ""
                if max(abs(low), abs(high)) > math.pi:
                    hint = (f" (if those are degrees: ({math.radians(low):.4g}, "
                            f"{math.radians(high):.4g}) radians)")
                return (f"{label} = ({low:g}, {high:g}): {label} takes radians in "
                        f"{text}{hint}")
        elif name in _AS_PARAM:
            for end in (low, high):
                try:
                    _check_param_end(struct, name, label, end)
                except MarschnerError as e:
                    hint = (f" ({label} takes radians; if {end:g} is in degrees, it is "
                            f"{math.radians(end):.4g} radians)"
                            if _UNITS.get(name) == "radians" and abs(end) > math.pi else "")
                    return (f"{label} = ({low:g}, {high:g}){unit(name)}: at {end:g}, "
                            f"{str(e).split(': ', 1)[-1]}{hint}")
    tests: Tuple[Tuple[str, Callable[[float], bool]], ...] = (
        ("tolerance", lambda x: 0.0 < x < math.inf), ("floor", lambda x: 0.0 <= x < math.inf))
    for name, test in tests:
        if name in given and not test(getattr(struct, name)):
            return (f"{name} = {getattr(struct, name)!r} must be "
                    f"{'> 0' if name == 'tolerance' else '>= 0'} and finite")
    return None


def _check_param_end(struct: Any, name: str, label: str, end: float) -> None:
    """Raises the library's error for a parameter range's end, set as the scene's
    validation sets it into the default parameters (R's lobe, then TT and TRT
    tied to it)."""
    params = Params(azimuthal=int(struct.azimuthal))
    field = _AS_PARAM[name]
    if name == "sigma_a":
        channels = list(params.sigma_a)
        channels[int(label[len("sigma_a["):-1])] = end
        params.replace(sigma_a=channels)
    elif name in ("alpha_r", "beta_r"):
        lobes = list(getattr(params, field))
        lobes[0] = end
        params._replaced({field: lobes}).tie_lobes()  # R's own bound, then the tied lobes'
    else:
        params._replaced({field: end})


def _set_scene_field(struct: Any, name: str, value: Any) -> None:
    if name == "azimuthal":
        if isinstance(value, str):
            try:
                value = Azimuthal[value.upper()]
            except KeyError:
                raise ValueError(f"azimuthal is one of "
                                 f"{', '.join(a.name.lower() for a in Azimuthal)}, got "
                                 f"{value!r}") from None
        struct.azimuthal = int(value)
    elif name in ("tolerance", "floor"):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError(f"{name} takes a real number, got {value!r}")
        setattr(struct, name, float(value))
    elif name in RANGES:
        channels = RANGES[name]
        if channels is None:
            target = getattr(struct, name)
            target.min, target.max = _range(name, value)
            return
        per_channel = _channel_ranges(name, value, channels)
        for c, (low, high) in enumerate(per_channel):
            getattr(struct, name)[c].min = low
            getattr(struct, name)[c].max = high
    else:
        raise TypeError(f"unknown scene field {name!r}; the fields are azimuthal, "
                        f"{', '.join(RANGES)}, tolerance, floor")


def _channel_ranges(name: str, value: Any, channels: int) -> List[Tuple[float, float]]:
    """One range for every channel (a number or a pair), or `channels` ranges."""
    if isinstance(value, numbers.Real) or (hasattr(value, "__len__") and len(value) == 2):
        return [_range(name, value)] * channels
    if not hasattr(value, "__len__") or len(value) != channels:
        raise TypeError(f"{name} takes a range (a number or a (min, max) pair) or "
                        f"{channels} of them, got {value!r}")
    return [_range(f"{name}[{c}]", v) for c, v in enumerate(value)]
