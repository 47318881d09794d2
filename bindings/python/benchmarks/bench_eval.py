"""Cost of the Python layer: Model.eval_angles and eval_dirs against the same C
batch calls made directly (cffi, on ready float64 buffers), and the preview
render. Prints medians of repeated runs and their ratios; asserts nothing.

    build/python-venv/bin/python bindings/python/benchmarks/bench_eval.py
"""

import statistics
import time

import numpy as np

import marschner
from marschner._native import ffi, lib
from marschner.pictures import hair_swatch, render_strands


def median_seconds(run, repeats=7):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    rng = np.random.default_rng(1)
    with marschner.Model() as model:
        handle = model._handle
        for n in (1, 100, 1_000_000):
            angles = [rng.uniform(-1.5, 1.5, n) for _ in range(4)]
            rgb = np.empty((n, 3))
            buffers = [ffi.from_buffer("double[]", a) for a in angles]
            out = ffi.from_buffer("double[]", rgb, require_writable=True)
            repeats = 7 if n > 1000 else 2001
            c = median_seconds(lambda: lib.marschner_eval_angles_batch(
                handle, n, *buffers, out, ffi.NULL), repeats)
            py = median_seconds(lambda: model.eval_angles(*angles), repeats)
            f32 = [a.astype(np.float32) for a in angles]
            py32 = median_seconds(lambda: model.eval_angles(*f32), repeats)
            print(f"eval_angles n={n:>9}: C {c / n * 1e9:9.1f} ns/item, Python "
                  f"{py / n * 1e9:9.1f} ns/item (x{py / c:.2f}), float32 input "
                  f"{py32 / n * 1e9:9.1f} ns/item (x{py32 / c:.2f})")
        n = 1_000_000
        wi, wr, tangent = (rng.normal(size=(n, 3)) for _ in range(3))
        rgb = np.empty((n, 3))
        buffers = [ffi.from_buffer("double[]", a) for a in (wi, wr, tangent)]
        out = ffi.from_buffer("double[]", rgb, require_writable=True)
        c = median_seconds(lambda: lib.marschner_eval_dirs_batch(
            handle, n, *buffers, ffi.NULL, out, ffi.NULL))
        py = median_seconds(lambda: model.eval_dirs(wi, wr, tangent))
        print(f"eval_dirs   n={n:>9}: C {c / n * 1e9:9.1f} ns/item, Python "
              f"{py / n * 1e9:9.1f} ns/item (x{py / c:.2f})")
        strands = hair_swatch(300, "both", seed=1)
        r = median_seconds(lambda: render_strands(model, strands, width=320, height=320),
                           repeats=3)
        print(f"render 320x320, 300 strands, 2x2 supersampling: {r:.2f} s (median of 3)")


if __name__ == "__main__":
    main()
