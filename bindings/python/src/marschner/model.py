"""Model: an immutable libmarschner model, evaluated over numpy arrays.

The C model is freed by close() (or leaving a `with` block) and, failing that,
when the Python object is collected. Any number of threads may evaluate one
Model at once; the C calls run without the GIL. close() while other threads
are evaluating waits for none of them: the last call in flight frees the model.
"""

from __future__ import annotations

from typing import (TYPE_CHECKING, Any, Callable, Iterable, List, Literal, Optional, Sequence,
                    Tuple, Union, overload)

import numpy as np
import numpy.typing as npt

from . import _arrays
from ._handle import Owned
from ._native import ffi, lib
from .errors import check, check_batch
from .params import (AzimuthalLike, FeatureLike, GlintModeLike, KindLike, LongitudinalLike,
                     Pair, Params, Real, Triple, _show)

if TYPE_CHECKING:
    from .enums import Param

_LOBES = lib.MARSCHNER_LOBE_COUNT
_CHANNELS = lib.MARSCHNER_CHANNEL_COUNT

Array = npt.NDArray[np.float64]


def want_lobes(lobes: object) -> bool:
    """The `lobes` flag of the eval calls: True or False, nothing else (a string
    such as "TRRT" would be true)."""
    if isinstance(lobes, (bool, np.bool_)):
        return bool(lobes)
    raise TypeError(f"lobes takes True or False: whether to return each lobe's share "
                    f"(R, TT, TRT) beside S; got {lobes!r}")


def _destroy(model: Any) -> None:
    lib.marschner_model_destroy(model)


class Model(Owned):
    """A model made from Params (or from keyword fields over the defaults).

    eval_angles and eval_dirs take numpy arrays (or anything np.asarray takes)
    of any shapes that broadcast together and return S, the BCSDF in 1/sr, with
    shape (..., 3) for RGB, and with lobes=True also its per-lobe shares with
    shape (..., 3, 3): [..., lobe, channel], lobe R, TT, TRT.
    Lifetime (close, `with`, calls in flight on other threads): _handle.Owned.
    """

    _kind = "Model"

    def __init__(self, params: Optional[Params] = None, *, eta: Optional[Real] = None,
                 sigma_a: Optional[Triple] = None, eccentricity: Optional[Real] = None,
                 alpha: Optional[Triple] = None, beta: Optional[Triple] = None,
                 glint_scale: Optional[Real] = None, glint_width: Optional[Real] = None,
                 glint_fade: Optional[Real] = None, glint_limit: Optional[Real] = None,
                 kind: Optional[KindLike] = None, azimuthal: Optional[AzimuthalLike] = None,
                 kk_diffuse: Optional[Triple] = None, kk_specular: Optional[Triple] = None,
                 kk_exponent: Optional[Real] = None, features: Optional[FeatureLike] = None,
                 longitudinal: Optional[LongitudinalLike] = None,
                 glint_mode: Optional[GlintModeLike] = None,
                 melanin: Optional[Pair] = None) -> None:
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
        check(lib.marschner_model_create(params._struct, out), "marschner_model_create")
        self._own(out[0], _destroy)

    # -- queries ------------------------------------------------------------

    @property
    def params(self) -> Params:
        """A copy of the model's parameters, as the library stored them."""
        struct = ffi.new("marschner_params_t *")
        struct.size = ffi.sizeof("marschner_params_t")
        handle = self._acquire()
        try:
            check(lib.marschner_model_get_params(handle, struct),
                  "marschner_model_get_params")
        finally:
            self._release()
        return Params._from_struct(struct)

    def __reduce__(self) -> Tuple[Any, Tuple[Params]]:
        # A copy for another process is a new model with the same parameters.
        return (Model, (self.params,))

    def __repr__(self) -> str:
        if self._closing:
            return "<marschner.Model closed>"
        changed = self.params.changed()
        shown = ", ".join(f"{k}={_show(v)}" for k, v in changed.items())
        return f"<marschner.Model {shown or 'with the default parameters'}>"

    # -- evaluation ---------------------------------------------------------

    @overload
    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: Literal[False] = False, out: Optional[Array] = None,
                    lobes_out: None = None) -> Array:
        ...

    @overload
    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: Literal[True], out: Optional[Array] = None,
                    lobes_out: Optional[Array] = None) -> Tuple[Array, Array]:
        ...

    @overload
    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: bool, out: Optional[Array] = None,
                    lobes_out: Optional[Array] = None) -> Union[Array, Tuple[Array, Array]]:
        ...

    def eval_angles(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                    theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, *,
                    lobes: bool = False, out: Optional[Array] = None,
                    lobes_out: Optional[Array] = None) -> Union[Array, Tuple[Array, Array]]:
        """S for directions given as fiber-frame angles in radians: omega_i =
        (theta_i, phi_i) towards the light, omega_r = (theta_r, phi_r) towards
        the eye; theta in [-pi/2, pi/2] from the normal plane towards the tip.

        The four broadcast together to a shape B; the result is rgb of shape
        B + (3,), and with lobes=True the pair (rgb, lobes), lobes of shape
        B + (3, 3) (lobe R, TT, TRT; lobes takes True or False only). `out` and
        `lobes_out`, if given, must be C-contiguous float64 arrays of exactly
        those shapes and are filled and returned."""
        names = ("theta_i", "phi_i", "theta_r", "phi_r")
        inputs = [_arrays.as_real_array(n, x)
                  for n, x in zip(names, (theta_i, phi_i, theta_r, phi_r))]
        shape = _arrays.broadcast_shape(names, [a.shape for a in inputs])
        flats = [_arrays.flat_float64(a, shape) for a in inputs]

        def call(handle: Any, n: int, ins: List[Any], rgb: Any, lob: Any) -> int:
            return int(lib.marschner_eval_angles_batch(handle, n, *ins, rgb, lob))

        def locate(handle: Any, n: int, ins: List[Any], index: Any) -> int:
            return int(lib.marschner_check_angles_batch(n, *ins, index))

        return self._run(shape, names, flats, 1, want_lobes(lobes), out, lobes_out, call,
                         "marschner_eval_angles_batch", locate)

    @overload
    def eval_dirs(self, wi: npt.ArrayLike, wr: npt.ArrayLike, tangent: npt.ArrayLike,
                  v: Optional[npt.ArrayLike] = None, *, lobes: Literal[False] = False,
                  out: Optional[Array] = None, lobes_out: None = None) -> Array:
        ...

    @overload
    def eval_dirs(self, wi: npt.ArrayLike, wr: npt.ArrayLike, tangent: npt.ArrayLike,
                  v: Optional[npt.ArrayLike] = None, *, lobes: Literal[True],
                  out: Optional[Array] = None,
                  lobes_out: Optional[Array] = None) -> Tuple[Array, Array]:
        ...

    @overload
    def eval_dirs(self, wi: npt.ArrayLike, wr: npt.ArrayLike, tangent: npt.ArrayLike,
                  v: Optional[npt.ArrayLike] = None, *, lobes: bool,
                  out: Optional[Array] = None,
                  lobes_out: Optional[Array] = None) -> Union[Array, Tuple[Array, Array]]:
        ...

    def eval_dirs(self, wi: npt.ArrayLike, wr: npt.ArrayLike, tangent: npt.ArrayLike,
                  v: Optional[npt.ArrayLike] = None, *, lobes: bool = False,
                  out: Optional[Array] = None,
                  lobes_out: Optional[Array] = None) -> Union[Array, Tuple[Array, Array]]:
        """S for world-space vectors of shape (..., 3): wi towards the light, wr
        towards the eye, the fiber tangent (root to tip) and, for an elliptical
        fiber, v, the axis that orients its cross section (the major axis; its
        part along the tangent is removed; it must lie 1e-9 rad or more from the
        tangent's line). v may be None for a circular fiber and for Kajiya-Kay,
        whose S does not depend on it. None need be unit length.

        The leading shapes broadcast to B; results as for eval_angles."""
        named = [("wi", wi), ("wr", wr), ("tangent", tangent)]
        if v is not None:
            named.append(("v", v))
        names = [n for n, _ in named]
        inputs = [_arrays.as_real_array(n, x) for n, x in named]
        for n, a in zip(names, inputs):
            if a.ndim == 0 or a.shape[-1] != 3:
                raise ValueError(f"{n} must have shape (..., 3), got {a.shape}")
        shape = _arrays.broadcast_shape(names, [a.shape[:-1] for a in inputs])
        flats = [_arrays.flat_float64(a, shape + (3,)) for a in inputs]

        def call(handle: Any, n: int, ins: List[Any], rgb: Any, lob: Any) -> int:
            v_buffer = ins[3] if len(ins) == 4 else ffi.NULL
            return int(lib.marschner_eval_dirs_batch(handle, n, ins[0], ins[1], ins[2],
                                                     v_buffer, rgb, lob))

        def locate(handle: Any, n: int, ins: List[Any], index: Any) -> int:
            v_buffer = ins[3] if len(ins) == 4 else ffi.NULL
            return int(lib.marschner_check_dirs_batch(handle, n, ins[0], ins[1], ins[2],
                                                      v_buffer, index))

        return self._run(shape, names, flats, 3, want_lobes(lobes), out, lobes_out, call,
                         "marschner_eval_dirs_batch", locate)

    # -- since 1.3: importance sampling ----------------------------------------

    def sample(self, theta_r: npt.ArrayLike, phi_r: npt.ArrayLike, u: npt.ArrayLike
               ) -> Tuple[Array, Array, Array, Array]:
        """Draws omega_i towards the light for omega_r = (theta_r, phi_r) towards
        the eye (fiber-frame angles in radians), from u, uniforms in [0, 1) of
        shape (..., 4): four an item, or (..., 3): three an item, the draw of
        marschner_sample_angles3_batch (since 1.4; the same density, TRT's
        choice between lobe and glints made by u[..., 2], sample.h).

        theta_r, phi_r and u's leading shape broadcast to B. Returns (theta_i,
        phi_i, pdf, weight): the drawn angles (B), pdf (B) the density per unit
        solid angle, weight (B + (3,)) = S' cos(theta_i) / pdf with S' = S / 2,
        the radiance-form BCSDF (sample.h)."""
        # The angles as vectors of one component, broadcast with u's leading shape.
        tr = _arrays.as_real_array("theta_r", theta_r)[..., None]
        pr = _arrays.as_real_array("phi_r", phi_r)[..., None]
        uniforms = _uniform_count(u)
        shape, names, flats, widths = _arrays.vector_inputs(
            [("theta_r", tr, 1), ("phi_r", pr, 1), ("u", u, uniforms)])
        n = int(np.prod(shape, dtype=np.int64))
        ins = [_arrays.double_buffer(nm, f, k * n) for nm, f, k in zip(names, flats, widths)]
        theta_i, phi_i, pdf = np.empty(shape), np.empty(shape), np.empty(shape)
        weight = np.empty(shape + (_CHANNELS,))
        outs = [_arrays.double_buffer(nm, a.reshape(-1), k * n, writable=True)
                for nm, a, k in (("theta_i", theta_i, 1), ("phi_i", phi_i, 1),
                                 ("pdf", pdf, 1), ("weight", weight, _CHANNELS))]
        handle = self._acquire()
        try:
            call = (lib.marschner_sample_angles_batch if uniforms == 4
                    else lib.marschner_sample_angles3_batch)
            code = call(handle, n, *ins, *outs)
        finally:
            self._release()
        check(code, "marschner_sample_angles_batch" if uniforms == 4
              else "marschner_sample_angles3_batch")
        return theta_i, phi_i, pdf, weight

    def pdf(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike, theta_r: npt.ArrayLike,
            phi_r: npt.ArrayLike) -> Array:
        """The density per unit solid angle with which sample() draws omega_i =
        (theta_i, phi_i) for omega_r = (theta_r, phi_r), angles in radians
        broadcasting to B; returns shape B."""
        shape, flats = _arrays.angle_inputs((theta_i, phi_i, theta_r, phi_r))
        n = int(np.prod(shape, dtype=np.int64))
        pdf = np.empty(shape)
        ins = _arrays.angle_buffers(flats, n)
        out = _arrays.double_buffer("pdf", pdf.reshape(-1), n, writable=True)
        handle = self._acquire()
        try:
            code = lib.marschner_pdf_angles_batch(handle, n, *ins, out)
        finally:
            self._release()
        check(code, "marschner_pdf_angles_batch")
        return pdf

    def sample_dirs(self, wr: npt.ArrayLike, tangent: npt.ArrayLike,
                    v: Optional[npt.ArrayLike] = None, u: Optional[npt.ArrayLike] = None
                    ) -> Tuple[Array, Array, Array]:
        """sample() from world vectors of shape (..., 3), in eval_dirs' and
        pdf_dirs' order (v None for a circular fiber or Kajiya-Kay), and u, four
        uniforms an item of shape (..., 4) or three of shape (..., 3) (as sample()),
        required: sample_dirs(wr, tangent, u=u) or sample_dirs(wr, tangent, v, u).
        Returns (wi, pdf, weight): wi (B + (3,)) the unit direction drawn towards
        the light, pdf (B), weight (B + (3,)) = S' cos(theta_i) / pdf."""
        if u is None:
            raise TypeError("sample_dirs needs u, the uniforms in [0, 1) of shape (..., 4) "
                            "or (..., 3): sample_dirs(wr, tangent, v=None, u=u)")
        uniforms = _uniform_count(u)
        shape, names, flats, widths = _arrays.vector_inputs(
            [("wr", wr, 3), ("tangent", tangent, 3), ("v", v, 3), ("u", u, uniforms)])
        n = int(np.prod(shape, dtype=np.int64))
        ins = [_arrays.double_buffer(nm, f, k * n) for nm, f, k in zip(names, flats, widths)]
        if v is None:
            ins.insert(2, ffi.NULL)
        wi, pdf = np.empty(shape + (3,)), np.empty(shape)
        weight = np.empty(shape + (_CHANNELS,))
        outs = [_arrays.double_buffer(nm, a.reshape(-1), k * n, writable=True)
                for nm, a, k in (("wi", wi, 3), ("pdf", pdf, 1), ("weight", weight, _CHANNELS))]
        handle = self._acquire()
        try:
            call = (lib.marschner_sample_dirs_batch if uniforms == 4
                    else lib.marschner_sample_dirs3_batch)
            code = call(handle, n, *ins, *outs)
        finally:
            self._release()
        check(code, "marschner_sample_dirs_batch" if uniforms == 4
              else "marschner_sample_dirs3_batch")
        return wi, pdf, weight

    def pdf_dirs(self, wi: npt.ArrayLike, wr: npt.ArrayLike, tangent: npt.ArrayLike,
                 v: Optional[npt.ArrayLike] = None) -> Array:
        """pdf() from world vectors of shape (..., 3), as eval_dirs; returns B."""
        shape, names, flats, _ = _arrays.vector_inputs(
            [("wi", wi, 3), ("wr", wr, 3), ("tangent", tangent, 3), ("v", v, 3)])
        n = int(np.prod(shape, dtype=np.int64))
        ins = [_arrays.double_buffer(nm, f, 3 * n) for nm, f in zip(names, flats)]
        if v is None:
            ins.append(ffi.NULL)
        pdf = np.empty(shape)
        out = _arrays.double_buffer("pdf", pdf.reshape(-1), n, writable=True)
        handle = self._acquire()
        try:
            code = lib.marschner_pdf_dirs_batch(handle, n, *ins, out)
        finally:
            self._release()
        check(code, "marschner_pdf_dirs_batch")
        return pdf

    def _run(self, shape: Tuple[int, ...], names: Sequence[str], flats: List[Array],
             per_item: int, want_lobes: bool, out: Optional[Array],
             lobes_out: Optional[Array], call: Callable[[Any, int, List[Any], Any, Any], int],
             name: str, locate: Optional[Callable[[Any, int, List[Any], Any], int]] = None
             ) -> Union[Array, Tuple[Array, Array]]:
        n = int(np.prod(shape, dtype=np.int64))
        rgb_shape = shape + (_CHANNELS,)
        lobes_shape = shape + (_LOBES, _CHANNELS)
        if lobes_out is not None and not want_lobes:
            raise ValueError("lobes_out is given but lobes=False")
        rgb = np.empty(rgb_shape) if out is None else out
        rgb_flat = _arrays.check_output("out", rgb, rgb_shape)
        outputs = [rgb_flat]
        lobes_arr = None
        if want_lobes:
            lobes_arr = np.empty(lobes_shape) if lobes_out is None else lobes_out
            outputs.append(_arrays.check_output("lobes_out", lobes_arr, lobes_shape))
            if np.may_share_memory(outputs[0], outputs[1]):
                raise ValueError("out and lobes_out overlap")
        # An input that is a caller's output array would be overwritten while read.
        if out is not None or lobes_out is not None:
            flats = [f.copy() if any(np.may_share_memory(f, o) for o in outputs) else f
                     for f in flats]
        ins = [_arrays.double_buffer(nm, f, per_item * n) for nm, f in zip(names, flats)]
        rgb_buffer = _arrays.double_buffer("out", rgb_flat, n * _CHANNELS, writable=True)
        lobes_buffer = ffi.NULL
        if want_lobes:
            lobes_buffer = _arrays.double_buffer("lobes_out", outputs[1],
                                                 n * _LOBES * _CHANNELS, writable=True)
        handle = self._acquire()
        try:
            code = call(handle, n, ins, rgb_buffer, lobes_buffer)
            found: Tuple[int, int]
            if code != lib.MARSCHNER_SUCCESS and locate is not None:
                # Rare: the checker names the bad item for the exception.
                index = ffi.new("size_t *")
                found = (locate(handle, n, ins, index), int(index[0]))
            else:
                found = (code, n)
        finally:
            self._release()
        check_batch(code, name, lambda: found, shape)
        if lobes_arr is not None:
            return rgb, lobes_arr
        return rgb

    # -- since 1.2: the gradient; models made by a plan -----------------------

    @classmethod
    def _adopt(cls, handle: Any) -> "Model":
        """A Model owning `handle`, a marschner_model_t * made elsewhere (a plan)."""
        model = cls.__new__(cls)
        model._own(handle, _destroy)
        return model

    def gradient(self, theta_i: npt.ArrayLike, phi_i: npt.ArrayLike,
                 theta_r: npt.ArrayLike, phi_r: npt.ArrayLike,
                 wanted: "Iterable[Param | str] | None" = None) -> Tuple[Array, Array]:
        """S and its derivatives with respect to the parameters, at fiber-frame
        angles in radians (as eval_angles; the four broadcast to a shape B).

        Returns (rgb, grad): rgb of shape B + (3,) in 1/sr, grad of shape
        B + (3, 15) with grad[..., c, k] = d S_c / d param k, k a Param (eta,
        sigma_a per channel in 1/radius, eccentricity, alpha_p and beta_p in
        radians, k_G, w_c, d_eta', dh_M), in 1/sr per unit of the parameter.
        `wanted` is an iterable of Param (or their names) to compute, all by
        default; the columns of the others are NaN. Each parameter is taken
        alone (lobes untied); see gradient.h for which are analytic. The
        d'Eon longitudinal raises UnsupportedOptionError."""
        shape, flats = _arrays.angle_inputs((theta_i, phi_i, theta_r, phi_r))
        mask = _param_mask(wanted)
        n = int(np.prod(shape, dtype=np.int64))
        count = lib.MARSCHNER_PARAM_COUNT
        rgb = np.empty(shape + (_CHANNELS,))
        grad = np.full(shape + (_CHANNELS, count), np.nan)
        ins = _arrays.angle_buffers(flats, n)
        rgb_buffer = _arrays.double_buffer("rgb", rgb.reshape(-1), n * _CHANNELS, True)
        grad_buffer = _arrays.double_buffer("grad", grad.reshape(-1), n * _CHANNELS * count,
                                            True)
        handle = self._acquire()
        try:
            code = lib.marschner_eval_gradient_batch(handle, n, *ins, mask, rgb_buffer,
                                                     grad_buffer)
        finally:
            self._release()
        check(code, "marschner_eval_gradient_batch")
        return rgb, grad


def _uniform_count(u: npt.ArrayLike) -> int:
    """4 or 3, the uniforms an item of u (its last dimension)."""
    shape = np.shape(u)
    if len(shape) == 0 or shape[-1] not in (3, 4):
        raise ValueError(f"u must have shape (..., 4) or (..., 3): four or three uniforms "
                         f"an item, got {shape}")
    return int(shape[-1])


def _param_mask(wanted: "Iterable[Param | str] | None") -> int:
    """The `wanted` bit mask of gradient.h for an iterable of Param or names."""
    from .enums import Param
    if wanted is None:
        return int(lib.MARSCHNER_PARAM_ALL)
    if isinstance(wanted, (str, int)):
        raise TypeError("wanted takes an iterable of Param (or their names)")
    mask = 0
    for item in wanted:
        if isinstance(item, str):
            try:
                item = Param[item.upper()]
            except KeyError:
                raise ValueError(f"wanted: no parameter {item!r}; they are "
                                 f"{', '.join(p.name for p in Param)}") from None
        elif not isinstance(item, Param):
            raise TypeError(f"wanted takes Param members or names, got {item!r}")
        mask |= 1 << int(item)
    return mask
