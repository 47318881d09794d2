"""libmarschner as a Mitsuba 3 BSDF (the `mitsuba` package from PyPI, scalar RGB variants).

    import mitsuba as mi, marschner.mitsuba
    mi.set_variant("scalar_rgb")
    marschner.mitsuba.register()            # the plugin "marschner"
    hair = mi.load_dict({"type": "marschner", "eta": 1.55, "eumelanin": 0.8})

Attach it to Mitsuba's curve shapes (bsplinecurve, linearcurve). The value the
BSDF returns is the radiance form with its cosine, S' cos(theta_i), S' = S / 2,
theta_i the longitudinal angle of the light direction from the fiber's normal
plane (docs/tracer.md), which is what Mitsuba's integrators multiply by; its
own `hair` BSDF returns the same kind of value. mitsuba is imported only when
register() or plugin_class() is called, so marschner imports without it.
"""

import math
import threading

import numpy as np

from .model import Model
from .params import FIELDS, Params, sigma_a_from_melanin

_ARRAY_PROPS = ("sigma_a", "alpha", "beta", "kk_diffuse", "kk_specular")
_CLASSES = {}
_CLASSES_LOCK = threading.Lock()


def _import_mitsuba():
    try:
        import mitsuba
    except ImportError as e:
        raise ImportError(f"marschner.mitsuba needs the mitsuba package (pip install "
                          f"mitsuba): {e}") from e
    variant = mitsuba.variant()
    if variant is None:
        raise RuntimeError("no Mitsuba variant is set: call mitsuba.set_variant('scalar_rgb') "
                           "before marschner.mitsuba.register()")
    # The plugin evaluates one interaction a call through numpy; JIT variants hand it
    # whole wavefronts of symbolic arrays, spectral variants wavelengths, not RGB.
    if not variant.startswith("scalar_") or not variant.endswith("_rgb"):
        raise RuntimeError(f"marschner.mitsuba works in the scalar RGB variants "
                           f"(scalar_rgb, scalar_mono_rgb is not one); the variant is {variant}")
    return mitsuba


def register(name: str = "marschner", params: "Params | None" = None) -> None:
    """Registers the BSDF plugin `name` with mi.register_bsdf for the current
    variant. `params`, if given, are the defaults that a scene's properties
    then override. Properties (library units: radians, fiber radii):
      any scalar field of marschner.Params by its name (eta, eccentricity,
      glint_scale, glint_width, ...); enum fields by name ("azimuthal": "exact",
      "longitudinal": "deon", "glint_mode": "conserve", "kind");
      "features": an int or names joined by "|" ("R|TT|TRT|GLINTS");
      sigma_a, alpha, beta: three numbers (a list or an rgb);
      "eumelanin", "pheomelanin" in place of sigma_a;
      "alpha_r", "beta_r": the R lobe's shift and width, TT and TRT set from
      them by the paper's ratios (alpha -1/2 and -3/2, beta 1/2 and 2);
      "major_axis": a world-space vector orienting an elliptical fiber's cross
      section (eccentricity < 1 needs it; a circular fiber ignores it)."""
    mi = _import_mitsuba()
    if params is not None and not isinstance(params, Params):
        raise TypeError(f"params must be a marschner.Params, got {type(params).__name__}")
    cls = plugin_class()
    defaults = params
    mi.register_bsdf(name, lambda props: cls(props, defaults))


def plugin_class():
    """The mi.BSDF subclass for the current variant (made once a variant)."""
    mi = _import_mitsuba()
    variant = mi.variant()
    with _CLASSES_LOCK:
        if variant not in _CLASSES:
            _CLASSES[variant] = _make_class(mi)
        return _CLASSES[variant]


def params_from_props(props, defaults: "Params | None" = None) -> Params:
    """marschner.Params from a Mitsuba Properties object (see register)."""
    fields = {}
    names = set(props.keys())

    def take(key):
        names.discard(key)
        return props[key]

    for key in list(names):
        if key in FIELDS and key not in _ARRAY_PROPS and key != "features":
            fields[key] = take(key)
    for key in _ARRAY_PROPS:
        if key in names:
            fields[key] = _three_numbers(key, take(key))
    if "features" in names:
        fields["features"] = _features(take("features"))
    if "eumelanin" in names or "pheomelanin" in names:
        if "sigma_a" in fields:
            raise ValueError("marschner BSDF: give sigma_a or eumelanin/pheomelanin, not both")
        eumelanin = float(take("eumelanin")) if "eumelanin" in names else 0.0
        pheomelanin = float(take("pheomelanin")) if "pheomelanin" in names else 0.0
        fields["sigma_a"] = sigma_a_from_melanin(eumelanin, pheomelanin)
    for key, ratios in (("alpha_r", (1.0, -0.5, -1.5)), ("beta_r", (1.0, 0.5, 2.0))):
        if key in names:
            if key[:-2] in fields:
                raise ValueError(f"marschner BSDF: give {key[:-2]} or {key}, not both")
            value = _real(key, take(key))
            fields[key[:-2]] = tuple(value * r for r in ratios)
    names.discard("major_axis")
    if names:
        raise ValueError(f"marschner BSDF: unknown properties {sorted(names)}; it takes "
                         f"the fields of marschner.Params, eumelanin, pheomelanin, alpha_r, "
                         f"beta_r and major_axis")
    base = defaults if defaults is not None else Params()
    return base.replace(**fields)


def _real(key, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"marschner BSDF: {key} takes a number, got {type(value).__name__}")
    return float(value)


def _three_numbers(key, value):
    if isinstance(value, str):
        parts = value.replace(",", " ").split()
    else:
        try:
            parts = [value[k] for k in range(len(value))]
        except TypeError:
            parts = [value] * 3  # one number for all three
    try:
        numbers = tuple(float(x) for x in parts)
    except (TypeError, ValueError):
        raise ValueError(f"marschner BSDF: {key} takes three numbers, got {value!r}") from None
    if len(numbers) != 3:
        raise ValueError(f"marschner BSDF: {key} takes three numbers, got {len(numbers)}")
    return numbers


def _features(value):
    from .enums import Feature
    if isinstance(value, int) and not isinstance(value, bool):
        return value
    if not isinstance(value, str):
        raise TypeError(f"marschner BSDF: features takes an int or names such as "
                        f"\"R|TT|TRT\", got {type(value).__name__}")
    bits = 0
    for part in value.split("|"):
        part = part.strip().upper()
        try:
            bits |= int(Feature[part])
        except KeyError:
            raise ValueError(f"marschner BSDF: features: no feature {part!r}; they are "
                             f"{', '.join(f.name for f in Feature)}") from None
    return bits


def _split_uniform(x):
    """Two uniforms in [0, 1) from one: its top 12 bits and the 12 after them (a
    float32 uniform has 24), since Mitsuba hands a BSDF three and sample_dirs takes four."""
    scaled = min(max(float(x), 0.0), 1.0 - 2.0 ** -24) * 4096.0
    high = math.floor(scaled)
    return (high + 0.5) / 4096.0, scaled - high


def _make_class(mi):
    Flags = mi.BSDFFlags
    # Glossy both ways (TT leaves through the far side), both sides, and no delta
    # lobe: Mitsuba's integrators then sample emitters as well (MIS).
    component = (Flags.GlossyReflection | Flags.GlossyTransmission | Flags.FrontSide
                 | Flags.BackSide | Flags.Anisotropic | Flags.NonSymmetric)
    linear_curve = int(mi.ShapeType.LinearCurve)

    class MarschnerBSDF(mi.BSDF):
        """libmarschner's fiber BCSDF; see marschner.mitsuba.register."""

        def __init__(self, props, defaults=None):
            mi.BSDF.__init__(self, props)
            major = props["major_axis"] if "major_axis" in props.keys() else None
            self.params = params_from_props(props, defaults)
            self.model = Model(self.params)
            self.major_axis = None
            if major is not None:
                self.major_axis = np.asarray(_three_numbers("major_axis", major))
                if not np.all(np.isfinite(self.major_axis)) or not self.major_axis.any():
                    raise ValueError(f"marschner BSDF: major_axis must be a finite non-zero "
                                     f"vector, got {tuple(self.major_axis)}")
            elif self.params.eccentricity != 1.0:
                raise ValueError("marschner BSDF: an elliptical fiber (eccentricity "
                                 f"{self.params.eccentricity}) needs major_axis, a "
                                 "world-space vector orienting its cross section")
            self.m_components = [component]
            self.m_flags = component
            self._segments = {}  # linearcurve shapes' control points, by shape
            self._segments_lock = threading.Lock()

        # -- the fiber frame ---------------------------------------------------

        def _tangent_world(self, si):
            # Both curve shapes' parameter v runs along the fiber, root to tip; Mitsuba
            # 3.9's linearcurve leaves dp_dv zero, so its segment gives the axis.
            d = si.dp_dv
            if d[0] != 0 or d[1] != 0 or d[2] != 0:
                return np.array((d[0], d[1], d[2]))
            shape = si.shape
            if shape is not None and int(shape.shape_type()) == linear_curve:
                points, indices = self._linear_segments(shape)
                k = int(indices[int(si.prim_index)])
                return points[k + 1] - points[k]
            raise ValueError("marschner BSDF: the interaction has no fiber direction "
                             "(dp_dv is zero and the shape is not a linearcurve): attach "
                             "the BSDF to a bsplinecurve or linearcurve shape")

        def _linear_segments(self, shape):
            key = id(shape)
            with self._segments_lock:
                entry = self._segments.get(key)
                if entry is None or entry[0] is not shape:
                    state = mi.traverse(shape)
                    points = np.array(state["control_points"], dtype=np.float64)
                    points = points.reshape(-1, 4)[:, :3]
                    indices = np.array(state["segment_indices"], dtype=np.int64)
                    entry = (shape, points, indices)
                    self._segments[key] = entry
            return entry[1], entry[2]

        def _frame(self, si):
            """wr, tangent and v (or None) in the interaction's local frame."""
            t = self._tangent_world(si)
            frame = si.sh_frame
            s, tt, n = frame.s, frame.t, frame.n
            basis = np.array(((s[0], s[1], s[2]), (tt[0], tt[1], tt[2]), (n[0], n[1], n[2])))
            tangent = basis @ t
            v = None if self.major_axis is None else basis @ self.major_axis
            wr = np.array((si.wi[0], si.wi[1], si.wi[2]))
            return wr, tangent, v

        def _check_mode(self, ctx):
            if ctx.mode != mi.TransportMode.Radiance:
                raise NotImplementedError("marschner BSDF: radiance transport only (paths "
                                          "traced from the camera)")

        def _value(self, wi, wr, tangent, v):
            """S' cos(theta_i) at local directions (numpy)."""
            s = self.model.eval_dirs(wi, wr, tangent, v)
            sin_theta_i = np.dot(wi, tangent) / math.sqrt(np.dot(wi, wi) * np.dot(tangent, tangent))
            return 0.5 * s * math.sqrt(max(0.0, 1.0 - sin_theta_i * sin_theta_i))

        # -- Mitsuba's BSDF interface ------------------------------------------

        def sample(self, ctx, si, sample1, sample2, active=True):
            bs = mi.BSDFSample3f()
            if not active or not ctx.is_enabled(Flags.Glossy, 0):
                return bs, mi.Color3f(0.0)
            self._check_mode(ctx)
            wr, tangent, v = self._frame(si)
            u = (*_split_uniform(sample1), float(sample2[0]), float(sample2[1]))
            wi, pdf, weight = self.model.sample_dirs(wr, tangent, v, u)
            pdf = float(pdf)
            if not (math.isfinite(pdf) and np.all(np.isfinite(weight)) and np.all(np.isfinite(wi))):
                raise ArithmeticError(f"marschner BSDF: sample_dirs returned a non-finite "
                                      f"sample (wi {tuple(wi)}, pdf {pdf}, weight "
                                      f"{tuple(weight)}) for wr {tuple(wr)}, tangent "
                                      f"{tuple(tangent)}, u {u}")
            if pdf <= 0.0 or not np.any(weight > 0.0):
                return bs, mi.Color3f(0.0)  # a sample the sampler could not use
            bs.wo = mi.Vector3f(float(wi[0]), float(wi[1]), float(wi[2]))
            bs.pdf = pdf
            bs.eta = 1.0
            same_side = (wi[2] > 0) == (wr[2] > 0)
            bs.sampled_type = int(Flags.GlossyReflection if same_side
                                  else Flags.GlossyTransmission)
            bs.sampled_component = 0
            return bs, mi.Color3f(float(weight[0]), float(weight[1]), float(weight[2]))

        def eval(self, ctx, si, wo, active=True):
            if not active or not ctx.is_enabled(Flags.Glossy, 0):
                return mi.Color3f(0.0)
            self._check_mode(ctx)
            wr, tangent, v = self._frame(si)
            rgb = self._value(np.array((wo[0], wo[1], wo[2])), wr, tangent, v)
            return mi.Color3f(float(rgb[0]), float(rgb[1]), float(rgb[2]))

        def pdf(self, ctx, si, wo, active=True):
            if not active or not ctx.is_enabled(Flags.Glossy, 0):
                return 0.0
            self._check_mode(ctx)
            wr, tangent, v = self._frame(si)
            return float(self.model.pdf_dirs(np.array((wo[0], wo[1], wo[2])), wr, tangent, v))

        def eval_pdf(self, ctx, si, wo, active=True):
            if not active or not ctx.is_enabled(Flags.Glossy, 0):
                return mi.Color3f(0.0), 0.0
            self._check_mode(ctx)
            wr, tangent, v = self._frame(si)
            wi = np.array((wo[0], wo[1], wo[2]))
            rgb = self._value(wi, wr, tangent, v)
            pdf = float(self.model.pdf_dirs(wi, wr, tangent, v))
            return mi.Color3f(float(rgb[0]), float(rgb[1]), float(rgb[2])), pdf

        def traverse(self, callback):
            pass  # the parameters live in the C model, which is immutable

        def to_string(self):
            p = self.params
            return (f"MarschnerBSDF[eta={p.eta}, sigma_a={p.sigma_a}, "
                    f"azimuthal={p.azimuthal.name}, longitudinal={p.longitudinal.name}]")

    return MarschnerBSDF
