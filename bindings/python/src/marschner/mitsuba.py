"""libmarschner as a Mitsuba 3 BSDF (the `mitsuba` package from PyPI): the scalar
RGB variants and the vectorised ones (llvm_ad_rgb, cuda_ad_rgb where a GPU is).

    import marschner.mitsuba                # first: it points Dr.Jit at an LLVM that works
    import mitsuba as mi
    marschner.mitsuba.set_variant("llvm_ad_rgb")   # or mi.set_variant, then register()
    marschner.mitsuba.register()            # the plugin "marschner"
    hair = mi.load_dict({"type": "marschner", "eta": 1.55, "eumelanin": 0.8})

Attach it to Mitsuba's curve shapes (bsplinecurve; linearcurve in the scalar
variants only, see below). The value the BSDF returns is the radiance form with
its cosine, S' cos(theta_i), S' = S / 2, theta_i the longitudinal angle of the
light direction from the fiber's normal plane (docs/tracer.md), which is what
Mitsuba's integrators multiply by; its own `hair` BSDF returns the same kind of
value. mitsuba is imported only when register(), set_variant() or
plugin_class() is called, so marschner imports without it.

In the vectorised variants each of sample, eval, pdf and eval_pdf receives a
whole wavefront and makes one batch call of the library on its active lanes
(docs/mitsuba.md). That needs Dr.Jit's wavefront mode: SymbolicCalls and
SymbolicLoops off, which register() sets (with a warning if they were on); a
call made inside a symbolic scope anyway raises RuntimeError. Dr.Jit's symbolic
calls trace every BSDF of the variant, so while a marschner BSDF exists every
render of that variant must run in wavefront mode, whatever its scene holds.
Adjoint transport (Mitsuba's ptracer and light tracing) is refused: the BSDF
draws towards the light from the eye, and d'Eon's lobe is not reciprocal, so the
adjoint is not the same function.
"""

import math
import os
import threading
import time
import warnings

import numpy as np

from .model import Model
from .params import FIELDS, Params, sigma_a_from_melanin

_ARRAY_PROPS = ("sigma_a", "alpha", "beta", "kk_diffuse", "kk_specular")
_CLASSES = {}
_CLASSES_LOCK = threading.Lock()

# Debian bookworm's libllvm19. Dr.Jit 1.5 emits llvm.maximum, which the LLVM 15 of
# bookworm cannot compile ("LLVM ERROR: Cannot select: f32 = fmaximum", an abort);
# Dr.Jit reads DRJIT_LIBLLVM_PATH once, when drjit is imported.
DEBIAN_LLVM = "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"
_LLVM_MIN_MAJOR = 16
_LLVM_HELP = ("install Debian's libllvm19 (apt-get install libllvm19; scripts/install-deps.sh "
              "does) and import marschner.mitsuba before mitsuba, or set DRJIT_LIBLLVM_PATH "
              f"to an LLVM of version {_LLVM_MIN_MAJOR} or later (Debian's: {DEBIAN_LLVM}) "
              "before Python imports drjit")


def _point_drjit_at_llvm():
    """Sets DRJIT_LIBLLVM_PATH to Debian's libLLVM 19 where it is unset, the file
    exists and drjit is not imported yet (later it would not read it)."""
    import sys
    if ("DRJIT_LIBLLVM_PATH" not in os.environ and "drjit" not in sys.modules
            and os.path.exists(DEBIAN_LLVM)):
        os.environ["DRJIT_LIBLLVM_PATH"] = DEBIAN_LLVM


_point_drjit_at_llvm()


def _check_llvm(dr):
    """A clear error where Dr.Jit's LLVM backend is missing or too old to compile
    what Dr.Jit emits (where it would abort the process at the first render)."""
    if not dr.has_backend(dr.JitBackend.LLVM):
        raise RuntimeError(f"marschner.mitsuba: Dr.Jit's LLVM backend is not available (no "
                           f"libLLVM found): {_LLVM_HELP}")
    version = tuple(dr.detail.llvm_version())
    if version[0] < _LLVM_MIN_MAJOR:
        raise RuntimeError(f"marschner.mitsuba: Dr.Jit loaded libLLVM "
                           f"{'.'.join(map(str, version))}, which cannot compile what Dr.Jit "
                           f"emits (its renders abort with 'LLVM ERROR: Cannot select: f32 = "
                           f"fmaximum'): {_LLVM_HELP}")


def _is_vector(variant):
    return variant.startswith("llvm_") or variant.startswith("cuda_")


def _import_mitsuba():
    try:
        import mitsuba
    except ImportError as e:
        raise ImportError(f"marschner.mitsuba needs the mitsuba package (pip install "
                          f"mitsuba): {e}") from e
    variant = mitsuba.variant()
    if variant is None:
        raise RuntimeError("no Mitsuba variant is set: call marschner.mitsuba.set_variant("
                           "'llvm_ad_rgb') (or mitsuba.set_variant) before "
                           "marschner.mitsuba.register()")
    # The library's S is RGB: spectral and monochrome variants hand a BSDF
    # wavelengths or one channel, and polarised ones Mueller matrices.
    if not variant.endswith("_rgb") or "_mono" in variant or "polarized" in variant:
        raise RuntimeError(f"marschner.mitsuba runs in Mitsuba's RGB variants (scalar_rgb, "
                           f"llvm_ad_rgb, llvm_rgb, cuda_ad_rgb, cuda_rgb): the library "
                           f"evaluates three colour channels, and the variant set is {variant}")
    if variant.startswith("llvm_"):
        import drjit
        _check_llvm(drjit)
    return mitsuba


def set_variant(variant: str) -> None:
    """mitsuba.set_variant(variant) with the checks the plugin needs: for an llvm_*
    variant, an LLVM that can compile Dr.Jit's code (a clear error naming what to
    install otherwise, instead of an abort at the first render)."""
    _point_drjit_at_llvm()
    try:
        import mitsuba
    except ImportError as e:
        raise ImportError(f"marschner.mitsuba needs the mitsuba package (pip install "
                          f"mitsuba): {e}") from e
    try:
        mitsuba.set_variant(variant)
    except ImportError as e:
        if variant.startswith("llvm_"):
            raise RuntimeError(f"marschner.mitsuba: Mitsuba's {variant} variant does not "
                               f"load ({e}): {_LLVM_HELP}") from e
        raise
    _import_mitsuba()


def _wavefront_mode(dr):
    """Turns off Dr.Jit's symbolic calls and loops, so that a Python BSDF receives
    whole evaluated wavefronts; warns where they were on."""
    on = [f.name for f in (dr.JitFlag.SymbolicCalls, dr.JitFlag.SymbolicLoops) if dr.flag(f)]
    if on:
        dr.set_flag(dr.JitFlag.SymbolicCalls, False)
        dr.set_flag(dr.JitFlag.SymbolicLoops, False)
        warnings.warn(f"marschner.mitsuba turned off Dr.Jit's {' and '.join(on)}: the plugin "
                      f"evaluates whole wavefronts through numpy (Dr.Jit's wavefront mode)",
                      stacklevel=3)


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
      section (eccentricity < 1 needs it; a circular fiber ignores it).
    In a vectorised variant it also turns on Dr.Jit's wavefront mode (module
    docstring)."""
    mi = _import_mitsuba()
    if params is not None and not isinstance(params, Params):
        raise TypeError(f"params must be a marschner.Params, got {type(params).__name__}")
    if _is_vector(mi.variant()):
        import drjit
        _wavefront_mode(drjit)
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


class Timing:
    """Where a plugin's time went: `library`, seconds inside the library's batch
    calls; `plugin`, seconds inside the plugin's methods in all (the library's
    included: the rest is numpy and the conversions to and from Dr.Jit); `calls`,
    the methods' calls; `lanes`, the items handed to the library."""

    def __init__(self):
        self.reset()

    def reset(self):
        self.library = self.plugin = 0.0
        self.calls = self.lanes = 0

    def __repr__(self):
        return (f"Timing(library={self.library:.3f} s, plugin={self.plugin:.3f} s, "
                f"calls={self.calls}, lanes={self.lanes})")


def _component_flags(mi):
    Flags = mi.BSDFFlags
    # Glossy both ways (TT leaves through the far side), both sides, and no delta
    # lobe: Mitsuba's integrators then sample emitters as well (MIS).
    return (Flags.GlossyReflection | Flags.GlossyTransmission | Flags.FrontSide
            | Flags.BackSide | Flags.Anisotropic | Flags.NonSymmetric)


def _setup(bsdf, mi, props, defaults):
    """The state both plugin classes share, from the scene's properties."""
    major = props["major_axis"] if "major_axis" in props.keys() else None
    bsdf.params = params_from_props(props, defaults)
    bsdf.model = Model(bsdf.params)
    bsdf.major_axis = None
    if major is not None:
        bsdf.major_axis = np.asarray(_three_numbers("major_axis", major))
        if not np.all(np.isfinite(bsdf.major_axis)) or not bsdf.major_axis.any():
            raise ValueError(f"marschner BSDF: major_axis must be a finite non-zero "
                             f"vector, got {tuple(bsdf.major_axis)}")
    elif bsdf.params.eccentricity != 1.0:
        raise ValueError("marschner BSDF: an elliptical fiber (eccentricity "
                         f"{bsdf.params.eccentricity}) needs major_axis, a "
                         "world-space vector orienting its cross section")
    component = _component_flags(mi)
    bsdf.m_components = [component]
    bsdf.m_flags = component
    bsdf.timing = Timing()


class _TimedModel:
    """A Model whose direction calls add their seconds and items to a Timing (the
    scalar plugin's; the wavefront one times its calls itself)."""

    def __init__(self, model, timing):
        self._model, self._timing = model, timing

    def _timed(self, name, *args):
        start = time.perf_counter()
        try:
            return getattr(self._model, name)(*args)
        finally:
            self._timing.library += time.perf_counter() - start
            self._timing.lanes += 1

    def sample_dirs(self, *args):
        return self._timed("sample_dirs", *args)

    def eval_dirs(self, *args):
        return self._timed("eval_dirs", *args)

    def pdf_dirs(self, *args):
        return self._timed("pdf_dirs", *args)

    def __getattr__(self, name):
        return getattr(self._model, name)


def _check_mode(mi, ctx):
    if ctx.mode != mi.TransportMode.Radiance:
        raise NotImplementedError(
            "marschner BSDF: radiance transport only (paths traced from the camera, as "
            "Mitsuba's path, direct and volpath integrators do); adjoint transport "
            "(ptracer, light paths) is refused: the BSDF draws omega_i towards the light "
            "given omega_r towards the eye, and d'Eon's lobe is not reciprocal")


def _axis_from(dp_dv, dp_du):
    """The fiber's axis from a bsplinecurve hit's derivatives: Mitsuba's dp_dv leans
    off the axis by a few degrees towards dp_du (the way round the tube, which is
    across the axis), so that part is taken out (left within 3e-7 of the axis)."""
    across = np.dot(dp_du, dp_du)
    return dp_dv - (np.dot(dp_dv, dp_du) / across) * dp_du if across > 0 else dp_dv


def _to_string(p):
    return (f"MarschnerBSDF[eta={p.eta}, sigma_a={p.sigma_a}, "
            f"azimuthal={p.azimuthal.name}, longitudinal={p.longitudinal.name}]")


def _make_class(mi):
    if _is_vector(mi.variant()):
        return _make_vector_class(mi)
    return _make_scalar_class(mi)


def _make_scalar_class(mi):
    Flags = mi.BSDFFlags
    linear_curve = int(mi.ShapeType.LinearCurve)

    class MarschnerBSDF(mi.BSDF):
        """libmarschner's fiber BCSDF, one interaction a call; see
        marschner.mitsuba.register."""

        def __init__(self, props, defaults=None):
            mi.BSDF.__init__(self, props)
            _setup(self, mi, props, defaults)
            self.model = _TimedModel(self.model, self.timing)
            self._segments = {}  # linearcurve shapes' control points, by shape
            self._segments_lock = threading.Lock()

        # -- the fiber frame ---------------------------------------------------

        def _tangent_world(self, si):
            # Both curve shapes' parameter v runs along the fiber, root to tip; Mitsuba
            # 3.9's linearcurve leaves dp_dv zero, so its segment gives the axis.
            d = np.array((si.dp_dv[0], si.dp_dv[1], si.dp_dv[2]), dtype=np.float64)
            if d.any():
                return _axis_from(d, np.array((si.dp_du[0], si.dp_du[1], si.dp_du[2]),
                                              dtype=np.float64))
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
            _check_mode(mi, ctx)
            wr, tangent, v = self._frame(si)
            # Mitsuba's three uniforms, each at its full precision (sample.h).
            u = (float(sample1), float(sample2[0]), float(sample2[1]))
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
            _check_mode(mi, ctx)
            wr, tangent, v = self._frame(si)
            rgb = self._value(np.array((wo[0], wo[1], wo[2])), wr, tangent, v)
            return mi.Color3f(float(rgb[0]), float(rgb[1]), float(rgb[2]))

        def pdf(self, ctx, si, wo, active=True):
            if not active or not ctx.is_enabled(Flags.Glossy, 0):
                return 0.0
            _check_mode(mi, ctx)
            wr, tangent, v = self._frame(si)
            return float(self.model.pdf_dirs(np.array((wo[0], wo[1], wo[2])), wr, tangent, v))

        def eval_pdf(self, ctx, si, wo, active=True):
            if not active or not ctx.is_enabled(Flags.Glossy, 0):
                return mi.Color3f(0.0), 0.0
            _check_mode(mi, ctx)
            wr, tangent, v = self._frame(si)
            wi = np.array((wo[0], wo[1], wo[2]))
            rgb = self._value(wi, wr, tangent, v)
            pdf = float(self.model.pdf_dirs(wi, wr, tangent, v))
            return mi.Color3f(float(rgb[0]), float(rgb[1]), float(rgb[2])), pdf

        def traverse(self, callback):
            pass  # the parameters live in the C model, which is immutable

        def to_string(self):
            return _to_string(self.params)

    return MarschnerBSDF


# The library's batch calls run without the GIL: a wavefront's call is split over the
# machine's cores (Dr.Jit's own threads are idle while the BSDF runs).
_POOL = None
_POOL_LOCK = threading.Lock()
_MIN_CHUNK = 4096


def _cores():
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def _split_call(call, n, *arrays):
    """call(*arrays) on row ranges of `n` rows run on the cores at once, the results
    (a tuple of arrays or one array) joined in order. None arrays are passed as None."""
    parts = min(_cores(), n // _MIN_CHUNK)
    if parts <= 1:
        return call(*arrays)
    global _POOL
    with _POOL_LOCK:
        if _POOL is None:
            from concurrent.futures import ThreadPoolExecutor
            _POOL = ThreadPoolExecutor(max_workers=_cores(), thread_name_prefix="marschner")
    edges = np.linspace(0, n, parts + 1).astype(np.int64)
    futures = [_POOL.submit(call, *[None if a is None else a[lo:hi] for a in arrays])
               for lo, hi in zip(edges[:-1], edges[1:])]
    results = [f.result() for f in futures]
    if isinstance(results[0], tuple):
        return tuple(np.concatenate(r) for r in zip(*results))
    return np.concatenate(results)


def _columns(x, n):
    """A Dr.Jit 3-vector of width 1 or n as numpy float32 columns, shape (3, n)."""
    a = np.asarray(x.numpy()).reshape(3, -1)
    return a if a.shape[1] == n else np.broadcast_to(a, (3, n))


def _values(x, n, dtype):
    """A Dr.Jit array (or a Python scalar) of width 1 or n as numpy, shape (n,)."""
    if isinstance(x, (bool, int, float)):
        return np.full(n, x, dtype=dtype)
    a = np.asarray(x.numpy(), dtype=dtype).reshape(-1)
    return a if a.shape[0] == n else np.broadcast_to(a, (n,))


def _rows(columns, lanes):
    """The chosen lanes of (3, n) columns as float64 rows, (len(lanes), 3), contiguous:
    the one copy a library call's input needs."""
    return np.ascontiguousarray(columns[:, lanes].T, dtype=np.float64)


def _scatter(n, lanes, rows):
    """Float32 columns (3, n), zero but on `lanes`, which take `rows` ((k, 3))."""
    out = np.zeros((3, n), dtype=np.float32)
    out[:, lanes] = rows.T
    return out


def _make_vector_class(mi):
    import drjit as dr
    Flags = mi.BSDFFlags
    reflection, transmission = int(Flags.GlossyReflection), int(Flags.GlossyTransmission)

    class MarschnerWavefrontBSDF(mi.BSDF):
        """libmarschner's fiber BCSDF over whole wavefronts (Dr.Jit's wavefront
        mode): each method converts its wavefront to numpy once, hands the active
        lanes to one batch call of the library and scatters the results back."""

        def __init__(self, props, defaults=None):
            mi.BSDF.__init__(self, props)
            _setup(self, mi, props, defaults)

        def _lanes(self, ctx, si, active, wo=None, sample1=None, sample2=None):
            """The wavefront's lanes for the library: (n, lanes, wr, tangent, v, extra)
            with `lanes` the indices of the active lanes with non-zero directions,
            wr, tangent and v (or None) their local vectors as float64 rows; extra is
            (wo rows, cos theta_i) given wo, (uniform rows,) given the samples."""
            if dr.flag(dr.JitFlag.SymbolicScope):
                raise RuntimeError(
                    "marschner BSDF: called inside a symbolic Dr.Jit scope, where no value "
                    "can reach numpy: turn off dr.JitFlag.SymbolicCalls and SymbolicLoops "
                    "(marschner.mitsuba.register() does) and render again")
            _check_mode(mi, ctx)
            # The axis as _axis_from takes it: dp_dv less its part along dp_du.
            du, dv = si.dp_du, si.dp_dv
            across = dr.squared_norm(du)
            tangent = si.to_local(dv - du * dr.select(across > 0, dr.dot(dv, du) / across, 0.0))
            axis = None if self.major_axis is None else si.to_local(mi.Vector3f(self.major_axis))
            act = active if isinstance(active, bool) else mi.Bool(active)
            pending = [si.wi, tangent] + ([] if isinstance(act, bool) else [act])
            if axis is not None:
                pending.append(axis)
            if wo is not None:
                # cos theta_i as the length of wo across the axis, accurate near the
                # axis; wo = 0 (an inactive lane) is left out below.
                length = dr.norm(wo) * dr.norm(tangent)
                cos_i = dr.norm(dr.cross(wo, tangent)) / dr.select(length > 0, length, 1.0)
                pending += [wo, cos_i]
            if sample1 is not None:
                pending += [sample1, sample2]
            dr.eval(*pending)  # one kernel for what the BSDF reads
            n = max(dr.width(x) for x in pending)
            wr_c, t_c = _columns(si.wi, n), _columns(tangent, n)
            on = _values(act, n, bool)
            has_axis = np.any(t_c != 0.0, axis=0)
            if np.any(on & ~has_axis):
                raise ValueError("marschner BSDF: an interaction has no fiber direction "
                                 "(dp_dv is zero): in the vectorised variants attach the BSDF "
                                 "to a bsplinecurve (Mitsuba 3.9's linearcurve leaves dp_dv "
                                 "zero; the scalar variants read its segments)")
            # Inactive lanes come with zero directions, which the library refuses.
            keep = on & np.any(wr_c != 0.0, axis=0)
            if wo is not None:
                wo_c = _columns(wo, n)
                keep &= np.any(wo_c != 0.0, axis=0)
            lanes = np.flatnonzero(keep)
            v = None if axis is None else _rows(_columns(axis, n), lanes)
            if wo is not None:
                extra = (_rows(wo_c, lanes), _values(cos_i, n, np.float64)[lanes])
            elif sample1 is not None:
                u = np.empty((len(lanes), 3))
                u[:, 0] = _values(sample1, n, np.float64)[lanes]
                u[:, 1:] = _columns_2(sample2, n)[:, lanes].T
                extra = (u,)
            else:
                extra = ()
            return n, lanes, _rows(wr_c, lanes), _rows(t_c, lanes), v, extra

        def _value(self, wi, cos_i, wr, tangent, v):
            """S' cos(theta_i) for rows of local vectors, and the library's seconds."""
            start = time.perf_counter()
            s = _split_call(self.model.eval_dirs, len(wi), wi, wr, tangent, v)
            return 0.5 * s * cos_i[:, None], time.perf_counter() - start

        def _pdf(self, wi, wr, tangent, v):
            start = time.perf_counter()
            pdf = _split_call(self.model.pdf_dirs, len(wi), wi, wr, tangent, v)
            return pdf, time.perf_counter() - start

        def _count(self, start, library, lanes):
            self.timing.plugin += time.perf_counter() - start
            self.timing.library += library
            self.timing.calls += 1
            self.timing.lanes += lanes

        def sample(self, ctx, si, sample1, sample2, active=True):
            n = dr.width(si.wi)
            if not ctx.is_enabled(Flags.Glossy, 0):
                return dr.zeros(mi.BSDFSample3f, n), dr.zeros(mi.Color3f, n)
            start = time.perf_counter()
            n, lanes, wr, tangent, v, (u,) = self._lanes(ctx, si, active, sample1=sample1,
                                                         sample2=sample2)
            # Mitsuba's three uniforms, each at its full precision (sample.h).
            t0 = time.perf_counter()
            wi, pdf, weight = _split_call(self.model.sample_dirs, len(lanes), wr, tangent, v, u)
            library = time.perf_counter() - t0
            finite = (np.isfinite(pdf) & np.all(np.isfinite(weight), axis=1)
                      & np.all(np.isfinite(wi), axis=1))
            if not finite.all():
                bad = int(np.flatnonzero(~finite)[0])
                raise ArithmeticError(f"marschner BSDF: sample_dirs returned a non-finite "
                                      f"sample (wi {tuple(wi[bad])}, pdf {pdf[bad]}, weight "
                                      f"{tuple(weight[bad])}) for wr {tuple(wr[bad])}, "
                                      f"tangent {tuple(tangent[bad])}, u {tuple(u[bad])}")
            # A sample the sampler could not use ends its path (pdf 0, weight 0).
            usable = (pdf > 0.0) & np.any(weight > 0.0, axis=1)
            keep = lanes[usable]
            wo_c = _scatter(n, keep, wi[usable])
            pdf_all = np.zeros(n, dtype=np.float32)
            pdf_all[keep] = pdf[usable]
            same_side = (wi[usable, 2] > 0) == (wr[usable, 2] > 0)
            kind = np.full(n, reflection, dtype=np.uint32)
            kind[keep] = np.where(same_side, reflection, transmission)
            bs = dr.zeros(mi.BSDFSample3f, n)
            bs.wo = mi.Vector3f(wo_c)
            bs.pdf = mi.Float(pdf_all)
            bs.eta = mi.Float(1.0)
            bs.sampled_type = mi.UInt32(kind)
            bs.sampled_component = mi.UInt32(0)
            result = mi.Color3f(_scatter(n, keep, weight[usable]))
            self._count(start, library, len(lanes))
            return bs, result

        def eval(self, ctx, si, wo, active=True):
            n = dr.width(si.wi)
            if not ctx.is_enabled(Flags.Glossy, 0):
                return dr.zeros(mi.Color3f, n)
            start = time.perf_counter()
            n, lanes, wr, tangent, v, (wi, cos_i) = self._lanes(ctx, si, active, wo)
            rgb, library = self._value(wi, cos_i, wr, tangent, v)
            self._count(start, library, len(lanes))
            return mi.Color3f(_scatter(n, lanes, rgb))

        def pdf(self, ctx, si, wo, active=True):
            n = dr.width(si.wi)
            if not ctx.is_enabled(Flags.Glossy, 0):
                return dr.zeros(mi.Float, n)
            start = time.perf_counter()
            n, lanes, wr, tangent, v, (wi, _) = self._lanes(ctx, si, active, wo)
            pdf, library = self._pdf(wi, wr, tangent, v)
            pdf_all = np.zeros(n, dtype=np.float32)
            pdf_all[lanes] = pdf
            self._count(start, library, len(lanes))
            return mi.Float(pdf_all)

        def eval_pdf(self, ctx, si, wo, active=True):
            n = dr.width(si.wi)
            if not ctx.is_enabled(Flags.Glossy, 0):
                return dr.zeros(mi.Color3f, n), dr.zeros(mi.Float, n)
            start = time.perf_counter()
            n, lanes, wr, tangent, v, (wi, cos_i) = self._lanes(ctx, si, active, wo)
            rgb, library = self._value(wi, cos_i, wr, tangent, v)
            pdf, seconds = self._pdf(wi, wr, tangent, v)
            pdf_all = np.zeros(n, dtype=np.float32)
            pdf_all[lanes] = pdf
            self._count(start, library + seconds, len(lanes))
            return mi.Color3f(_scatter(n, lanes, rgb)), mi.Float(pdf_all)

        def traverse(self, callback):
            pass  # the parameters live in the C model, which is immutable

        def to_string(self):
            return _to_string(self.params)

    return MarschnerWavefrontBSDF


def _columns_2(x, n):
    """A Dr.Jit 2-vector (Point2f) of width 1 or n as numpy columns, shape (2, n)."""
    a = np.asarray(x.numpy()).reshape(2, -1)
    return a if a.shape[1] == n else np.broadcast_to(a, (2, n))
