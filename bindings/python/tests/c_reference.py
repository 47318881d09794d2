"""libmarschner called directly through ctypes: the independent side of the
bit-for-bit tests. It loads the very shared library the cffi module loaded
(found in /proc/self/maps), fills its own params struct through
marschner_params_init, and calls the batch functions on ctypes arrays, so none
of the package's conversion, broadcasting or struct handling is involved.
"""

import ctypes
import math

import numpy as np

import marschner  # noqa: F401  (loads the library first, so its path is mapped)


def loaded_library_path():
    with open("/proc/self/maps", encoding="utf-8") as maps:
        for line in maps:
            path = line.split()[-1] if len(line.split()) >= 6 else ""
            if "/libmarschner.so" in path:
                return path
    raise RuntimeError("libmarschner is not mapped in this process")


class Params10(ctypes.Structure):
    """marschner_params_t as of 1.0, written out from params.h by hand. The
    library accepts this size and gives any later field its default."""
    _fields_ = [
        ("size", ctypes.c_size_t),
        ("eta", ctypes.c_double),
        ("sigma_a", ctypes.c_double * 3),
        ("eccentricity", ctypes.c_double),
        ("alpha", ctypes.c_double * 3),
        ("beta", ctypes.c_double * 3),
        ("glint_scale", ctypes.c_double),
        ("glint_width", ctypes.c_double),
        ("glint_fade", ctypes.c_double),
        ("glint_limit", ctypes.c_double),
    ]


class Params11(ctypes.Structure):
    """marschner_params_t as of 1.1: the 1.0 fields, then the model kind, the
    azimuthal mode and the Kajiya-Kay coefficients."""
    _fields_ = Params10._fields_ + [
        ("kind", ctypes.c_int32),
        ("azimuthal", ctypes.c_int32),
        ("kk_diffuse", ctypes.c_double * 3),
        ("kk_specular", ctypes.c_double * 3),
        ("kk_exponent", ctypes.c_double),
    ]


class Params12(ctypes.Structure):
    """marschner_params_t as of 1.2: the 1.1 fields, then the feature bits."""
    _fields_ = Params11._fields_ + [
        ("features", ctypes.c_uint32),
    ]


class Params13(ctypes.Structure):
    """marschner_params_t as of 1.3: the 1.2 fields, then the longitudinal function
    and the glint mode."""
    _fields_ = Params12._fields_ + [
        ("longitudinal", ctypes.c_int32),
        ("glint_mode", ctypes.c_int32),
    ]


LATEST = Params13

_dll = ctypes.CDLL(loaded_library_path())
_double_p = ctypes.POINTER(ctypes.c_double)
# Params structs of either layout are passed as void pointers.
_dll.marschner_params_init.argtypes = [ctypes.c_void_p, ctypes.c_size_t]
_dll.marschner_params_init.restype = ctypes.c_int32
_dll.marschner_params_validate.argtypes = [ctypes.c_void_p]
_dll.marschner_params_validate.restype = ctypes.c_int32
_dll.marschner_model_create.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p)]
_dll.marschner_model_create.restype = ctypes.c_int32
_dll.marschner_model_destroy.argtypes = [ctypes.c_void_p]
_dll.marschner_model_destroy.restype = None
_dll.marschner_eval_angles_batch.argtypes = [ctypes.c_void_p, ctypes.c_size_t] + \
    [_double_p] * 6
_dll.marschner_eval_angles_batch.restype = ctypes.c_int32
_dll.marschner_eval_dirs_batch.argtypes = [ctypes.c_void_p, ctypes.c_size_t] + [_double_p] * 6
_dll.marschner_eval_dirs_batch.restype = ctypes.c_int32
_dll.marschner_result_message.argtypes = [ctypes.c_int32]
_dll.marschner_result_message.restype = ctypes.c_char_p
_dll.marschner_result_name.argtypes = [ctypes.c_int32]
_dll.marschner_result_name.restype = ctypes.c_char_p
_dll.marschner_version_number.restype = ctypes.c_uint
_dll.marschner_version_string.restype = ctypes.c_char_p


def result_message(code):
    return _dll.marschner_result_message(code).decode()


def result_name(code):
    return _dll.marschner_result_name(code).decode()


def version_number():
    return _dll.marschner_version_number()


def _filled(layout, fields):
    p = layout()
    assert _dll.marschner_params_init(ctypes.byref(p), ctypes.sizeof(layout)) == 0
    for name, value in fields.items():
        if isinstance(getattr(p, name), ctypes.Array):
            for k, x in enumerate(value):
                getattr(p, name)[k] = x
        else:
            setattr(p, name, value)
    return p


def default_params(layout=LATEST):
    """The library's defaults as a dict, read through ctypes."""
    p = _filled(layout, {})
    return {name: (tuple(getattr(p, name)) if isinstance(getattr(p, name), ctypes.Array)
                   else getattr(p, name)) for name, _ in layout._fields_ if name != "size"}


def validate(**fields):
    """marschner_params_validate's code for the defaults with `fields` set."""
    return _dll.marschner_params_validate(ctypes.byref(_filled(LATEST, fields)))


class CModel:
    """A model made and evaluated through ctypes alone."""

    def __init__(self, layout=LATEST, **fields):
        p = _filled(layout, fields)
        self._handle = ctypes.c_void_p()
        code = _dll.marschner_model_create(ctypes.byref(p), ctypes.byref(self._handle))
        if code != 0:
            raise ValueError(result_message(code))

    def close(self):
        _dll.marschner_model_destroy(self._handle)
        self._handle = None

    @staticmethod
    def _doubles(values):
        values = list(values)
        return (ctypes.c_double * max(1, len(values)))(*values)

    def eval_angles(self, theta_i, phi_i, theta_r, phi_r):
        """Lists of floats in, (rgb, lobes) numpy arrays (n, 3), (n, 3, 3) out."""
        n = len(theta_i)
        rgb = (ctypes.c_double * (3 * n))()
        lobes = (ctypes.c_double * (9 * n))()
        code = _dll.marschner_eval_angles_batch(
            self._handle, n, self._doubles(theta_i), self._doubles(phi_i),
            self._doubles(theta_r), self._doubles(phi_r), rgb, lobes)
        if code != 0:
            raise ValueError(result_message(code))
        return np.array(rgb[:]).reshape(n, 3), np.array(lobes[:]).reshape(n, 3, 3)

    def eval_dirs(self, wi, wr, tangent, v=None):
        """Sequences of 3-tuples in; (rgb, lobes) out."""
        n = len(wi)
        flat = lambda vs: self._doubles(x for vec in vs for x in vec)  # noqa: E731
        rgb = (ctypes.c_double * (3 * n))()
        lobes = (ctypes.c_double * (9 * n))()
        code = _dll.marschner_eval_dirs_batch(
            self._handle, n, flat(wi), flat(wr), flat(tangent),
            None if v is None else flat(v), rgb, lobes)
        if code != 0:
            raise ValueError(result_message(code))
        return np.array(rgb[:]).reshape(n, 3), np.array(lobes[:]).reshape(n, 3, 3)


# -- 1.2: gradient, plans and tables, through ctypes alone --------------------

PARAM_COUNT = 15  # MARSCHNER_PARAM_COUNT of gradient.h
_dll.marschner_eval_gradient_batch.argtypes = [ctypes.c_void_p, ctypes.c_size_t] + \
    [_double_p] * 4 + [ctypes.c_uint32, _double_p, _double_p]
_dll.marschner_eval_gradient_batch.restype = ctypes.c_int32


class Range(ctypes.Structure):
    _fields_ = [("min", ctypes.c_double), ("max", ctypes.c_double)]


class Scene(ctypes.Structure):
    """marschner_scene_t written out from plan.h by hand."""
    _fields_ = [("size", ctypes.c_size_t), ("azimuthal", ctypes.c_int32), ("eta", Range),
                ("sigma_a", Range * 3)] + \
        [(n, Range) for n in ("eccentricity", "alpha_r", "beta_r", "glint_scale",
                              "glint_width", "glint_fade", "glint_limit", "theta_i",
                              "theta_r", "phi")] + \
        [("tolerance", ctypes.c_double), ("floor", ctypes.c_double)]


class PlanInfo(ctypes.Structure):
    _fields_ = [("size", ctypes.c_size_t), ("features", ctypes.c_uint32),
                ("error_bound", ctypes.c_double), ("omit_bound", ctypes.c_double * 5),
                ("cost_full", ctypes.c_double), ("cost_plan", ctypes.c_double),
                ("memory", ctypes.c_size_t), ("cells", ctypes.c_uint32)]


class TableDesc(ctypes.Structure):
    """marschner_table_desc_t written out from table.h by hand."""
    _fields_ = [("size", ctypes.c_size_t), ("lobes", ctypes.c_uint32),
                ("theta_d_count", ctypes.c_uint32), ("phi_count", ctypes.c_uint32),
                ("theta_d_min", ctypes.c_double), ("theta_d_max", ctypes.c_double),
                ("tolerance", ctypes.c_double), ("floor", ctypes.c_double),
                ("max_count", ctypes.c_uint32)]


class TableInfo(ctypes.Structure):
    _fields_ = [("size", ctypes.c_size_t), ("lobes", ctypes.c_uint32),
                ("theta_d_count", ctypes.c_uint32 * 3), ("phi_count", ctypes.c_uint32 * 3),
                ("theta_d_min", ctypes.c_double), ("theta_d_max", ctypes.c_double),
                ("memory", ctypes.c_size_t), ("probe_error", ctypes.c_double * 3),
                ("node_max", ctypes.c_double * 3)]


_vp = ctypes.c_void_p
for name, args in {
        "marschner_scene_init": [_vp, ctypes.c_size_t],
        "marschner_plan_create": [_vp, ctypes.POINTER(_vp)],
        "marschner_plan_get_info": [_vp, _vp],
        "marschner_plan_model_create": [_vp, _vp, ctypes.POINTER(_vp)],
        "marschner_table_desc_init": [_vp, ctypes.c_size_t],
        "marschner_table_create": [_vp, _vp, ctypes.POINTER(_vp)],
        "marschner_table_get_info": [_vp, _vp],
        "marschner_table_get": [_vp, ctypes.c_int32, ctypes.POINTER(ctypes.c_float),
                                ctypes.c_size_t],
        "marschner_table_eval_angles_batch": [_vp, ctypes.c_size_t] + [_double_p] * 6,
}.items():
    getattr(_dll, name).argtypes = args
    getattr(_dll, name).restype = ctypes.c_int32
_dll.marschner_plan_destroy.argtypes = [_vp]
_dll.marschner_plan_destroy.restype = None
_dll.marschner_table_destroy.argtypes = [_vp]
_dll.marschner_table_destroy.restype = None


def _checked(code):
    if code != 0:
        raise ValueError(result_name(code))


def _doubles(values):
    return CModel._doubles(values)


def gradient(model, theta_i, phi_i, theta_r, phi_r, wanted):
    """(rgb (n, 3), grad (n, 3, 15)) of marschner_eval_gradient_batch; entries not
    wanted stay NaN."""
    n = len(theta_i)
    rgb = (ctypes.c_double * (3 * n))()
    grad = (ctypes.c_double * (3 * n * PARAM_COUNT))(*([math.nan] * (3 * n * PARAM_COUNT)))
    _checked(_dll.marschner_eval_gradient_batch(
        model._handle, n, _doubles(theta_i), _doubles(phi_i), _doubles(theta_r),
        _doubles(phi_r), wanted, rgb, grad))
    return np.array(rgb[:]).reshape(n, 3), np.array(grad[:]).reshape(n, 3, PARAM_COUNT)


class CPlan:
    def __init__(self, **ranges):
        self.scene = Scene()
        _checked(_dll.marschner_scene_init(ctypes.byref(self.scene), ctypes.sizeof(Scene)))
        for name, value in ranges.items():
            target = getattr(self.scene, name)
            target.min, target.max = value
        self._handle = ctypes.c_void_p()
        _checked(_dll.marschner_plan_create(ctypes.byref(self.scene),
                                            ctypes.byref(self._handle)))

    def info(self):
        info = PlanInfo(size=ctypes.sizeof(PlanInfo))
        _checked(_dll.marschner_plan_get_info(self._handle, ctypes.byref(info)))
        return info

    def model(self, **fields):
        p = _filled(LATEST, fields)
        model = CModel.__new__(CModel)
        model._handle = ctypes.c_void_p()
        _checked(_dll.marschner_plan_model_create(self._handle, ctypes.byref(p),
                                                  ctypes.byref(model._handle)))
        return model

    def close(self):
        _dll.marschner_plan_destroy(self._handle)


class CTable:
    def __init__(self, model, **desc):
        d = TableDesc()
        _checked(_dll.marschner_table_desc_init(ctypes.byref(d), ctypes.sizeof(TableDesc)))
        for name, value in desc.items():
            setattr(d, name, value)
        self._handle = ctypes.c_void_p()
        _checked(_dll.marschner_table_create(model._handle, ctypes.byref(d),
                                             ctypes.byref(self._handle)))

    def info(self):
        info = TableInfo(size=ctypes.sizeof(TableInfo))
        _checked(_dll.marschner_table_get_info(self._handle, ctypes.byref(info)))
        return info

    def plane(self, lobe, count):
        out = (ctypes.c_float * count)()
        _checked(_dll.marschner_table_get(self._handle, lobe, out, count))
        return np.array(out[:], dtype=np.float32)

    def eval_angles(self, theta_i, phi_i, theta_r, phi_r):
        n = len(theta_i)
        rgb = (ctypes.c_double * (3 * n))()
        lobes = (ctypes.c_double * (9 * n))()
        _checked(_dll.marschner_table_eval_angles_batch(
            self._handle, n, _doubles(theta_i), _doubles(phi_i), _doubles(theta_r),
            _doubles(phi_r), rgb, lobes))
        return np.array(rgb[:]).reshape(n, 3), np.array(lobes[:]).reshape(n, 3, 3)

    def close(self):
        _dll.marschner_table_destroy(self._handle)


# -- 1.3: sampling, through ctypes alone --------------------------------------

_dll.marschner_sample_angles_batch.argtypes = [_vp, ctypes.c_size_t] + [_double_p] * 7
_dll.marschner_sample_angles_batch.restype = ctypes.c_int32
_dll.marschner_pdf_angles_batch.argtypes = [_vp, ctypes.c_size_t] + [_double_p] * 5
_dll.marschner_pdf_angles_batch.restype = ctypes.c_int32
_dll.marschner_sample_dirs_batch.argtypes = [_vp, ctypes.c_size_t] + [_double_p] * 7
_dll.marschner_sample_dirs_batch.restype = ctypes.c_int32
_dll.marschner_pdf_dirs_batch.argtypes = [_vp, ctypes.c_size_t] + [_double_p] * 5
_dll.marschner_pdf_dirs_batch.restype = ctypes.c_int32


def _flat3(vectors):
    return _doubles(x for vec in vectors for x in vec)


def sample_angles(model, theta_r, phi_r, u):
    """(theta_i, phi_i, pdf, weight (n, 3)) of marschner_sample_angles_batch; u is
    a list of 4-tuples."""
    n = len(theta_r)
    ti, pi_, pdf = ((ctypes.c_double * n)() for _ in range(3))
    w = (ctypes.c_double * (3 * n))()
    _checked(_dll.marschner_sample_angles_batch(
        model._handle, n, _doubles(theta_r), _doubles(phi_r),
        _doubles(x for q in u for x in q), ti, pi_, pdf, w))
    return np.array(ti[:]), np.array(pi_[:]), np.array(pdf[:]), np.array(w[:]).reshape(n, 3)


def pdf_angles(model, theta_i, phi_i, theta_r, phi_r):
    n = len(theta_i)
    pdf = (ctypes.c_double * n)()
    _checked(_dll.marschner_pdf_angles_batch(
        model._handle, n, _doubles(theta_i), _doubles(phi_i), _doubles(theta_r),
        _doubles(phi_r), pdf))
    return np.array(pdf[:])


def sample_dirs(model, wr, tangent, v, u):
    n = len(wr)
    wi, w = (ctypes.c_double * (3 * n))(), (ctypes.c_double * (3 * n))()
    pdf = (ctypes.c_double * n)()
    _checked(_dll.marschner_sample_dirs_batch(
        model._handle, n, _flat3(wr), _flat3(tangent), None if v is None else _flat3(v),
        _doubles(x for q in u for x in q), wi, pdf, w))
    return np.array(wi[:]).reshape(n, 3), np.array(pdf[:]), np.array(w[:]).reshape(n, 3)


def pdf_dirs(model, wi, wr, tangent, v=None):
    n = len(wi)
    pdf = (ctypes.c_double * n)()
    _checked(_dll.marschner_pdf_dirs_batch(
        model._handle, n, _flat3(wi), _flat3(wr), _flat3(tangent),
        None if v is None else _flat3(v), pdf))
    return np.array(pdf[:])
