"""Plan: which lobes and features a scene can leave out, with a proven bound on
the error (plan.h, docs/plan.md; since 1.2).

    with marschner.Plan(eta=(1.5, 1.6), sigma_a=(0.2, 1.5), tolerance=1e-3) as plan:
        print(plan.info.features, plan.info.error_bound)
        model = plan.model(eta=1.55, sigma_a=(0.3, 0.6, 1.2))

A range is a number (one value) or a (min, max) pair; angles in radians,
sigma_a in 1/radius. The error is |S_plan - S_full| / max(S_full, floor), per
channel and direction pair.
"""

import dataclasses
import numbers
from typing import Tuple

from ._handle import Owned
from ._native import ffi, lib
from .enums import Azimuthal, Feature
from .errors import check
from .model import Model
from .params import Params

_SCENE = "marschner_scene_t"
_INFO = "marschner_plan_info_t"


def _range(name, value):
    """(min, max) from a number or a pair of real numbers."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return (float(value), float(value))
    try:
        low, high = value
    except (TypeError, ValueError):
        raise TypeError(f"{name} takes a number or a (min, max) pair, got {value!r}") from None
    for x in (low, high):
        if isinstance(x, bool) or not isinstance(x, numbers.Real):
            raise TypeError(f"{name} takes real numbers, got {x!r}")
    return (float(low), float(high))


def _scene_ranges():
    """{field: channel count (None for a single range)} of the scene struct."""
    out = {}
    for name, field in ffi.typeof(_SCENE).fields:
        if field.type.kind == "array":
            out[name] = field.type.length
        elif field.type.kind == "struct":
            out[name] = None
    return out


RANGES = _scene_ranges()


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
    """The plan of a scene given as keyword ranges: azimuthal (the models'
    mode), eta, sigma_a (one range for every channel, or three), eccentricity,
    alpha_r, beta_r (R's; TT and TRT take the tied ranges), glint_scale,
    glint_width, glint_fade, glint_limit, theta_i, theta_r (in [-pi/2, pi/2]),
    phi (|phi_r - phi_i| in [0, pi]), tolerance (> 0) and floor (>= 0). A
    field not given keeps marschner_scene_init's value: the default
    parameters, every direction, tolerance 1e-3, floor 0. A wrong range
    raises InvalidSceneError."""

    _kind = "Plan"

    def __init__(self, **scene):
        struct = ffi.new(f"{_SCENE} *")
        check(lib.marschner_scene_init(struct, ffi.sizeof(_SCENE)), "marschner_scene_init")
        for name, value in scene.items():
            _set_scene_field(struct, name, value)
        self._scene = struct
        out = ffi.new("marschner_plan_t **")
        check(lib.marschner_plan_create(struct, out), "marschner_plan_create")
        self._own(out[0], lib.marschner_plan_destroy)

    @property
    def scene(self):
        """The scene as given: {field: (min, max), sigma_a: three pairs, ...}."""
        s = self._scene
        out = {"azimuthal": Azimuthal(s.azimuthal)}
        for name, channels in RANGES.items():
            r = getattr(s, name)
            out[name] = ((r.min, r.max) if channels is None
                         else tuple((r[c].min, r[c].max) for c in range(channels)))
        out["tolerance"] = s.tolerance
        out["floor"] = s.floor
        return out

    @property
    def info(self):
        """The PlanInfo of marschner_plan_get_info."""
        info = ffi.new(f"{_INFO} *")
        info.size = ffi.sizeof(_INFO)
        check(self._call(lib.marschner_plan_get_info, info), "marschner_plan_get_info")
        return PlanInfo(features=Feature(info.features), error_bound=info.error_bound,
                        omit_bound=tuple(info.omit_bound), cost_full=info.cost_full,
                        cost_plan=info.cost_plan, memory=int(info.memory),
                        cells=int(info.cells))

    def model(self, params: "Params | None" = None, **fields) -> Model:
        """The Model of `params` (or of keyword fields over the defaults) with the
        plan's features. OutsideSceneError if a parameter is outside the scene's
        ranges or the azimuthal mode differs; the d'Eon longitudinal raises
        UnsupportedOptionError."""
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

    def __repr__(self):
        return f"<marschner.Plan {'closed' if self.closed else 'open'}>"


def _set_scene_field(struct, name, value):
    if name == "azimuthal":
        if isinstance(value, str):
            value = Azimuthal[value.upper()]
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


def _channel_ranges(name, value, channels):
    """One range for every channel (a number or a pair), or `channels` ranges."""
    if isinstance(value, numbers.Real) or (hasattr(value, "__len__") and len(value) == 2):
        return [_range(name, value)] * channels
    if not hasattr(value, "__len__") or len(value) != channels:
        raise TypeError(f"{name} takes a range (a number or a (min, max) pair) or "
                        f"{channels} of them, got {value!r}")
    return [_range(f"{name}[{c}]", v) for c, v in enumerate(value)]


