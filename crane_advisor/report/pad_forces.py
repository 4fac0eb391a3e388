"""Outrigger pad forces over a full turn for people: each pad's largest force in t and kN
(kip and lb in imperial), the slew angle where it occurs, its mat's ground pressure with the
mat's own weight, and the figure of every pad's force against the slew angle
(:mod:`crane_advisor.statics.pads_around`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from crane_advisor.core.display import fmt_angle, fmt_pressure
from crane_advisor.core.formatting import Units, fmt_number
from crane_advisor.core.units import LB, LBF

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.statics.pads_around import PadsAround

__all__ = ["PAD_COLOURS", "force_text", "pad_rows", "pad_forces_figure", "force_axes"]

#: One colour per pad (not outcomes: no red, which is ``tipped``'s alone).
PAD_COLOURS = ("#1b9e77", "#7570b3", "#e6ab02", "#66a61e", "#a6761d", "#666666", "#1f78b4", "#b15928")


def force_axes(units: "UnitSystem", gravity: float) -> tuple[str, float, str, float]:
    """The two units a pad force is shown in and their factors per N: t and kN (SI), lb and
    kip (imperial); t and lb are the force as a weight, ``F / g``.

    Parameters
    ----------
    units : UnitSystem
        Display units.
    gravity : float
        m/s^2.

    Returns
    -------
    (str, float, str, float)
        Weight unit and its factor, force unit and its factor.

    Examples
    --------
    >>> from crane_advisor.core.formatting import UnitSystem
    >>> force_axes(UnitSystem("si"), 10.0)
    ('t', 0.0001, 'kN', 0.001)
    """
    if units.name == Units.IMPERIAL.value:
        return "lb", 1 / (gravity * LB), "kip", 1e-3 / LBF
    return "t", 1e-3 / gravity, "kN", 1e-3


def force_text(newtons: float, units: "UnitSystem", gravity: float) -> str:
    """A pad force as a weight and as a force, 3 significant digits: ``17.7 t = 173 kN`` or
    ``38,968 lb = 39.0 kip``.

    Parameters
    ----------
    newtons : float
        N.
    units : UnitSystem
        Display units.
    gravity : float
        m/s^2 (t and lb are ``F / g``).

    Returns
    -------
    str

    Examples
    --------
    >>> from crane_advisor.core.formatting import UnitSystem
    >>> force_text(173_340.0, UnitSystem("si"), 9.81), force_text(173_340.0, UnitSystem("imperial"), 9.80665)
    ('17.7 t = 173 kN', '38,968 lb = 39.0 kip')
    """
    weight, w_factor, force, f_factor = force_axes(units, gravity)
    return f"{fmt_number(newtons * w_factor, weight)} = {fmt_number(newtons * f_factor, force)}"


def pad_rows(around: "PadsAround", units: "UnitSystem") -> list[list[str]]:
    """One row per pad: name, largest force, its slew angle, the ground pressure under the mat
    with the mat's weight, and the ground's verdict.

    Parameters
    ----------
    around : PadsAround
        The reactions over the turn.
    units : UnitSystem
        Display units.

    Returns
    -------
    list of list of str
        Without a header.
    """
    pressures, ok = around.pressures_pa, around.ok
    rows = []
    for i, name in enumerate(around.names):
        peak = float(around.max_n[i])
        if math.isnan(peak):  # the crane tips at every angle: no reaction holds it
            rows.append([name, "tips at rest", "-", "-", "-"])
            continue
        rows.append([name, force_text(peak, units, around.gravity), fmt_angle(float(around.max_at_deg[i]), 0),
                     "-" if pressures is None else fmt_pressure(float(pressures[i]), units),
                     "-" if ok is None else ("ok" if ok[i] else "TOO HIGH")])
    return rows


def pad_forces_figure(around: "PadsAround", units: "UnitSystem", sector_deg: tuple[float, float] | None = None,
                      width: float = 8.0, height: float = 4.2) -> "Figure":
    """Each pad's force against the slew angle over a full turn, in t (lb) on the left axis
    and kN (kip) on the right, its largest marked; the lift's slew sector shaded, and the
    force at which the mat's pressure reaches the ground's allowable dashed.

    Parameters
    ----------
    around : PadsAround
        The reactions over the turn.
    units : UnitSystem
        Display units.
    sector_deg : (float, float), optional
        The lift's slew sector, deg, shaded.
    width, height : float
        Inches.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from crane_advisor.report.plots import new_figure  # matplotlib: not for the table's rows

    weight, w_factor, force, f_factor = force_axes(units, around.gravity)
    fig = new_figure(width, height)
    ax = fig.add_subplot()
    for i, name in enumerate(around.names):
        colour = PAD_COLOURS[i % len(PAD_COLOURS)]
        ax.plot(around.angles_deg, around.forces_n[:, i] * w_factor, color=colour, label=f"pad {name}",
                gid=f"pad-{i + 1}")
        peak, at = float(around.max_n[i]), float(around.max_at_deg[i])
        if math.isnan(peak):
            continue
        ax.plot([at], [peak * w_factor], "o", color=colour, markersize=5, gid=f"pad-{i + 1}-max")
        ax.annotate(f"{force_text(peak, units, around.gravity)} at {at:.0f} deg", (at, peak * w_factor),
                    textcoords="offset points", xytext=(-4 if at > 270 else 4, 4 + 9 * (i % 2)), fontsize=7,
                    color=colour, ha="right" if at > 270 else "left")
    if sector_deg is not None:
        low, high = sorted(sector_deg)
        for shift in (-360.0, 0.0, 360.0):  # a sector crossing 0 deg shows on both ends
            if high + shift > 0 and low + shift < 360:
                ax.axvspan(max(low + shift, 0.0), min(high + shift, 360.0), color="#e8eef4", zorder=0,
                           label="the lift's slew sector" if shift == 0.0 else None)
    limit = around.allowable_reaction_n
    if limit is not None:
        ax.axhline(limit * w_factor, color="k", linestyle="--", linewidth=1,
                   label=f"ground limit with the mat: {force_text(limit, units, around.gravity)}")
    ax.set_xlim(0, 360)
    ax.set_xticks(np.arange(0, 361, 45))
    held = around.forces_n[~np.isnan(around.forces_n)]
    top = max(float(held.max()) if held.size else 0.0, limit or 0.0, 1.0 / w_factor) * w_factor
    ax.set_ylim(0, 1.18 * top)
    ax.set_xlabel("slew angle (deg; 0 = boom over the front, anticlockwise seen from above)")
    ax.set_ylabel(f"pad force ({weight})")
    ratio = f_factor / w_factor

    def to_force(v: Any) -> Any:
        return np.asarray(v, dtype=float) * ratio

    def to_weight(v: Any) -> Any:
        return np.asarray(v, dtype=float) / ratio

    right = ax.secondary_yaxis("right", functions=(to_force, to_weight))
    right.set_ylabel(f"pad force ({force})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right", ncol=2)
    ax.set_title("Outrigger pad forces at rest over a full turn", fontsize=10)
    return fig
