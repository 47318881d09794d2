"""`python -m marschner plot ...` and `python -m marschner render ...`.

Angles on the command line are in degrees; --set FIELD=VALUE sets any field of
the parameters in the library's own units (radians), including fields newer
than the named options.

Exit status, as the C tools: 0 done, 1 failed (an input file unreadable or
malformed, an optional package missing, a write that failed), 2 a command line
that cannot be carried out (argparse's usage errors, a flag's value out of its
range, conflicting flags, an output that names an input or another output).
--help prints to stdout and exits 0. Outputs are all or none and never replace
an input (_outputs.write_outputs).
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from . import Azimuthal, Kind, LIBRARY_VERSION_STRING, MarschnerError, Model, Params
from ._outputs import OutputError, write_outputs
from .errors import InvalidAlphaError, InvalidBetaError, InvalidGlintWidthError
from .params import FIELDS

EXIT_FAILURE = 1
EXIT_USAGE = 2


class UsageError(Exception):
    """A command line that cannot be carried out: exit status 2."""


class _Parser(argparse.ArgumentParser):
    """argparse, with values that start with a minus sign and a digit (or '-.')
    taken as values: `--light -1,1,1` or `--alpha-r -6`. argparse's own test
    takes only a plain negative number (-1 or -1.5) as one, so a list such as
    -1,1,1 was read as an unknown option. No option here looks like a number."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")


def _numbers(text: str, count: Optional[int] = None) -> List[float]:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number list: {text!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"not finite: {text!r}")
    if count is not None and len(values) != count:
        raise argparse.ArgumentTypeError(f"needs {count} comma-separated numbers: {text!r}")
    return values


def _number(text: str) -> float:
    return _numbers(text, 1)[0]


def _triple(text: str) -> List[float]:
    return _numbers(text, 3)


def _integer(low: int, high: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} is outside [{low}, {high}]")
        return value
    parse.__name__ = "integer"
    return parse


def _assignment(text: str) -> Tuple[str, object]:
    name, eq, value = text.partition("=")
    if not eq or name not in FIELDS:
        raise argparse.ArgumentTypeError(
            f"--set takes FIELD=VALUE with FIELD one of {', '.join(FIELDS)}: {text!r}")
    field = FIELDS[name]
    if field.is_array:
        return name, _numbers(value, field.length)
    if field.is_float:
        return name, _number(value)
    if field.enum is not None and not value.lstrip("-").isdigit():
        return name, value  # a name, checked by Params
    try:
        return name, int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name} takes an integer: {text!r}") from None


def _size(text: str) -> Tuple[int, int]:
    w, x, h = text.partition("x")
    try:
        width, height = int(w), int(h)
    except ValueError:
        raise argparse.ArgumentTypeError(f"size is WIDTHxHEIGHT: {text!r}") from None
    if not (x and 0 < width <= 8192 and 0 < height <= 8192):
        raise argparse.ArgumentTypeError(f"size is WIDTHxHEIGHT, each 1 to 8192: {text!r}")
    return width, height


def _add_param_options(parser: argparse.ArgumentParser) -> None:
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
                       help="R lobe shift in degrees; TT and TRT tied to it")
    group.add_argument("--beta-r", type=_number, metavar="DEG",
                       help="R lobe width in degrees; TT and TRT tied to it")
    group.add_argument("--glint-scale", type=_number, metavar="K")
    group.add_argument("--glint-width", type=_number, metavar="DEG", help="in degrees")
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


# The flags given in degrees, the library's error for each, and its range in
# degrees: the library's bounds (params.h) with TT and TRT tied to R
# (alpha_TRT = -3/2 alpha_R within +-90; beta_TT = beta_R / 2 >= 1e-8 rad,
# beta_TRT = 2 beta_R <= 180).
_DEGREE_FLAGS = {
    "alpha_r": ("--alpha-r", InvalidAlphaError, "[-60, 60] degrees (TRT's shift, -3/2 of R's, "
                                                "must stay within [-90, 90])"),
    "beta_r": ("--beta-r", InvalidBetaError, "[1.15e-6, 90] degrees (TT's width is half of "
                                             "R's and TRT's twice: each within [5.73e-7, "
                                             "180])"),
    "glint_width": ("--glint-width", InvalidGlintWidthError, "[5.73e-7, 180] degrees"),
}


def _params(args: argparse.Namespace) -> Params:
    """The defaults (or the --params file), then the named options together, then the
    --set ones. A bad file is a failure (MarschnerError, ValueError); a bad flag a
    UsageError in the flag's own unit."""
    base = Params.from_json(args.params) if args.params else Params()
    fields: Dict[str, Any] = {
        "eta": args.eta, "sigma_a": args.sigma_a, "eccentricity": args.eccentricity,
        "glint_scale": args.glint_scale, "glint_fade": args.glint_fade,
        "glint_limit": args.glint_limit, "kind": args.kind, "azimuthal": args.azimuthal,
        "kk_diffuse": args.kk_diffuse, "kk_specular": args.kk_specular,
        "kk_exponent": args.kk_exponent,
        "glint_width": None if args.glint_width is None else math.radians(args.glint_width)}
    if args.alpha_r is not None:
        fields["alpha"] = (math.radians(args.alpha_r),) + base.alpha[1:]
    if args.beta_r is not None:
        fields["beta"] = (math.radians(args.beta_r),) + base.beta[1:]
    try:
        params = base._replaced({k: v for k, v in fields.items() if v is not None})
        if args.alpha_r is not None or args.beta_r is not None:
            params.tie_lobes()
    except (MarschnerError, ValueError, TypeError) as e:
        for name, (flag, error, limits) in _DEGREE_FLAGS.items():
            value = getattr(args, name)
            if isinstance(e, error) and value is not None:
                raise UsageError(f"{flag} {value:g}: outside {limits}") from None
        raise UsageError(str(e)) from None
    try:
        return params._replaced(dict(args.set))
    except (MarschnerError, ValueError, TypeError) as e:
        raise UsageError(f"--set (library units: radians, 1/radius): {e}") from None


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="python -m marschner",
        description=f"Pictures of the Marschner hair BCSDF (libmarschner "
                    f"{LIBRARY_VERSION_STRING}). Exit status: 0 done, 1 failed, 2 usage.")
    commands = parser.add_subparsers(dest="command", required=True)

    from .pictures.plots import KINDS
    plot = commands.add_parser("plot", help="plot N_p, M_p or the BCSDF (needs matplotlib)")
    plot.add_argument("plot", choices=KINDS,
                      help="azimuthal: N_p(phi); longitudinal: M_p(theta_h); bcsdf: S over "
                           "(theta_h, phi); lobes: all three")
    plot.add_argument("-o", "--output", required=True, help="image file (.png, .svg, .pdf)")
    plot.add_argument("--theta-d", type=_number, default=0.0, metavar="DEG",
                      help="theta_d in degrees, in (-90, 90); default 0")
    plot.add_argument("--dpi", type=_integer(1, 2400), default=100)
    _add_param_options(plot)

    from .pictures.swatch import STYLES
    render = commands.add_parser("render", help="render a hair swatch to PNG (and EXR)")
    render.add_argument("-o", "--output", required=True, help="PNG file")
    render.add_argument("--exr", metavar="PATH",
                        help="also write linear OpenEXR here (default: beside the PNG when "
                             "the openexr package is present)")
    render.add_argument("--no-exr", action="store_true", help="write no EXR")
    render.add_argument("--size", type=_size, default=(320, 320), metavar="WxH")
    render.add_argument("--strands", type=_integer(1, 100000), default=300)
    render.add_argument("--style", choices=STYLES, default="both")
    render.add_argument("--seed", type=int, default=1)
    render.add_argument("--light", type=_triple, metavar="X,Y,Z",
                        help="direction towards the light (x right, y up, z to the camera), "
                             "not zero")
    render.add_argument("--exposure", type=_number,
                        help="scale of radiance before sRGB encoding, > 0 (default: automatic)")
    render.add_argument("--supersample", type=_integer(1, 16), default=2)
    _add_param_options(render)

    commands.add_parser("version", help="print the library's and the package's versions")
    return parser


def _inputs(args: argparse.Namespace) -> List[Tuple[str, str]]:
    return [("--params", args.params)] if args.params else []


def _plot(args: argparse.Namespace) -> List[str]:
    if not abs(args.theta_d) < 90.0:
        raise UsageError(f"--theta-d {args.theta_d:g}: outside (-90, 90) degrees")
    from .pictures import plots
    params = _params(args)
    with Model(params) as model:
        try:
            fig = plots.figure(args.plot, model, math.radians(args.theta_d))
        except ValueError as e:  # a plot the model has not (N_p of Kajiya-Kay)
            raise UsageError(str(e)) from None
    write_outputs([(args.output, plots.figure_writer(fig, args.output, dpi=args.dpi))],
                  inputs=_inputs(args))
    return [args.output]


def _render(args: argparse.Namespace) -> List[str]:
    from .pictures import imagefile, render, swatch
    if args.exr and args.no_exr:
        raise UsageError("--exr and --no-exr together")
    if args.exposure is not None and not args.exposure > 0.0:
        raise UsageError(f"--exposure {args.exposure:g}: must be > 0")
    if args.light is not None and not any(args.light):
        raise UsageError("--light 0,0,0: the direction towards the light must not be zero")
    exr_path = args.exr
    if exr_path is None and not args.no_exr and imagefile.exr_available():
        exr_path = os.path.splitext(args.output)[0] + ".exr"
    if exr_path is not None:
        imagefile.require_openexr()  # ImportError naming the package to install
    params = _params(args)
    strands = swatch.hair_swatch(args.strands, args.style, seed=args.seed)
    width, height = args.size
    with Model(params) as model:
        result = render.render_strands(model, strands, width=width, height=height,
                                       light=args.light or render.DEFAULT_LIGHT,
                                       supersample=args.supersample)
    # The PNG and the EXR together, or neither.
    writes: List[Tuple[str, Callable[[str], object]]] = [
        (args.output, imagefile.png_writer(result.srgb8(args.exposure)))]
    if exr_path is not None:
        writes.append((exr_path, imagefile.exr_writer(result.radiance)))
    write_outputs(writes, inputs=_inputs(args))
    return [path for path, _ in writes]


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    prefix = f"python -m marschner {args.command}: error:"
    try:
        if args.command == "version":
            from . import HEADER_VERSION, __version__
            print(f"marschner {__version__}, libmarschner {LIBRARY_VERSION_STRING} "
                  f"(built against {'.'.join(map(str, HEADER_VERSION))})")
            return 0
        written = _plot(args) if args.command == "plot" else _render(args)
    except (UsageError, OutputError) as e:
        print(f"{prefix} {e}", file=sys.stderr)
        return EXIT_USAGE
    except (MarschnerError, ValueError, ImportError, OSError) as e:
        print(f"{prefix} {e}", file=sys.stderr)
        return EXIT_FAILURE
    for path in written:
        print(f"wrote {path}")
    return 0
