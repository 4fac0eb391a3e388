"""Figures (matplotlib, object API, no global pyplot state), shared by CLI and report.

Each ``*new_figure`` function returns a :class:`matplotlib.figure.Figure`;
:func:`save_figure` writes it atomically as PNG, PDF or SVG by the file suffix.
Figure numbers refer to the seed paper (Kaur et al.): Fig. 3a failure map, Fig. 4
dynamic limits, Fig. 7 shaped vs unshaped, Fig. 9 the automated 90 deg comparison.

One colour per slew outcome in every figure and the advisory PDF's tables
(:mod:`crane_advisor.report.outcome_style`: red is ``tipped``'s alone), grey = not
simulated. The unshaped and shaped series are purple and blue (:data:`COLORS`), and the
sensitivity figure's shading pale blue and grey, colours that never mean an outcome.
"""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib import rc_context
from matplotlib.artist import Artist
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from crane_advisor.core.errors import InputError
from crane_advisor.core.files import write_atomic
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.side_load import AdviceLimit
from crane_advisor.report import outcome_style

if TYPE_CHECKING:
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.envelope import EnvelopeRow, FailurePoint

__all__ = [
    "COLORS", "BAND_FILL", "WORSE_FILL", "map_points", "outcome_handles", "save_figure", "figure_bytes",
    "sensitivity_figure", "slew_comparison_figure",
]


FORMATS = ("png", "pdf", "svg")


#: Series colours (not outcomes): unshaped purple, shaped blue.
COLORS = {"unshaped": "#7b3294", "shaped": "#2166ac"}


#: The sensitivity figure's shading (not outcomes): the shaper's band, and where it leaves
#: more swing than no shaper.
BAND_FILL, WORSE_FILL = "#dbe7f1", "#e0e0e0"


def map_points(row: "EnvelopeRow", drive_max_deg_s: float) -> list[tuple[str, "FailurePoint"]]:
    """The row's failure-map points up to the drive max, slowest first.

    Parameters
    ----------
    row : EnvelopeRow
        One chart cell of the envelope.
    drive_max_deg_s : float
        The drive's max slew speed, deg/s.

    Returns
    -------
    list of (str, FailurePoint)
    """
    if row.failure_map is None:
        return []
    points = sorted(row.failure_map.items(), key=lambda item: float(item[0]))
    return [(k, v) for k, v in points if v.speed_deg_s <= drive_max_deg_s * (1 + 1e-9)]


def outcome_handles(outcomes: list[Outcome | AdviceLimit], not_simulated: bool = False) -> list[Artist]:
    """Legend patches for ``outcomes`` in the legend's order, each in its colour and labelled
    with its words (:mod:`crane_advisor.report.outcome_style`; 'TIPPED' is the only tip-over),
    and one for the cells not simulated.

    Parameters
    ----------
    outcomes : list of Outcome
        The outcomes shown.
    not_simulated : bool
        Add the not-simulated grey.

    Returns
    -------
    list of matplotlib.patches.Patch
    """
    handles: list[Artist] = [Patch(facecolor=outcome_style.colour(o), edgecolor="k", linewidth=0.5,
                                   label=outcome_style.style(o).label)
                                for o in outcome_style.order(outcomes)]
    if not_simulated:
        handles.append(Patch(facecolor=outcome_style.NOT_SIMULATED_COLOUR, edgecolor="k", linewidth=0.5,
                             label="grey = not simulated"))
    return handles


def new_figure(width: float, height: float) -> Figure:
    """An empty matplotlib figure of ``width`` x ``height`` in, constrained layout, on the Agg canvas (no pyplot).

    Parameters
    ----------
    width, height : float
        Inches.

    Returns
    -------
    Figure
    """
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def figure_bytes(fig: Figure, fmt: str) -> bytes:
    """The figure ``fig`` rendered as ``fmt`` ('png' at 150 dpi, or vector 'pdf' / 'svg'),
    reproducibly (no creation date; fixed SVG ids).

    Parameters
    ----------
    fig : Figure
        The figure.
    fmt : str
        'png', 'pdf' or 'svg'.

    Returns
    -------
    bytes
    """
    buffer = io.BytesIO()
    metadata = {"pdf": {"CreationDate": None, "Producer": "crane-advisor"}, "svg": {"Date": None}}.get(fmt)
    with rc_context({"svg.hashsalt": "crane-advisor"}):  # an SVG's clip-path ids: fixed, not random
        fig.savefig(buffer, format=fmt, dpi=150, metadata=metadata)
    return buffer.getvalue()


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` atomically to ``path``; the format follows its suffix (.png, .pdf, .svg).

    Parameters
    ----------
    fig : Figure
        The figure.
    path : str or Path
        The file to write.

    Returns
    -------
    Path
    """
    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise InputError(f"plot file: must end in .png, .pdf or .svg, got {path.name!r}")
    return write_atomic(path, figure_bytes(fig, fmt))


def sensitivity_figure(entries: list, omega_n: float, level: float, gravity: float,
                       units: "UnitSystem | None" = None, height: float = 5.0) -> Figure:
    """Residual vibration V (%) against omega / omega_n, with the pendulum length
    l = g / omega^2 on the top axis (a short rope is a high frequency). With one shaper
    its band is shaded pale blue and the frequencies where it leaves more swing than no
    shaper at all (V > 100 %) hatched grey (no outcome's colour: nothing here tips).

    Parameters
    ----------
    entries : list of (Shaper, (float, float) or None)
        Each shaper and its insensitivity band as omega / omega_n ratios (shaded when
        there is one shaper).
    omega_n : float
        Design frequency, rad/s.
    level : float
        The band's residual level, fraction (drawn as a line).
    gravity : float
        m/s^2, for the pendulum-length axis.
    units : UnitSystem, optional
        Display units of the pendulum-length axis (default SI).
    height : float, optional
        Figure height, inches (the width is 8).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from crane_advisor.core.formatting import UnitSystem

    u = units or UnitSystem("si")
    fig = new_figure(8, height)
    ax = fig.add_subplot()
    ratios = np.linspace(0.2, 2.5, 2000)
    top_v = 100.0
    for shaper, band in entries:
        curve = 100 * shaper.residual(ratios * omega_n)
        top_v = max(top_v, float(curve.max()))
        single = len(entries) == 1
        ax.plot(ratios, curve, label=f"{shaper.name}: residual swing", color="k" if single else None)
        if band is not None and single:
            ax.axvspan(band[0], band[1], color=BAND_FILL, zorder=0,
                       label=f"shaded = V <= {100 * level:g} %: {band[0]:.3f} - {band[1]:.3f} x omega_n")
        if single and bool((curve > 100).any()):
            ax.fill_between(ratios, 0, 1, where=curve > 100, transform=ax.get_xaxis_transform(), zorder=0,
                            facecolor=WORSE_FILL, hatch="//", edgecolor="#9e9e9e", linewidth=0,
                            label="hatched = V > 100 %: the shaper makes the swing WORSE")
    ax.axhline(100 * level, color="k", linestyle="--", linewidth=1, label=f"level {100 * level:g} %")
    ax.axhline(100, color="k", linestyle=":", linewidth=1, label="100 % = as without a shaper")
    ax.axvline(1.0, color="grey", linewidth=0.8)
    ax.set_xlim(ratios[0], ratios[-1])
    ax.set_ylim(0, 1.05 * min(top_v, 400.0))
    ax.set_xlabel(f"omega / omega_n  (omega_n = {omega_n:.4g} rad/s = {omega_n / (2 * math.pi):.4g} Hz)")
    ax.set_ylabel("residual vibration V (% of unshaped)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)

    def to_length(r: Any) -> Any:
        return gravity / (np.maximum(np.asarray(r, dtype=float), 1e-6) * omega_n) ** 2

    def to_ratio(length: Any) -> Any:
        return np.sqrt(gravity / np.maximum(np.asarray(length, dtype=float), 1e-12)) / omega_n

    top = ax.secondary_xaxis("top", functions=(to_length, to_ratio))
    marks = to_length(np.array([0.3, 0.5, 0.7, 0.85, 1.0, 1.2, 1.5, 2.0, 2.5]))
    top.set_xticks(marks, [f"{u.length(m):.3g}" for m in marks])
    top.set_xlabel(f"pendulum length l = g / omega^2 ({u.length_unit}): rope + rigging")
    return fig


def slew_comparison_figure(results: list, title: str = "") -> Figure:
    """The seed's Fig. 9: slew rate, swing and stability margin against time.

    Parameters
    ----------
    results : list of SlewResult
        Slews with traces, e.g. unshaped and shaped, overlaid.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = new_figure(8, 7.5)
    rate_ax, swing_ax, margin_ax = fig.subplots(3, 1, sharex=True)
    for result in results:
        tr = result.trace
        kind = result.case["command"]
        color = COLORS.get(kind)
        label = f"{kind} {result.case['speed_deg_s']:.1f} deg/s"
        outcome = result.outcome
        if outcome is Outcome.TIPPED:
            label += f" - TIPPED at {result.tip_time_s:.2f} s"
        elif outcome.failure:
            label += f" - {outcome.words}"
        rate_ax.plot(tr.time, np.degrees(tr.slew_rate), color=color, label=label)
        swing_ax.plot(tr.time, np.degrees(tr.swing), color=color, label=f"{kind}: total")
        swing_ax.plot(tr.time, np.degrees(tr.swing_radial), color=color, linestyle=":", linewidth=1,
                      label=f"{kind}: radial")
        margin_ax.plot(tr.time, tr.stability_margin, color=color, label=kind)
        if result.tipped:
            for ax in (rate_ax, swing_ax, margin_ax):
                ax.axvline(result.tip_time_s, color=outcome_style.colour(Outcome.TIPPED), linestyle="--",
                           linewidth=1.2)
    rate_ax.set_ylabel("slew rate (deg/s)")
    swing_ax.set_ylabel("swing angle (deg)")
    margin_ax.set_ylabel("stability margin\n(CoP / static)")
    margin_ax.axhline(0, color="k", linewidth=0.8)
    margin_ax.set_xlabel("time (s)")
    for ax in (rate_ax, swing_ax, margin_ax):
        ax.grid(True, alpha=0.3)
    rate_ax.legend(fontsize=8, loc="upper right")
    swing_ax.legend(fontsize=7, loc="upper right", ncol=2)
    if title:
        rate_ax.set_title(title, fontsize=10)
    return fig
