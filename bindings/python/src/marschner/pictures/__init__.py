"""Pictures of the model: the lobes' factors and the BCSDF (lobes, plots) and a
preview render of a hair swatch (swatch, render, imagefile).

Everything but `plots` needs numpy alone; `plots` needs matplotlib.
"""

from .imagefile import exr_available, write_exr, write_png
from .lobes import azimuthal, bcsdf_grid, longitudinal, luminance
from .render import DEFAULT_LIGHT, Render, render_strands
from .swatch import STYLES, hair_swatch

__all__ = ["azimuthal", "longitudinal", "bcsdf_grid", "luminance", "render_strands", "Render",
           "DEFAULT_LIGHT", "hair_swatch", "STYLES", "write_png", "write_exr",
           "exr_available"]
