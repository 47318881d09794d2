"""The C model is freed exactly once: by close(), by leaving a `with` block, or
when the Model is collected; never while a call is using it."""

import gc
import threading

import numpy as np
import pytest

import marschner
from marschner import model as model_module


@pytest.fixture
def destroyed(monkeypatch):
    """Counts calls of marschner_model_destroy made for models created while
    the fixture is active."""
    calls = []
    original = model_module._destroy

    def counting(handle):
        calls.append(int(model_module.ffi.cast("uintptr_t", handle)))
        original(handle)

    monkeypatch.setattr(model_module, "_destroy", counting)
    return calls


def test_context_manager_frees_on_exit(destroyed):
    with marschner.Model() as m:
        m.eval_angles(0.1, 0.0, 0.2, 1.0)
        assert destroyed == []
    assert len(destroyed) == 1 and m.closed
    with pytest.raises(ValueError, match="closed"):
        m.eval_angles(0.1, 0.0, 0.2, 1.0)
    with pytest.raises(ValueError, match="closed"):
        m.params
    m.close()
    assert len(destroyed) == 1


def test_context_manager_frees_on_error(destroyed):
    with pytest.raises(marschner.InvalidAngleError):
        with marschner.Model() as m:
            m.eval_angles(9.0, 0.0, 0.0, 0.0)
    assert len(destroyed) == 1


def test_garbage_collection_frees(destroyed):
    m = marschner.Model()
    m.eval_angles(0.1, 0.0, 0.2, 1.0)
    del m
    gc.collect()
    assert len(destroyed) == 1


def test_many_models_each_freed_once(destroyed):
    for k in range(200):
        marschner.Model(eta=1.5 + k / 1000).close()
    models = [marschner.Model() for _ in range(50)]
    del models
    gc.collect()
    assert len(destroyed) == 250


def test_failed_create_leaves_nothing(destroyed):
    with pytest.raises(marschner.InvalidEtaError):
        marschner.Model(eta=0.5)
    gc.collect()
    assert destroyed == []


def test_close_during_a_call_frees_after_it(destroyed):
    m = marschner.Model()
    handle = m._acquire()  # what every evaluation does around its C call
    m.close()
    assert m.closed and destroyed == []
    with pytest.raises(ValueError, match="closed"):
        m.eval_angles(0.0, 0.0, 0.0, 0.0)
    m._release()
    assert destroyed == [int(model_module.ffi.cast("uintptr_t", handle))]


def test_close_while_threads_evaluate(destroyed):
    m = marschner.Model()
    theta = np.linspace(-1.5, 1.5, 50_000)
    expected = m.eval_angles(theta, 0.0, 0.3, 2.0)
    started = threading.Barrier(5)
    counts, wrong = [], []

    def worker():
        started.wait()
        done = 0
        while True:
            try:
                rgb = m.eval_angles(theta, 0.0, 0.3, 2.0)
            except ValueError:
                break
            done += 1
            if not np.array_equal(rgb, expected):
                wrong.append(done)
        counts.append(done)

    threads = [threading.Thread(target=worker) for _ in range(4)]
    for t in threads:
        t.start()
    started.wait()
    while len(destroyed) == 0 and not m.closed:
        m.close()
    for t in threads:
        t.join()
    assert wrong == [] and len(counts) == 4
    assert len(destroyed) == 1


def test_pickled_model_is_a_new_model_with_the_same_parameters():
    import pickle
    with marschner.Model(eta=1.6, sigma_a=(0.2, 0.3, 0.4)) as m:
        with pickle.loads(pickle.dumps(m)) as copy:
            assert copy.params == m.params
            assert np.array_equal(copy.eval_angles(0.1, 0.2, 0.3, 0.4),
                                  m.eval_angles(0.1, 0.2, 0.3, 0.4))
