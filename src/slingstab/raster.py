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
