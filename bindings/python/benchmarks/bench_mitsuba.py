"""The Mitsuba 3 plugin (marschner.mitsuba) against Mitsuba's own `hair` BSDF on
one scene, spp and variant, in one run: render seconds (median of repeats after
a warm-up render that compiles Dr.Jit's kernels) and, for the plugin, the share
of the render spent in the library's batch calls and in the plugin's numpy and
Dr.Jit conversions. Prints a table and the ratios; asserts nothing.

    build/python-venv/bin/python bindings/python/benchmarks/bench_mitsuba.py \
        [--variants llvm_ad_rgb scalar_rgb] [--spp 32] [--size 128] [--repeats 3]

The scene: 128 x 128 pixels, 32 spp, Mitsuba's path integrator with max_depth 4,
300 wavy bsplinecurve strands lit by a sphere light and a constant environment.
Mitsuba's `hair` is timed in Dr.Jit's default symbolic mode and in wavefront mode
(SymbolicCalls and SymbolicLoops off, which the plugin needs); the scalar plugin
calls the library once a ray, so its scalar_rgb render is slow (tens of seconds).
"""

import argparse
import math
import pathlib
import sys
import tempfile
import time

import numpy as np

import marschner.mitsuba as plugin  # first: it points Dr.Jit at a working LLVM

EUMELANIN = 0.5


def write_strands(path, count=300, seed=3):
    rng = np.random.default_rng(seed)
    lines = []
    for k in range(count):
        x0 = -0.9 + 1.8 * (k + rng.random()) / count
        z0 = 0.2 * rng.standard_normal()
        phase, amplitude = rng.uniform(0, 2 * math.pi), rng.uniform(0.02, 0.06)
        for y in np.linspace(1.0, -1.0, 10):
            lines.append(f"{x0 + amplitude * math.sin(5 * y + phase):.5f} {y:.5f} "
                         f"{z0 + 0.5 * amplitude * math.cos(4 * y + phase):.5f} 0.008")
        lines.append("")
    # Mitsuba 3.9.1's bsplinecurve reads one segment past the end for a hit at the
    # very end of its last curve: a tiny curve far away ends the file.
    lines += [f"50 {50 + 0.1 * k:.1f} 50 0.0001" for k in range(4)] + [""]
    pathlib.Path(path).write_text("\n".join(lines))


def scene(mi, strands, bsdf, size, spp):
    T = mi.ScalarTransform4f
    return mi.load_dict({
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 4},
        "sensor": {"type": "perspective", "fov": 45,
                   "to_world": T().look_at(origin=[0, 0, 2.6], target=[0, 0, 0], up=[0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": size, "height": size,
                            "rfilter": {"type": "box"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp, "seed": 0}},
        "strands": {"type": "bsplinecurve", "filename": str(strands), "bsdf": bsdf},
        "light": {"type": "sphere", "center": [1.5, 2.0, 2.0], "radius": 0.4,
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [20, 20, 19]}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [0.15, 0.17, 0.2]}},
    })


def bsdfs():
    ours = {"type": "marschner", "eumelanin": EUMELANIN, "beta_r": math.radians(10.0)}
    theirs = {"type": "hair", "eumelanin": EUMELANIN, "pheomelanin": 0.0,
              "longitudinal_roughness": 0.2}
    return ours, theirs


def set_symbolic(dr, on):
    dr.set_flag(dr.JitFlag.SymbolicCalls, on)
    dr.set_flag(dr.JitFlag.SymbolicLoops, on)


def time_configs(mi, dr, configs, repeats):
    """configs: (name, scene, symbolic, plugin BSDF or None). Each is rendered once
    to compile its kernels, then the configs take turns `repeats` times (so that a
    change in the machine's load falls on all of them). Returns, per name, the
    median seconds, the library's and the conversions' shares of that render, and
    its image."""
    for _, sc, symbolic, _ in configs:
        set_symbolic(dr, symbolic)
        mi.render(sc, seed=99)
    runs = {name: [] for name, _, _, _ in configs}
    for k in range(repeats):
        for name, sc, symbolic, bsdf in configs:
            set_symbolic(dr, symbolic)
            if bsdf is not None:
                bsdf.timing.reset()
            start = time.perf_counter()
            image = np.asarray(mi.render(sc, seed=k))  # finished once its image is read
            seconds = time.perf_counter() - start
            # The scalar plugin times its library calls only (a call per ray).
            shares = (None, None) if bsdf is None else (
                bsdf.timing.library / seconds,
                (bsdf.timing.plugin - bsdf.timing.library) / seconds
                if bsdf.timing.plugin > 0 else None)
            runs[name].append((seconds, *shares, image))
    set_symbolic(dr, False)
    result = {}
    for name, values in runs.items():
        values.sort(key=lambda v: v[0])
        result[name] = values[len(values) // 2]
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--variants", nargs="+", default=["llvm_ad_rgb"])
    parser.add_argument("--spp", type=int, default=32)
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    import mitsuba as mi
    import drjit as dr
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        strands = pathlib.Path(tmp) / "strands.txt"
        write_strands(strands)
        for variant in args.variants:
            plugin.set_variant(variant)
            vector = not variant.startswith("scalar_")
            ours, theirs = bsdfs()
            plugin.register("marschner")  # wavefront mode in a vector variant
            sc_theirs = scene(mi, strands, theirs, args.size, args.spp)
            result = {}
            if vector:
                # Dr.Jit's symbolic calls trace every BSDF of the variant, so Mitsuba's
                # hair runs symbolically before any of the plugin's BSDFs exists; the
                # wavefront hair is timed beside both.
                result.update(time_configs(mi, dr, [
                    ("hair (symbolic)", sc_theirs, True, None),
                    ("hair (wavefront, beside symbolic)", sc_theirs, False, None)],
                    args.repeats))
            sc_ours = scene(mi, strands, ours, args.size, args.spp)
            bsdf = sc_ours.shapes()[0].bsdf()
            hair_name = "hair (wavefront)" if vector else "hair"
            result.update(time_configs(mi, dr, [(hair_name, sc_theirs, False, None),
                                                ("marschner", sc_ours, False, bsdf)],
                                       args.repeats))
            configs = [(name, None, None, None) for name in result]
            for name, _, _, _ in configs:
                seconds, library, conversions, image = result[name]
                rows.append((variant, name, seconds, library, conversions))
                print(f"{variant}, {name}: image mean {image.reshape(-1, 3).mean(0)}",
                      file=sys.stderr)
    print(f"\n{args.size} x {args.size}, {args.spp} spp, path max_depth 4, "
          f"median of {args.repeats}\n")
    print("| variant | BSDF | spp | seconds | library share | numpy and Dr.Jit conversions |")
    print("|---|---|---|---|---|---|")
    for variant, name, seconds, library, conversions in rows:
        share = "" if library is None else f"{100 * library:.0f} %"
        conv = "" if conversions is None else f"{100 * conversions:.0f} %"
        print(f"| {variant} | {name} | {args.spp} | {seconds:.2f} | {share} | {conv} |")
    print()
    for variant in args.variants:
        times = {name: s for v, name, s, _, _ in rows if v == variant}
        ours = times["marschner"]
        for name, s in times.items():
            if name != "marschner":
                print(f"{variant}: marschner / {name} = {ours / s:.2f}")


if __name__ == "__main__":
    main()
