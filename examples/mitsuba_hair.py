"""A curly lock of hair in Mitsuba 3's llvm_ad_rgb variant, lit like a portrait (a
warm key light, a cool rim light behind, a dim environment): libmarschner's
wavefront plugin (marschner.mitsuba) beside Mitsuba's own `hair` BSDF (Chiang et
al. 2016) given the same render time, written side by side as a PNG.

    build/python-venv/bin/python examples/mitsuba_hair.py [-o PATH] [--strands 3000]

The lock is generated (helical strands round a wavy centre line, each strand's
phase, radius and length its own), written as a Cem Yuksel .hair file and read
back with marschner.hairfile, then turned into a bsplinecurve. Both fibers:
eumelanin 0.6 and pheomelanin 0.35 (the same sigma_a), eta 1.55, longitudinal
width about 10 degrees, cuticle tilt 3 degrees. Mitsuba's path integrator,
max_depth 16; Mitsuba's hair renders in Dr.Jit's default symbolic mode (its
fastest), the plugin in wavefront mode. The picture goes to the system's temporary folder unless -o says
where (docs/images/mitsuba-hair.png for the README).
"""

import argparse
import math
import pathlib
import tempfile
import time

import numpy as np

import marschner.mitsuba  # first: it points Dr.Jit at an LLVM that compiles its code
from marschner import hairfile

EUMELANIN, PHEOMELANIN = 0.6, 0.35
TILT_DEG = 3.0


def curly_lock(count, ringlets=14, seed=5):
    """`count` strands in `ringlets` ringlets hanging from a 0.5 x 0.15 patch: each
    ringlet a helix round its own wavy centre line, its strands scattered round the
    helix, each with its own length."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, 64)
    strands = []
    for k in range(count):
        c = k % ringlets
        crng = np.random.default_rng(seed * 1000 + c)  # the ringlet's own shape
        root_x = -0.25 + 0.5 * (c + 0.5) / ringlets + crng.normal(0, 0.01)
        root_z = crng.normal(0.0, 0.05)
        length = crng.uniform(1.3, 1.8)
        radius = crng.uniform(0.05, 0.075)
        turns = crng.uniform(4.0, 5.5)
        phase = crng.uniform(0, 2 * math.pi)
        sway = crng.uniform(0.05, 0.15)
        # Each strand: offsets from the ringlet's helix, and a length of its own.
        spread = rng.normal(0.0, 0.018, 2)
        tt = t * rng.uniform(0.85, 1.0)
        centre_x = root_x * (1.0 - 0.3 * tt) + sway * np.sin(2.0 * tt + c)
        centre_z = root_z + 0.5 * sway * np.cos(2.5 * tt + c)
        angle = phase + 2 * math.pi * turns * tt
        r = radius * np.minimum(1.0, 5.0 * tt)  # straight at the root
        x = centre_x + r * np.cos(angle) + spread[0] * np.cos(angle)
        z = centre_z + r * np.sin(angle) + spread[1]
        y = 1.0 - length * tt
        strands.append(np.stack((x, y, z), axis=-1) + rng.normal(0, 0.0015, (len(t), 3)))
    return strands


def scene(mi, curves, bsdf, width, height, spp):
    T = mi.ScalarTransform4f
    return mi.load_dict({
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 16},
        "sensor": {"type": "perspective", "fov": 30,
                   "to_world": T().look_at(origin=[0.0, 0.1, 4.0], target=[0, 0.12, 0],
                                           up=[0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": width, "height": height,
                            "rfilter": {"type": "gaussian"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp, "seed": 1}},
        "lock": {"type": "bsplinecurve", "filename": str(curves), "bsdf": bsdf},
        "key": {"type": "rectangle",
                "to_world": T().look_at(origin=[3.4, 2.6, 2.2], target=[0, 0, 0],
                                        up=[0, 1, 0]).scale(0.9),
                "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [45, 38, 30]}}},
        "rim": {"type": "rectangle",
                "to_world": T().look_at(origin=[-2.8, 2.2, -2.4], target=[0, 0, 0],
                                        up=[0, 1, 0]).scale(0.6),
                "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [40, 46, 60]}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [0.03, 0.032, 0.04]}},
    })


class symbolic:
    """Dr.Jit's symbolic calls and loops on (for Mitsuba's own BSDF) or left off."""

    def __init__(self, on):
        self.on = on

    def __enter__(self):
        import drjit as dr
        if self.on:
            dr.set_flag(dr.JitFlag.SymbolicCalls, True)
            dr.set_flag(dr.JitFlag.SymbolicLoops, True)

    def __exit__(self, *exc):
        import drjit as dr
        dr.set_flag(dr.JitFlag.SymbolicCalls, False)
        dr.set_flag(dr.JitFlag.SymbolicLoops, False)


def to_srgb8(image):
    image = np.clip(np.asarray(image, dtype=np.float64), 0.0, None)
    srgb = np.where(image <= 0.0031308, 12.92 * image,
                    1.055 * np.power(image, 1 / 2.4) - 0.055)
    return (np.clip(srgb, 0, 1) * 255 + 0.5).astype(np.uint8)


def render_timed(mi, sc):
    start = time.perf_counter()
    image = np.asarray(mi.render(sc))
    return image, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output",
                        default=str(pathlib.Path(tempfile.gettempdir()) / "mitsuba-hair.png"))
    parser.add_argument("--strands", type=int, default=3000)
    parser.add_argument("--width", type=int, default=300)
    parser.add_argument("--height", type=int, default=380)
    parser.add_argument("--spp", type=int, default=64)
    args = parser.parse_args()

    import mitsuba as mi
    from PIL import Image, ImageDraw
    marschner.mitsuba.set_variant("llvm_ad_rgb")
    marschner.mitsuba.register("marschner")

    ours = {"type": "marschner", "eta": 1.55, "eumelanin": EUMELANIN,
            "pheomelanin": PHEOMELANIN, "beta_r": math.radians(10.0),
            "alpha_r": -2 * math.radians(TILT_DEG)}
    theirs = {"type": "hair", "int_ior": 1.55, "ext_ior": 1.0, "eumelanin": EUMELANIN,
              "pheomelanin": PHEOMELANIN, "longitudinal_roughness": 0.2,
              "azimuthal_roughness": 0.25, "scale_tilt": TILT_DEG}
    panels = []
    with tempfile.TemporaryDirectory() as tmp:
        hair_path = pathlib.Path(tmp) / "lock.hair"
        strands = curly_lock(args.strands)
        hairfile.write(hair_path, strands, default_thickness=0.006, info="a curly lock")
        hair = hairfile.read(hair_path)
        curves = pathlib.Path(tmp) / "lock.txt"
        hair.write_mitsuba_curves(curves)
        print(f"{len(hair.segments)} strands, {len(hair.points)} points "
              f"({hair_path.stat().st_size} bytes as .hair)")
        size = (args.width, args.height)
        # Each BSDF's kernels are compiled by a first small render, kept out of the times;
        # Mitsuba's hair renders in Dr.Jit's default symbolic mode, its fastest.
        for bsdf in (ours, theirs):
            with symbolic(bsdf is theirs):
                render_timed(mi, scene(mi, curves, bsdf, 32, 32, 4))
        # Mitsuba's hair at the same time: the two BSDFs' seconds a sample from short
        # renders taking turns (the machine's load moves), then its spp for the time.
        probe = {id(ours): [], id(theirs): []}
        for _ in range(3):
            for bsdf in (ours, theirs):
                with symbolic(bsdf is theirs):
                    probe[id(bsdf)].append(render_timed(
                        mi, scene(mi, curves, bsdf, *size, 8))[1])
        ratio = float(np.median(probe[id(ours)]) / np.median(probe[id(theirs)]))
        their_spp = max(1, int(round(args.spp * ratio)))
        image, ours_seconds = render_timed(mi, scene(mi, curves, ours, *size, args.spp))
        panels.append((f"libmarschner, {args.spp} spp, {ours_seconds:.1f} s", image))
        with symbolic(True):
            image, their_seconds = render_timed(mi, scene(mi, curves, theirs, *size, their_spp))
            if abs(their_seconds - ours_seconds) > 0.08 * ours_seconds:
                # Once more, in proportion: the short renders' fixed costs differ.
                their_spp = max(1, int(round(their_spp * ours_seconds / their_seconds)))
                image, their_seconds = render_timed(mi, scene(mi, curves, theirs, *size,
                                                              their_spp))
        panels.append((f"Mitsuba hair, {their_spp} spp, {their_seconds:.1f} s", image))
    for name, _ in panels:
        print(f"{name} ({args.width} x {args.height}, llvm_ad_rgb)")
    gap, label = 4, 18
    canvas = Image.new("RGB", (2 * args.width + gap, args.height + label), (255, 255, 255))
    draw = ImageDraw.Draw(canvas)
    for k, (name, image) in enumerate(panels):
        canvas.paste(Image.fromarray(to_srgb8(image)), (k * (args.width + gap), label))
        draw.text((k * (args.width + gap) + 4, 3), name, fill=(0, 0, 0))
    output = pathlib.Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp_output = output.with_name(output.name + ".tmp.png")
    canvas.save(tmp_output, optimize=True)
    tmp_output.replace(output)  # never a half-written picture
    print(f"wrote {output} ({output.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
