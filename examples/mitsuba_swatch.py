"""A strand swatch in Mitsuba 3 (scalar_rgb): libmarschner's BSDF (marschner.mitsuba)
beside Mitsuba's own `hair` BSDF (Chiang et al. 2016) on the same curves, lights and
camera, written side by side as a PNG.

    build/python-venv/bin/python examples/mitsuba_swatch.py [-o PATH]

The picture goes to the system's temporary folder unless -o says where
(docs/images/mitsuba-swatch.png for the README).

Both fibers: eumelanin 0.8 and pheomelanin 0.1 (the same sigma_a, 1/radius),
eta 1.55, longitudinal width about 10 degrees (beta_R 0.1745 rad; Mitsuba's
longitudinal_roughness 0.2 gives a standard deviation 0.726 b + 0.812 b^2 =
0.178 rad), cuticle tilt 3 degrees (alpha_R = -2 x 3 degrees). Mitsuba's
`path` integrator, max_depth 3 (direct light and one inter-reflection).
"""

import argparse
import math
import pathlib
import tempfile
import time

import numpy as np

EUMELANIN, PHEOMELANIN = 0.8, 0.1
TILT_DEG = 3.0


def write_strands(path, count=120, seed=7):
    """`count` wavy strands hanging down a 2 x 2 swatch (bsplinecurve control points,
    x y z radius a line, a blank line between curves), root at the top."""
    rng = np.random.default_rng(seed)
    lines = []
    for k in range(count):
        x0 = -1.0 + 2.0 * (k + rng.random()) / count
        z0 = 0.15 * rng.standard_normal()
        phase, amplitude = rng.uniform(0, 2 * math.pi), rng.uniform(0.02, 0.06)
        for y in np.linspace(1.1, -1.1, 12):
            x = x0 + amplitude * math.sin(4.0 * y + phase)
            z = z0 + 0.5 * amplitude * math.cos(3.0 * y + phase)
            lines.append(f"{x:.5f} {y:.5f} {z:.5f} 0.01")
        lines.append("")
    # Mitsuba 3.9.1's bsplinecurve indexes one segment past the end for a hit at the
    # very end of its last curve (clamped upstream since), which crashes it: a tiny
    # curve far away ends the file, so that no path reaches that end.
    lines += [f"50 {50 + 0.1 * k:.1f} 50 0.0001" for k in range(4)] + [""]
    pathlib.Path(path).write_text("\n".join(lines))


def scene(mi, strands, bsdf, width, height, spp):
    T = mi.ScalarTransform4f
    return mi.load_dict({
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 3},
        "sensor": {"type": "perspective", "fov": 34,
                   "to_world": T().look_at(origin=[0, 0, 3.6], target=[0, 0, 0], up=[0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": width, "height": height,
                            "rfilter": {"type": "gaussian"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp, "seed": 1}},
        "strands": {"type": "bsplinecurve", "filename": str(strands), "bsdf": bsdf},
        # A key light above and in front, a dim sky all round.
        "key": {"type": "rectangle",
                "to_world": T().look_at(origin=[1.2, 2.5, 2.5], target=[0, 0, 0],
                                        up=[0, 1, 0]).scale(0.8),
                "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [9, 9, 8.5]}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [0.06, 0.07, 0.09]}},
    })


def to_srgb8(image):
    image = np.clip(np.asarray(image, dtype=np.float64), 0.0, None)
    srgb = np.where(image <= 0.0031308, 12.92 * image,
                    1.055 * np.power(image, 1 / 2.4) - 0.055)
    return (np.clip(srgb, 0, 1) * 255 + 0.5).astype(np.uint8)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output",
                        default=str(pathlib.Path(tempfile.gettempdir()) / "mitsuba-swatch.png"))
    parser.add_argument("--width", type=int, default=200)
    parser.add_argument("--height", type=int, default=200)
    parser.add_argument("--spp", type=int, default=16)
    args = parser.parse_args()

    import marschner.mitsuba  # before mitsuba: it points Dr.Jit at a working LLVM
    import mitsuba as mi
    marschner.mitsuba.set_variant("scalar_rgb")
    marschner.mitsuba.register("marschner")
    from PIL import Image, ImageDraw

    ours = {"type": "marschner", "eta": 1.55, "eumelanin": EUMELANIN,
            "pheomelanin": PHEOMELANIN, "beta_r": math.radians(10.0),
            "alpha_r": -2 * math.radians(TILT_DEG), "azimuthal": "exact"}
    theirs = {"type": "hair", "int_ior": 1.55, "ext_ior": 1.0, "eumelanin": EUMELANIN,
              "pheomelanin": PHEOMELANIN, "longitudinal_roughness": 0.2,
              "azimuthal_roughness": 0.25, "scale_tilt": TILT_DEG}
    images = []
    with tempfile.TemporaryDirectory() as tmp:
        strands = pathlib.Path(tmp) / "strands.txt"
        write_strands(strands)
        for name, bsdf in (("libmarschner", ours), ("Mitsuba hair", theirs)):
            start = time.perf_counter()
            image = mi.render(scene(mi, strands, bsdf, args.width, args.height, args.spp))
            seconds = time.perf_counter() - start
            print(f"{name}: {args.width}x{args.height}, {args.spp} spp, {seconds:.1f} s")
            images.append((name, to_srgb8(image)))
    gap = 4
    canvas = Image.new("RGB", (2 * args.width + gap, args.height + 18), (255, 255, 255))
    draw = ImageDraw.Draw(canvas)
    for k, (name, pixels) in enumerate(images):
        canvas.paste(Image.fromarray(pixels), (k * (args.width + gap), 18))
        draw.text((k * (args.width + gap) + 4, 3), name, fill=(0, 0, 0))
    output = pathlib.Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp_output = output.with_name(output.name + ".tmp.png")
    canvas.save(tmp_output, optimize=True)
    tmp_output.replace(output)  # never a half-written picture
    print(f"wrote {args.output} ({pathlib.Path(args.output).stat().st_size} bytes)")


if __name__ == "__main__":
    main()
