"""One Model evaluated from several Python threads at once gives exactly the
results of evaluating it from one (the C calls run without the GIL)."""

import threading

import numpy as np

import marschner


def test_threads_share_one_model(rng):
    n_threads, rounds = 8, 6
    inputs = [rng.uniform(-1.5, 1.5, (4, 20_000)) for _ in range(n_threads)]
    with marschner.Model(eccentricity=0.9, sigma_a=(0.3, 0.6, 1.1)) as m:
        expected = [m.eval_angles(*x, lobes=True) for x in inputs]
        dirs = [rng.normal(size=(3, 5_000, 3)) for _ in range(n_threads)]
        expected_dirs = [m.eval_dirs(*d, v=[1.0, 0.0, 0.0]) for d in dirs]
        barrier = threading.Barrier(n_threads)
        failures = []

        def worker(k):
            barrier.wait()
            for _ in range(rounds):
                rgb, lobes = m.eval_angles(*inputs[k], lobes=True)
                if not (np.array_equal(rgb, expected[k][0])
                        and np.array_equal(lobes, expected[k][1])):
                    failures.append(("angles", k))
                if not np.array_equal(m.eval_dirs(*dirs[k], v=[1.0, 0.0, 0.0]),
                                      expected_dirs[k]):
                    failures.append(("dirs", k))

        threads = [threading.Thread(target=worker, args=(k,)) for k in range(n_threads)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    assert failures == []
