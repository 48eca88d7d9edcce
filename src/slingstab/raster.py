"""The raster budget: how many pixels a PNG figure may have, checked before it is drawn.

Agg draws into one RGBA buffer of :data:`BYTES_PER_PIXEL` bytes a pixel, and the PNG encoder
holds further copies: a whole command peaks at about 11 bytes a pixel (measured: 97 million
pixels, 1.06 GB).  A figure's pixels
are its size [in] times ``dpi`` squared, so a 12-panel chart at 2400 dpi would need 11 GB;
:data:`MAX_PIXELS` bounds every figure, whatever its size and ``--dpi``.
"""
from __future__ import annotations

from .errors import InputError

#: Most pixels one figure may have (a 6.4 x 4.8 in figure up to ~1270 dpi, 12 panels in a row up to
#: ~450 dpi): a peak of about 0.6 GB.
MAX_PIXELS = 50_000_000
#: Default raster resolution of saved figures [dpi]: sharp enough for a paper.
DPI = 200
#: Bytes of Agg's RGBA buffer per pixel.
BYTES_PER_PIXEL = 4


def pixels(width_in: float, height_in: float, dpi: float) -> tuple[int, int]:
    """(width, height) [pixels] of a figure of ``width_in`` x ``height_in`` [in] at ``dpi`` [1/in]."""
    return int(round(width_in * dpi)), int(round(height_in * dpi))


def check(width_in: float, height_in: float, dpi: float, what: str = "the figure") -> None:
    """Refuse a raster of more than :data:`MAX_PIXELS`, with the memory it would need.

    Raises
    ------
    InputError
        Naming the size in pixels, the buffer it needs [GiB] and the budget.
    """
    w, h = pixels(width_in, height_in, dpi)
    if w * h > MAX_PIXELS:
        raise InputError(
            f"{what} at {dpi:g} dpi would be {w:,} x {h:,} pixels, {w * h * BYTES_PER_PIXEL / 2**30:.1f} GiB "
            f"to draw, more than the {MAX_PIXELS:,} pixels ({MAX_PIXELS * BYTES_PER_PIXEL / 2**30:.1f} GiB) "
            f"a figure may have; lower --dpi")


#: One panel of each grid chart kind [in]; a figure is panels side by side plus a title band.
PANEL_INCHES = {"stability-region": (4.4, 3.6), "growth-rate": (4.6, 3.6), "stability-region-speed": (6.0, 4.4)}
#: Height of the title and legend band above a panel grid [in]; narrowest panel-grid figure [in].
TITLE_BAND, MIN_GRID_WIDTH = 0.9, 6.4
#: The single-axes chart kinds' own sizes [in].
FIGURE_INCHES = {"critical-length": (6.0, 4.6), "critical-length-lag": (6.4, 4.8), "critical-length-speed": (6.0, 4.6),
                 "simulate": (11.0, 10.0)}


def panel_shape(counts) -> tuple[int, int]:
    """(rows, columns) of the panels for the value counts of the non-axis parameters that vary."""
    counts = [n for n in counts if n > 1]
    if len(counts) == 1:
        return 1, counts[0]
    return (counts[0], counts[1]) if counts else (1, 1)


def grid_inches(rows: int, cols: int, panel) -> tuple[float, float]:
    """Own size [in] of a figure of ``rows`` x ``cols`` panels of ``panel`` [in]."""
    return max(MIN_GRID_WIDTH, panel[0] * cols), panel[1] * rows + TITLE_BAND


def sized(own, width=None, height=None) -> tuple[float, float]:
    """A chart's size [in]: its ``own`` size, or the width/height asked for (a missing height keeps the aspect)."""
    w = own[0] if width is None else width
    return w, (height if height is not None else own[1] * w / own[0])
