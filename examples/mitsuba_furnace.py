"""The white furnace in Mitsuba 3: a dense tuft of white wavy curves under a constant
environment of radiance 1, path traced to depth 64. A fiber that neither absorbs
nor creates energy renders 1 wherever hair covers the view. Three panels side by
side: libmarschner's energy-conserving configuration (d'Eon's lobe, conserving
glints and the residual lobe, sigma_a 0), the paper's default (sigma_a 0, which
loses energy at most angles: docs/model.md, "Energy"), and Mitsuba's own `hair`
BSDF (Chiang et al. 2016, white). Each panel is labelled with the mean of the hair
pixels and its standard error.

    build/python-venv/bin/python examples/mitsuba_furnace.py [-o PATH] [--spp 64]

The picture goes to the system's temporary folder unless -o says where
(docs/images/mitsuba-furnace.png for the README).
"""

import argparse
import math
import pathlib
import tempfile

import numpy as np

import marschner.mitsuba  # first: it points Dr.Jit at an LLVM that compiles its code


def write_tuft(path, count=400, seed=4):
    """`count` white wavy curves filling the view (Mitsuba's curve file: x y z radius
    a control point, a blank line between curves)."""
    rng = np.random.default_rng(seed)
    lines = []
    for _ in range(count):
        x0, z0 = rng.uniform(-0.55, 0.55), rng.normal(0.0, 0.15)
        phase = rng.uniform(0, 2 * math.pi)
        for y in np.linspace(0.9, -0.9, 7):
            lines.append(f"{x0 + 0.03 * math.sin(4 * y + phase):.6f} {y:.6f} "
                         f"{z0 + 0.02 * math.cos(3 * y + phase):.6f} 0.008")
        lines.append("")
    path.write_text("\n".join(lines))


def scene(mi, curves, bsdf, size, spp):
    T = mi.ScalarTransform4f
    return mi.load_dict({
        "type": "scene", "integrator": {"type": "path", "max_depth": 64},
        "sensor": {"type": "perspective", "fov": 22,
                   "to_world": T().look_at(origin=[0, 0, 3.2], target=[0, 0, 0], up=[0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": size, "height": size,
                            "rfilter": {"type": "box"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp, "seed": 1}},
        "strands": {"type": "bsplinecurve", "filename": str(curves), "bsdf": bsdf},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [1, 1, 1]}}})


def to_srgb8(image):
    image = np.clip(np.asarray(image, dtype=np.float64), 0.0, None)
    srgb = np.where(image <= 0.0031308, 12.92 * image, 1.055 * np.power(image, 1 / 2.4) - 0.055)
    return (np.clip(srgb, 0, 1) * 255 + 0.5).astype(np.uint8)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output",
                        default=str(pathlib.Path(tempfile.gettempdir()) / "mitsuba-furnace.png"))
    parser.add_argument("--size", type=int, default=200)
    parser.add_argument("--spp", type=int, default=64)
    args = parser.parse_args()

    import mitsuba as mi
    from PIL import Image, ImageDraw
    marschner.mitsuba.set_variant("llvm_ad_rgb")
    marschner.mitsuba.register("marschner")
    white = {"sigma_a": [0, 0, 0]}
    bsdfs = [
        ("libmarschner conserving", {"type": "marschner", "longitudinal": "deon",
                                      "glint_mode": "conserve",
                                      "features": "R|TT|TRT|GLINTS|RESIDUAL", **white}),
        ("libmarschner paper's", {"type": "marschner", **white}),
        ("Mitsuba hair", {"type": "hair", "eumelanin": 0.0, "pheomelanin": 0.0}),
    ]
    panels = []
    with tempfile.TemporaryDirectory() as tmp:
        curves = pathlib.Path(tmp) / "tuft.txt"
        write_tuft(curves)
        black = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0, 0, 0]}}
        mask = np.asarray(mi.render(scene(mi, curves, black, args.size, 4)))[..., 1] < 0.02
        for name, bsdf in bsdfs:
            image = np.asarray(mi.render(scene(mi, curves, bsdf, args.size, args.spp)))
            pixels = image[mask].mean(axis=-1)
            mean, se = pixels.mean(), pixels.std(ddof=1) / math.sqrt(pixels.size)
            print(f"{name}: {mean:.4f} +- {se:.4f} ({mask.mean():.0%} of the pixels are hair)")
            panels.append((f"{name}\nhair pixels {mean:.3f} +- {se:.3f}", image))
    gap, label_height = 4, 30
    canvas = Image.new("RGB", (3 * args.size + 2 * gap, args.size + label_height), (255, 255, 255))
    draw = ImageDraw.Draw(canvas)
    for k, (label, image) in enumerate(panels):
        canvas.paste(Image.fromarray(to_srgb8(image)), (k * (args.size + gap), label_height))
        draw.multiline_text((k * (args.size + gap) + 2, 2), label, fill=(0, 0, 0))
    output = pathlib.Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp_output = output.with_name(output.name + ".tmp.png")
    canvas.save(tmp_output, optimize=True)
    tmp_output.replace(output)  # never a half-written picture
    print(f"wrote {output} ({output.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
