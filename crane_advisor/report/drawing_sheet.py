"""The drawing sheet shared by the lift's plan and elevation: a figure whose axes are drawn to
a standard scale (1:N at 100 % print: the axes' inches are the metres over N), a scale bar,
dimension lines with their values and units, and the front/north arrow.

Everything is drawn with matplotlib's object API (no pyplot) on the Agg canvas; each drawn
element carries a ``gid`` so that tests read its coordinates back from the artists.
"""

from __future__ import annotations

import math

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from matplotlib.text import Annotation

__all__ = ["SCALES", "INCH_M", "choose_scale", "scaled_axes", "nice_length", "scale_bar", "dimension",
           "direction_arrow"]

#: The drawing scales offered, 1:N (BS EN ISO 5455 recommended scales and their halves).
SCALES = (1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000)

#: Metres per inch.
INCH_M = 0.0254

#: Margins of the sheet round the axes, inches (left, right, bottom, top).
MARGINS = (0.55, 0.25, 0.5, 0.45)


def choose_scale(width_m: float, height_m: float, max_width_in: float, max_height_in: float) -> int:
    """The largest standard scale (smallest N of :data:`SCALES`) at which a ``width_m`` x
    ``height_m`` drawing fits in ``max_width_in`` x ``max_height_in`` inches.

    Parameters
    ----------
    width_m, height_m : float
        The drawn extent, m.
    max_width_in, max_height_in : float
        The room for the axes, inches.

    Returns
    -------
    int
        N of 1:N.

    Examples
    --------
    >>> choose_scale(60.0, 40.0, 6.5, 8.0)
    500
    """
    for n in SCALES:
        if width_m / n / INCH_M <= max_width_in and height_m / n / INCH_M <= max_height_in:
            return n
    return SCALES[-1]


def scaled_axes(xlim: tuple[float, float], ylim: tuple[float, float], scale: int,
                metres_per_unit: float, below_in: float = 0.0) -> tuple[Figure, Axes]:
    """A figure whose axes show ``xlim`` x ``ylim`` (display units) at 1:``scale``.

    Parameters
    ----------
    xlim, ylim : (float, float)
        The axes' limits, display units.
    scale : int
        N of 1:N.
    metres_per_unit : float
        Metres per display unit (1 for m, 0.3048 for ft).
    below_in : float
        Room under the axes for a legend, inches.

    Returns
    -------
    (Figure, Axes)
    """
    width = (xlim[1] - xlim[0]) * metres_per_unit / scale / INCH_M
    height = (ylim[1] - ylim[0]) * metres_per_unit / scale / INCH_M
    left, right, bottom, top = MARGINS
    bottom += below_in
    fig = Figure(figsize=(width + left + right, height + bottom + top))
    FigureCanvasAgg(fig)
    total_w, total_h = width + left + right, height + bottom + top
    ax = fig.add_axes((left / total_w, bottom / total_h, width / total_w, height / total_h))
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal", adjustable="box")
    ax.tick_params(labelsize=7)
    ax.grid(True, alpha=0.15, linewidth=0.5)
    return fig, ax


def nice_length(span: float) -> float:
    """A round length (1, 2 or 5 x 10^k) near a fifth of ``span``.

    Parameters
    ----------
    span : float
        The drawing's width, any unit.

    Returns
    -------
    float

    Examples
    --------
    >>> nice_length(60.0), nice_length(7.0)
    (10.0, 1.0)
    """
    target = span / 5
    power = 10.0 ** math.floor(math.log10(target))
    return max(m * power for m in (1.0, 2.0, 5.0) if m * power <= target)


def scale_bar(ax: Axes, x: float, y: float, length: float, unit: str, scale: int) -> Rectangle:
    """A scale bar of ``length`` display units from (``x``, ``y``), in two halves black and white,
    labelled with its length, its unit and the sheet's scale.

    Parameters
    ----------
    ax : Axes
        The drawing.
    x, y : float
        Its left end, display units.
    length : float
        Display units.
    unit : str
        The display unit.
    scale : int
        N of 1:N.

    Returns
    -------
    matplotlib.patches.Rectangle
        The whole bar (``gid`` ``"scale-bar"``): its width is ``length``.
    """
    height = length / 12
    bar = Rectangle((x, y), length, height, facecolor="white", edgecolor="k", linewidth=0.8, gid="scale-bar",
                    zorder=6)
    ax.add_patch(bar)
    ax.add_patch(Rectangle((x, y), length / 2, height, facecolor="k", edgecolor="k", linewidth=0.8, zorder=6))
    ax.text(x, y + 1.6 * height, "0", fontsize=7, ha="center", va="bottom", zorder=6)
    ax.text(x + length, y + 1.6 * height, f"{length:g} {unit}", fontsize=7, ha="center", va="bottom", zorder=6)
    ax.text(x + length / 2, y - 0.6 * height, f"scale 1:{scale} at 100 %", fontsize=7, ha="center", va="top",
            zorder=6)
    return bar


def dimension(ax: Axes, start: tuple[float, float], end: tuple[float, float], text: str, gid: str,
              colour: str = "k", offset: float = 0.0) -> Annotation:
    """A dimension line with arrows at both ends, from ``start`` to ``end`` (display units),
    its text at the middle, ``offset`` display units to the left of the line's direction.

    Parameters
    ----------
    ax : Axes
        The drawing.
    start, end : (float, float)
        The dimensioned points, display units.
    text : str
        The value with its unit.
    gid : str
        The annotation's id (its ``xy`` is ``end``, its ``xyann`` ``start``).
    colour : str
        Line and text colour.
    offset : float
        How far the text sits off the line, display units.

    Returns
    -------
    matplotlib.text.Annotation
    """
    arrow = ax.annotate("", xy=end, xytext=start, gid=gid, zorder=5,
                        arrowprops={"arrowstyle": "<|-|>", "color": colour, "linewidth": 0.8,
                                    "shrinkA": 0, "shrinkB": 0, "mutation_scale": 7})
    dx, dy = end[0] - start[0], end[1] - start[1]
    angle = math.degrees(math.atan2(dy, dx))
    if angle > 90 or angle < -90:
        angle -= 180 * math.copysign(1, angle)
    norm = math.hypot(dx, dy) or 1.0
    mid = ((start[0] + end[0]) / 2 - offset * dy / norm, (start[1] + end[1]) / 2 + offset * dx / norm)
    ax.text(*mid, text, fontsize=7, color=colour, rotation=angle, rotation_mode="anchor", ha="center",
            va="bottom", zorder=7, bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 0.5})
    return arrow


def direction_arrow(ax: Axes, base: tuple[float, float], angle_deg: float, length: float, label: str,
                    gid: str) -> Annotation:
    """An arrow from ``base`` pointing at ``angle_deg`` (anticlockwise from +x), labelled.

    Parameters
    ----------
    ax : Axes
        The drawing.
    base : (float, float)
        Its tail, display units.
    angle_deg : float
        Its direction, deg.
    length : float
        Display units.
    label : str
        Printed at its head.
    gid : str
        The annotation's id.

    Returns
    -------
    matplotlib.text.Annotation
    """
    a = math.radians(angle_deg)
    head = (base[0] + length * math.cos(a), base[1] + length * math.sin(a))
    arrow = ax.annotate("", xy=head, xytext=base, gid=gid, zorder=6,
                        arrowprops={"arrowstyle": "-|>", "color": "k", "linewidth": 1.2, "mutation_scale": 10})
    ax.text(head[0] + 0.5 * length * math.cos(a), head[1] + 0.5 * length * math.sin(a), label, fontsize=7,
            ha="center", va="center", fontweight="bold", zorder=6)
    return arrow
