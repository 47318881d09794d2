"""The 1.2 calls from Python (gradient, plans, tables) equal the C calls bit for
bit. Reference: the same calls made through ctypes (c_reference.py), with structs
written out from the headers by hand."""

import math

import numpy as np
import pytest

import c_reference
import marschner
from c_reference import CModel, CPlan, CTable

HALF_PI = math.pi / 2


def angles(rng, n):
    return (rng.uniform(-1.4, 1.4, n), rng.uniform(-math.pi, math.pi, n),
            rng.uniform(-1.4, 1.4, n), rng.uniform(-math.pi, math.pi, n))


@pytest.mark.parametrize("fields", [{}, {"eta": 1.6, "eccentricity": 0.9},
                                    {"kind": marschner.Kind.KAJIYA_KAY}])
def test_gradient_equals_c(rng, fields):
    ti, pi, tr, pr = angles(rng, 200)
    reference = CModel(**fields)
    try:
        c_rgb, c_grad = c_reference.gradient(reference, ti, pi, tr, pr, (1 << 15) - 1)
    finally:
        reference.close()
    with marschner.Model(**fields) as m:
        rgb, grad = m.gradient(ti, pi, tr, pr)
    assert grad.shape == (200, 3, 15)
    assert np.array_equal(rgb, c_rgb) and np.array_equal(grad, c_grad)


def test_gradient_broadcasts_and_leaves_unwanted_nan(rng):
    ti, pi, tr, pr = angles(rng, 6)
    wanted = [marschner.Param.ETA, "beta_tt"]
    mask = (1 << int(marschner.Param.ETA)) | (1 << int(marschner.Param.BETA_TT))
    reference = CModel()
    try:
        c_rgb, c_grad = c_reference.gradient(
            reference, np.repeat(ti[:2], 3), np.full(6, pi[0]), np.tile(tr[:3], 2),
            np.full(6, pr[0]), mask)
    finally:
        reference.close()
    with marschner.Model() as m:
        rgb, grad = m.gradient(ti[:2, None], pi[0], tr[None, :3], pr[0], wanted=wanted)
    assert grad.shape == (2, 3, 3, 15)
    assert np.array_equal(grad.reshape(6, 3, 15), c_grad, equal_nan=True)
    assert np.array_equal(rgb.reshape(6, 3), c_rgb)
    assert np.isnan(grad[..., int(marschner.Param.ALPHA_R)]).all()
    assert np.isfinite(grad[..., int(marschner.Param.ETA)]).all()


def test_gradient_errors():
    with marschner.Model(longitudinal="deon") as m:
        with pytest.raises(marschner.UnsupportedOptionError):
            m.gradient(0.1, 0.0, 0.2, 1.0)
    with marschner.Model() as m:
        with pytest.raises(marschner.InvalidAngleError):
            m.gradient(2.0, 0.0, 0.2, 1.0)
        with pytest.raises(ValueError, match="no parameter"):
            m.gradient(0.1, 0.0, 0.2, 1.0, wanted=["bogus"])


SCENE = {"eta": (1.5, 1.6), "sigma_a": (0.3, 1.5), "theta_i": (-0.5, 0.5),
         "theta_r": (-0.5, 0.5)}


def test_plan_equals_c(rng):
    reference = CPlanWithSigma()
    try:
        c_info = reference.info()
        c_model = reference.model(eta=1.55, sigma_a=(0.4, 0.7, 1.3))
        ti, pi, tr, pr = angles(rng, 300)
        ti, tr = ti * 0.3, tr * 0.3
        c_rgb, c_lobes = c_model.eval_angles(ti.tolist(), pi.tolist(), tr.tolist(), pr.tolist())
        c_model.close()
    finally:
        reference.close()
    with marschner.Plan(**SCENE) as plan:
        info = plan.info
        with plan.model(eta=1.55, sigma_a=(0.4, 0.7, 1.3)) as model:
            rgb, lobes = model.eval_angles(ti, pi, tr, pr, lobes=True)
    assert int(info.features) == c_info.features
    assert info.error_bound == c_info.error_bound and info.cells == c_info.cells
    assert info.omit_bound == tuple(c_info.omit_bound)
    assert (info.cost_full, info.cost_plan, info.memory) == \
        (c_info.cost_full, c_info.cost_plan, c_info.memory)
    assert np.array_equal(rgb, c_rgb) and np.array_equal(lobes, c_lobes)


class CPlanWithSigma(CPlan):
    """CPlan of SCENE, sigma_a's range set on every channel before creation."""

    def __init__(self):
        import ctypes
        self.scene = c_reference.Scene()
        c_reference._checked(c_reference._dll.marschner_scene_init(
            ctypes.byref(self.scene), ctypes.sizeof(c_reference.Scene)))
        for name, (low, high) in SCENE.items():
            targets = list(self.scene.sigma_a) if name == "sigma_a" else [getattr(self.scene, name)]
            for t in targets:
                t.min, t.max = low, high
        self._handle = ctypes.c_void_p()
        c_reference._checked(c_reference._dll.marschner_plan_create(
            ctypes.byref(self.scene), ctypes.byref(self._handle)))


def test_plan_errors():
    with pytest.raises(marschner.InvalidSceneError):
        marschner.Plan(eta=(1.6, 1.5))
    with pytest.raises(marschner.InvalidSceneError):
        marschner.Plan(tolerance=0.0)
    with pytest.raises(TypeError, match="unexpected keyword argument 'bogus'"):
        marschner.Plan(bogus=1)  # type: ignore[call-arg]
    with marschner.Plan(eta=(1.5, 1.6)) as plan:
        with pytest.raises(marschner.OutsideSceneError):
            plan.model(eta=1.7)
        assert plan.scene["eta"] == (1.5, 1.6)
    assert plan.closed
    with pytest.raises(ValueError, match="closed"):
        plan.info


DESC = {"theta_d_count": 33, "phi_count": 65}


def test_table_equals_c(rng):
    reference_model = CModel(eta=1.6)
    reference = CTable(reference_model, **DESC)
    try:
        c_info = reference.info()
        ti, pi, tr, pr = angles(rng, 300)
        c_rgb, c_lobes = reference.eval_angles(ti.tolist(), pi.tolist(), tr.tolist(),
                                               pr.tolist())
        c_planes = [reference.plane(lobe, 33 * 65 * (1 if lobe == 0 else 3))
                    for lobe in range(3)]
    finally:
        reference.close()
        reference_model.close()
    with marschner.Model(eta=1.6) as model, marschner.Table(model, **DESC) as table:
        info = table.info
        rgb, lobes = table.eval_angles(ti, pi, tr, pr, lobes=True)
        planes = [table.plane(lobe) for lobe in marschner.Lobe]
    assert info.theta_d_count == tuple(c_info.theta_d_count) == (33, 33, 33)
    assert info.probe_error == tuple(c_info.probe_error)
    assert info.node_max == tuple(c_info.node_max) and info.memory == c_info.memory
    assert np.array_equal(rgb, c_rgb) and np.array_equal(lobes, c_lobes)
    assert planes[0].shape == (33, 65, 1) and planes[2].shape == (33, 65, 3)
    for plane, c_plane in zip(planes, c_planes):
        assert plane.dtype == np.float32 and np.array_equal(plane.reshape(-1), c_plane)


def test_table_lobes_and_errors():
    with marschner.Model() as model:
        with marschner.Table(model, lobes=["TT"], **DESC) as table:
            assert table.info.lobes == (marschner.Lobe.TT,)
            with pytest.raises(marschner.InvalidTableError):
                table.plane("R")
        with marschner.Table(model, theta_d_max=0.5, **DESC) as table:
            with pytest.raises(marschner.OutsideTableError):
                table.eval_angles(-0.6, 0.0, 0.6, 1.0)
        with pytest.raises(marschner.InvalidTableError):
            marschner.Table(model, theta_d_count=1, phi_count=1)
    with marschner.Model(eccentricity=0.9) as model:
        with pytest.raises(marschner.TableUnsupportedError):
            marschner.Table(model, **DESC)
