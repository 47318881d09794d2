"""`python -m marschner plot ...` and `python -m marschner render ...`.

Angles on the command line are in degrees; --set FIELD=VALUE sets any field of
the parameters in the library's own units (radians), including fields newer
than the named options.
"""

import argparse
import math
import os
import sys

from . import Azimuthal, Kind, LIBRARY_VERSION_STRING, MarschnerError, Model, Params
from .params import FIELDS


def _numbers(text, count=None):
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number list: {text!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"not finite: {text!r}")
    if count is not None and len(values) != count:
        raise argparse.ArgumentTypeError(f"needs {count} comma-separated numbers: {text!r}")
    return values


def _number(text):
    return _numbers(text, 1)[0]


def _triple(text):
    return _numbers(text, 3)


def _assignment(text):
    name, eq, value = text.partition("=")
    if not eq or name not in FIELDS:
        raise argparse.ArgumentTypeError(
            f"--set takes FIELD=VALUE with FIELD one of {', '.join(FIELDS)}: {text!r}")
    field = FIELDS[name]
    if field.is_array:
        return name, _numbers(value, field.length)
    if field.is_float:
        return name, _number(value)
    try:
        return name, int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name} takes an integer: {text!r}") from None


def _size(text):
    w, x, h = text.partition("x")
    try:
        width, height = int(w), int(h)
    except ValueError:
        raise argparse.ArgumentTypeError(f"size is WIDTHxHEIGHT: {text!r}") from None
    if not (x and 0 < width <= 8192 and 0 < height <= 8192):
        raise argparse.ArgumentTypeError(f"size is WIDTHxHEIGHT, each 1 to 8192: {text!r}")
    return width, height


def _add_param_options(parser):
    group = parser.add_argument_group("fiber parameters (defaults: the library's)")
    group.add_argument("--params", metavar="FILE.json",
                       help="start from marschner-fit's parameter file (docs/fit.md); the "
                            "options below change it")
    group.add_argument("--eta", type=_number, help="index of refraction")
    group.add_argument("--sigma-a", type=_triple, metavar="R,G,B",
                       help="absorption per channel, 1/radius")
    group.add_argument("--eccentricity", type=_number, metavar="A",
                       help="minor over major axis, 1 is circular")
    group.add_argument("--alpha-r", type=_number, metavar="DEG",
                       help="R lobe shift; TT and TRT tied to it")
    group.add_argument("--beta-r", type=_number, metavar="DEG",
                       help="R lobe width; TT and TRT tied to it")
    group.add_argument("--glint-scale", type=_number, metavar="K")
    group.add_argument("--glint-width", type=_number, metavar="DEG")
    group.add_argument("--glint-fade", type=_number, metavar="X")
    group.add_argument("--glint-limit", type=_number, metavar="X")
    group.add_argument("--kind", choices=[k.name.lower().replace("_", "-") for k in Kind],
                       help="the model (default marschner)")
    group.add_argument("--azimuthal", choices=[a.name.lower() for a in Azimuthal],
                       help="exit paths by the paper's cubic or exact Snell (default cubic)")
    group.add_argument("--kk-diffuse", type=_triple, metavar="R,G,B",
                       help="Kajiya-Kay K_d per channel")
    group.add_argument("--kk-specular", type=_triple, metavar="R,G,B",
                       help="Kajiya-Kay K_s per channel")
    group.add_argument("--kk-exponent", type=_number, metavar="P",
                       help="Kajiya-Kay specular exponent")
    group.add_argument("--set", type=_assignment, action="append", default=[],
                       metavar="FIELD=VALUE",
                       help="any field in the library's units (radians); repeatable")


def _params(args):
    """The defaults (or the --params file), then the named options together, then the
    --set ones."""
    defaults = Params.from_json(args.params) if args.params else Params()
    fields = {"eta": args.eta, "sigma_a": args.sigma_a, "eccentricity": args.eccentricity,
              "glint_scale": args.glint_scale, "glint_fade": args.glint_fade,
              "glint_limit": args.glint_limit, "kind": args.kind,
              "azimuthal": args.azimuthal, "kk_diffuse": args.kk_diffuse,
              "kk_specular": args.kk_specular, "kk_exponent": args.kk_exponent,
              "glint_width": None if args.glint_width is None else math.radians(args.glint_width)}
    tie = args.alpha_r is not None or args.beta_r is not None
    if args.alpha_r is not None:
        fields["alpha"] = (math.radians(args.alpha_r),) + defaults.alpha[1:]
    if args.beta_r is not None:
        fields["beta"] = (math.radians(args.beta_r),) + defaults.beta[1:]
    params = defaults.replace(**{k: v for k, v in fields.items() if v is not None})
    if tie:
        params.tie_lobes()
    return params.replace(**dict(args.set))


def _parser():
    parser = argparse.ArgumentParser(
        prog="python -m marschner",
        description=f"Pictures of the Marschner hair BCSDF (libmarschner "
                    f"{LIBRARY_VERSION_STRING}).")
    commands = parser.add_subparsers(dest="command", required=True)

    from .pictures.plots import KINDS
    plot = commands.add_parser("plot", help="plot N_p, M_p or the BCSDF (needs matplotlib)")
    plot.add_argument("plot", choices=KINDS,
                      help="azimuthal: N_p(phi); longitudinal: M_p(theta_h); bcsdf: S over "
                           "(theta_h, phi); lobes: all three")
    plot.add_argument("-o", "--output", required=True, help="image file (.png, .svg, .pdf)")
    plot.add_argument("--theta-d", type=_number, default=0.0, metavar="DEG",
                      help="theta_d, default 0")
    plot.add_argument("--dpi", type=int, default=100)
    _add_param_options(plot)

    from .pictures.swatch import STYLES
    render = commands.add_parser("render", help="render a hair swatch to PNG (and EXR)")
    render.add_argument("-o", "--output", required=True, help="PNG file")
    render.add_argument("--exr", metavar="PATH",
                        help="also write linear OpenEXR here (default: beside the PNG when "
                             "the openexr package is present)")
    render.add_argument("--no-exr", action="store_true", help="write no EXR")
    render.add_argument("--size", type=_size, default=(320, 320), metavar="WxH")
    render.add_argument("--strands", type=int, default=300)
    render.add_argument("--style", choices=STYLES, default="both")
    render.add_argument("--seed", type=int, default=1)
    render.add_argument("--light", type=_triple, metavar="X,Y,Z",
                        help="direction towards the light (x right, y up, z to the camera)")
    render.add_argument("--exposure", type=_number,
                        help="scale of radiance before sRGB encoding (default: automatic)")
    render.add_argument("--supersample", type=int, default=2)
    _add_param_options(render)

    commands.add_parser("version", help="print the library's and the package's versions")
    return parser


def _plot(args):
    from .pictures import plots
    with Model(_params(args)) as model:
        fig = plots.figure(args.plot, model, math.radians(args.theta_d))
    plots.save_figure(fig, args.output, dpi=args.dpi)
    print(f"wrote {args.output}")


def _render(args):
    from .pictures import imagefile, render, swatch
    if args.exr and args.no_exr:
        raise ValueError("--exr and --no-exr together")
    exr_path = args.exr
    if exr_path is None and not args.no_exr and imagefile.exr_available():
        exr_path = os.path.splitext(args.output)[0] + ".exr"
    if exr_path is not None and not imagefile.exr_available():
        raise ImportError("--exr needs the `openexr` package (pip install openexr)")
    if args.strands < 1:
        raise ValueError("--strands must be at least 1")
    strands = swatch.hair_swatch(args.strands, args.style, seed=args.seed)
    width, height = args.size
    with Model(_params(args)) as model:
        result = render.render_strands(model, strands, width=width, height=height,
                               light=args.light or render.DEFAULT_LIGHT,
                               supersample=args.supersample)
    # The PNG and the EXR together, or neither.
    writes = [(args.output, lambda tmp: result.save_png(tmp, args.exposure))]
    if exr_path is not None:
        writes.append((exr_path, result.save_exr))
    imagefile.replace_all_atomically(writes)
    for path, _ in writes:
        print(f"wrote {path}")


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        if args.command == "version":
            from . import HEADER_VERSION, __version__
            print(f"marschner {__version__}, libmarschner {LIBRARY_VERSION_STRING} "
                  f"(built against {'.'.join(map(str, HEADER_VERSION))})")
        elif args.command == "plot":
            _plot(args)
        else:
            _render(args)
    except (MarschnerError, ValueError, ImportError, OSError) as e:
        print(f"python -m marschner {args.command}: error: {e}", file=sys.stderr)
        return 2
    return 0
