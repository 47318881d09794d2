"""Figures of the lobes with matplotlib (an optional dependency, imported on use).

Figures are made with matplotlib's object API (Figure, not pyplot), so no
window system or global figure state is involved.
"""

from __future__ import annotations

import math
import os
from typing import Any, Callable, Dict, Tuple

import numpy as np

from .. import Model
from . import lobes as lobe_data
from .._outputs import PathLike, write_outputs

LOBE_NAMES = ("R", "TT", "TRT")
_CHANNEL_COLOURS = ("#c0392b", "#27ae60", "#2471a3")
_LOBE_STYLES = ("-", "--", ":")


def _figure(width: float, height: float) -> Any:
    try:
        from matplotlib.figure import Figure
    except ImportError as e:
        raise ImportError("plots need matplotlib: pip install matplotlib (or Debian's "
                          "python3-matplotlib)") from e
    return Figure(figsize=(width, height), layout="constrained")


def draw_azimuthal(ax: Any, model: Model, theta_d: float = 0.0) -> None:
    """N_p(phi) per lobe and channel, log scale, phi in degrees."""
    phi = np.linspace(-math.pi, math.pi, 1441)
    n_p = lobe_data.azimuthal(model, phi, theta_d)
    degrees = np.degrees(phi)
    for p, name in enumerate(LOBE_NAMES[:n_p.shape[1]]):
        for c, colour in enumerate(_CHANNEL_COLOURS):
            if p == 0 and c > 0:
                break  # N_R is the same in every channel
            ax.plot(degrees, n_p[:, p, c], _LOBE_STYLES[p % 3],
                    color="black" if p == 0 else colour,
                    label=name if p == 0 else f"{name} ({'RGB'[c]})", linewidth=1.2)
    ax.set_yscale("log")
    positive = n_p[n_p > 0]
    if positive.size:
        ax.set_ylim(max(positive.min(), positive.max() * 1e-4), positive.max() * 2)
    ax.set_xlim(-180, 180)
    ax.set_xticks(range(-180, 181, 90))
    ax.set_xlabel("phi (degrees)")
    ax.set_ylabel("N_p (1/rad)")
    ax.set_title(f"N_p(phi), theta_d = {math.degrees(theta_d):g} deg")
    ax.legend(fontsize="small", ncol=2)


def draw_longitudinal(ax: Any, model: Model, theta_d: float = 0.0) -> None:
    """M_p(theta_h) per lobe, theta_h in degrees."""
    limit = 0.5 * math.pi - abs(theta_d)
    theta_h = np.linspace(-limit, limit, 721)
    m_p = lobe_data.longitudinal(model, theta_h, theta_d)
    for p in range(m_p.shape[-1]):
        ax.plot(np.degrees(theta_h), m_p[:, p], _LOBE_STYLES[p % 3], color="black",
                label=LOBE_NAMES[p] if p < len(LOBE_NAMES) else str(p))
    ax.set_xlabel("theta_h (degrees)")
    ax.set_ylabel("M_p (1/rad)")
    ax.set_title("M_p(theta_h)")
    ax.legend(fontsize="small")


def draw_bcsdf(ax: Any, model: Model, theta_d: float = 0.0, n_theta: int = 181,
               n_phi: int = 361) -> None:
    """log10 of S's luminance over (phi, theta_h) at fixed theta_d."""
    theta_h, phi, rgb, _ = lobe_data.bcsdf_grid(model, theta_d, n_theta, n_phi)
    y = lobe_data.luminance(rgb)
    top = y.max()
    floor = top * 1e-4 if top > 0 else 1.0
    image = np.log10(np.maximum(y, floor))
    extent = (-180, 180, math.degrees(theta_h[0]), math.degrees(theta_h[-1]))
    shown = ax.imshow(image, origin="lower", extent=extent, aspect="auto", cmap="magma")
    ax.set_xlabel("phi (degrees)")
    ax.set_ylabel("theta_h (degrees)")
    ax.set_xticks(range(-180, 181, 90))
    ax.set_title(f"log10 S, theta_d = {math.degrees(theta_d):g} deg")
    ax.figure.colorbar(shown, ax=ax, label="log10 S (1/sr)")


_DRAWERS: Dict[str, Tuple[Callable[[Any, Model, float], None], Tuple[float, float]]] = {
    "azimuthal": (draw_azimuthal, (5.0, 3.6)),
    "longitudinal": (draw_longitudinal, (5.0, 3.6)),
    "bcsdf": (draw_bcsdf, (5.0, 3.6)),
}

KINDS = (*_DRAWERS, "lobes")


def figure(kind: str, model: Model, theta_d: float = 0.0) -> Any:
    """A Figure of one kind: azimuthal, longitudinal, bcsdf, or lobes (all three)."""
    if kind == "lobes":
        fig = _figure(13.5, 3.6)
        axes = fig.subplots(1, 3)
        for ax, name in zip(axes, _DRAWERS):
            _DRAWERS[name][0](ax, model, theta_d)
        return fig
    if kind not in _DRAWERS:
        raise ValueError(f"unknown plot {kind!r}; one of {', '.join(KINDS)}")
    draw, size = _DRAWERS[kind]
    fig = _figure(*size)
    draw(fig.add_subplot(), model, theta_d)
    return fig


def figure_writer(fig: Any, path: PathLike, dpi: int = 100) -> Callable[[str], None]:
    """A writer of the figure, in the format of `path`'s suffix (png without one),
    at the path it is given."""
    name = os.fspath(path)
    suffix = name.rsplit(".", 1)[-1] if "." in os.path.basename(name) else "png"

    def write(tmp: str) -> None:
        fig.savefig(tmp, dpi=dpi, format=suffix)

    return write


def save_figure(fig: Any, path: PathLike, dpi: int = 100) -> None:
    """Writes the figure to `path` (format from its suffix), all or nothing."""
    write_outputs([(path, figure_writer(fig, path, dpi))])
