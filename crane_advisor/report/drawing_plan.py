"""The lift's plan view, drawn to scale (:mod:`crane_advisor.report.drawing_sheet`): the carrier's
footprint, outrigger beams, pads and mats, the tail swing and the exclusion zone, the boom-tip
circle, the slew sector from pick to set with the boom at both, the obstacles with their
labels, the outrigger spreads and the radius dimensioned, the front (and north) arrow and a
scale bar; and the outrigger layout, the crane's footprint alone at a larger scale.
Coordinates are the crane's (x forward, y left) in the display unit.
"""

from __future__ import annotations

import math
import textwrap
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon, Rectangle, Wedge

from crane_advisor.core.formatting import fmt_length, fmt_mass
from crane_advisor.report.drawing_sheet import (
    choose_scale,
    dimension,
    direction_arrow,
    nice_length,
    scale_bar,
    scaled_axes,
)
from crane_advisor.report.lift_scene import Box, Line

if TYPE_CHECKING:
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.report.lift_scene import Scene

__all__ = ["plan_figure", "layout_figure", "approach_zone", "plan_extent"]

#: Colours of the drawings (none of them an outcome's red): crane, exclusion zone, obstacles,
#: power-line approach zone, slew sector.
CRANE, EXCLUSION, OBSTACLE, APPROACH, SECTOR = "#4d4d4d", "#f4a261", "#8d99ae", "#e9c46a", "#dbe7f1"

#: Room under a plan's axes for its legend, inches.
LEGEND_IN = 0.75


def approach_zone(start: tuple[float, float], end: tuple[float, float], distance: float, n: int = 25) -> np.ndarray:
    """The plan outline of the points within ``distance`` of the segment ``start``-``end``: a
    rectangle with half-round ends (a stadium), anticlockwise.

    Parameters
    ----------
    start, end : (float, float)
        The segment's ends.
    distance : float
        The approach distance (same unit).
    n : int
        Points per half-round end (odd: one at each end of the segment's own line).

    Returns
    -------
    ndarray, shape (2 n, 2)

    Examples
    --------
    >>> zone = approach_zone((0.0, 0.0), (10.0, 0.0), 2.0)
    >>> [round(float(v), 9) for v in (zone[:, 0].min(), zone[:, 0].max(), abs(zone[:, 1]).max())]
    [-2.0, 12.0, 2.0]
    """
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    heading = math.atan2(b[1] - a[1], b[0] - a[0])
    right = np.linspace(heading - math.pi / 2, heading + math.pi / 2, n)
    left = right + math.pi
    cap_b = b + distance * np.column_stack([np.cos(right), np.sin(right)])
    cap_a = a + distance * np.column_stack([np.cos(left), np.sin(left)])
    return np.vstack([cap_b, cap_a])


def plan_extent(scene: "Scene") -> tuple[float, float, float, float]:
    """(x min, x max, y min, y max) of everything the plan draws, m.

    Parameters
    ----------
    scene : Scene
        The lift's scene.

    Returns
    -------
    (float, float, float, float)
    """
    reach = max(scene.pick.radius_m, scene.set.radius_m) + scene.load_size_m / 2
    reach = max(reach, scene.exclusion_radius_m)
    xs, ys = [-reach, reach], [-reach, reach]
    for x, y in scene.pads_m:
        half = 0.0 if scene.mat is None else max(scene.mat.width_m, scene.mat.length_m) / 2
        xs += [x - half, x + half]
        ys += [y - half, y + half]
    for obstacle in scene.obstacles:
        if isinstance(obstacle, Box):
            xs += [obstacle.x0, obstacle.x1]
            ys += [obstacle.y0, obstacle.y1]
        else:
            for px, py, _ in (obstacle.start, obstacle.end):
                xs += [px - obstacle.approach_m, px + obstacle.approach_m]
                ys += [py - obstacle.approach_m, py + obstacle.approach_m]
    return min(xs), max(xs), min(ys), max(ys)


def _draw_crane(ax: Axes, scene: "Scene", k: float, u: "UnitSystem") -> None:
    """Carrier, outrigger beams, mats, pads, slew centre and the outrigger spread dimensions."""
    outline = np.asarray(scene.carrier_outline_m) * k
    ax.add_patch(Polygon(outline, closed=True, facecolor="#d9d9d9", edgecolor=CRANE, linewidth=1, gid="carrier",
                         zorder=2))
    half_lo, half_hi = outline[:, 1].min(), outline[:, 1].max()
    pads = np.asarray(scene.pads_m) * k
    for i, (x, y) in enumerate(pads, 1):
        ax.plot([x, x], [min(max(y, half_lo), half_hi), y], color=CRANE, linewidth=2.5, gid=f"beam-{i}", zorder=2)
        if scene.mat is not None:
            w, length = scene.mat.width_m * k, scene.mat.length_m * k
            label = (f"mats {fmt_length(scene.mat.width_m, u)} (x) x {fmt_length(scene.mat.length_m, u)} (y),"
                     f" {fmt_mass(scene.mat.own_mass_kg, u)} each") if i == 1 else None
            ax.add_patch(Rectangle((x - w / 2, y - length / 2), w, length, facecolor="#c8a26b", edgecolor="k",
                                   linewidth=0.6, gid=f"mat-{i}", zorder=3, label=label))
        ax.plot([x], [y], "s", color="k", markersize=4, gid=f"pad-{i}", zorder=4)
        sx, sy = (1 if x >= 0 else -1), (1 if y >= 0 else -1)
        ax.annotate(str(i), (x, y), textcoords="offset points", xytext=(4 * sx, 4 * sy), fontsize=6,
                    ha="left" if sx > 0 else "right", va="bottom" if sy > 0 else "top", zorder=4)
    ax.plot([0], [0], "+", color="k", markersize=9, gid="slew-centre", zorder=5)
    low, high = pads.min(axis=0), pads.max(axis=0)
    mat_half = 0.0 if scene.mat is None else max(scene.mat.width_m, scene.mat.length_m) / 2 * k
    gap = mat_half + 0.15 * (high[1] - low[1])
    dimension(ax, (low[0], low[1] - gap), (high[0], low[1] - gap),
              fmt_length((high[0] - low[0]) / k, u), "dim-spread-x", offset=0.02 * gap)
    dimension(ax, (high[0] + gap, low[1]), (high[0] + gap, high[1]),
              fmt_length((high[1] - low[1]) / k, u), "dim-spread-y", offset=0.02 * gap)


def plan_figure(scene: "Scene", units: "UnitSystem", max_size_in: tuple[float, float] = (6.6, 7.8)) -> Figure:
    """The plan view of ``scene`` (module docstring), at the largest standard scale that fits.

    Parameters
    ----------
    scene : Scene
        The lift's scene.
    units : UnitSystem
        Display units.
    max_size_in : (float, float)
        Room for the drawing, inches.

    Returns
    -------
    matplotlib.figure.Figure
        Its axes carry ``scale`` (N of 1:N) as the attribute ``drawing_scale``.
    """
    u = units
    k = u.length(1.0)
    x0, x1, y0, y1 = plan_extent(scene)
    pad_x, pad_y = 0.12 * (x1 - x0), 0.12 * (y1 - y0)
    x0, x1, y0, y1 = x0 - pad_x, x1 + pad_x, y0 - 1.8 * pad_y, y1 + pad_y
    scale = choose_scale(x1 - x0, y1 - y0, *max_size_in)
    fig, ax = scaled_axes((x0 * k, x1 * k), (y0 * k, y1 * k), scale, 1.0 / k, LEGEND_IN)
    ax.drawing_scale = scale  # type: ignore[attr-defined]

    start, end = scene.sector_deg
    reach = max(scene.pick.radius_m, scene.set.radius_m) * k
    ax.add_patch(Wedge((0, 0), reach, min(start, end), max(start, end), facecolor=SECTOR, edgecolor="none",
                       gid="slew-sector", zorder=0, label=f"slew sector {start:g} -> {end:g} deg"))
    _swing_circles(ax, scene, k, u)
    for radius in sorted({scene.pick.radius_m, scene.set.radius_m}):
        ax.add_patch(Circle((0, 0), radius * k, fill=False, edgecolor="#2166ac", linestyle="-.", linewidth=0.8,
                            gid=f"boom-tip-circle-{radius:g}", zorder=1,
                            label=f"boom-tip circle R {fmt_length(radius, u)}"))
    _draw_crane(ax, scene, k, u)
    for name, position, style in (("pick", scene.pick, "-"), ("set", scene.set, "--")):
        a = math.radians(position.slew_deg)
        foot = scene.boom_foot_m[0] * k
        tip = position.radius_m * k
        ax.plot([foot * math.cos(a), tip * math.cos(a)], [foot * math.sin(a), tip * math.sin(a)], color=CRANE,
                linewidth=3 if name == "pick" else 1.5, linestyle=style, gid=f"boom-{name}", zorder=4)
        px, py = position.xy
        ax.plot([px * k], [py * k], "o", color="#2166ac", markersize=6, gid=name, zorder=6)
        sa = math.sin(a)
        ax.annotate(f"{name.upper()}\nR {fmt_length(position.radius_m, u)}, {position.slew_deg:g} deg\n"
                    f"hook {fmt_length(position.hook_height_m, u)} up", (px * k, py * k), textcoords="offset points",
                    xytext=(0, 8 if sa >= -0.3 else -8), fontsize=7, zorder=7, ha="center",
                    va="bottom" if sa >= -0.3 else "top",
                    bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 0.5})
    middle = math.radians((start + end) / 2 if abs(end - start) >= 30 else start + 30)
    dimension(ax, (0.0, 0.0), (reach * math.cos(middle), reach * math.sin(middle)),
              f"R {fmt_length(scene.pick.radius_m, u)}", "dim-radius", colour="#2166ac", offset=0.01 * reach)
    for obstacle in scene.obstacles:
        if isinstance(obstacle, Box):
            corners = np.asarray(obstacle.corners) * k
            ax.add_patch(Polygon(corners, closed=True, facecolor=OBSTACLE, alpha=0.6, edgecolor="k", linewidth=0.8,
                                 gid=f"obstacle-{obstacle.name}", zorder=3))
            centre = corners.mean(axis=0)
            above = centre[1] >= 0  # labelled on its side away from the crane, off the boom's path
            ax.text(centre[0], corners[:, 1].max() if above else corners[:, 1].min(),
                    f"{obstacle.name}\n{obstacle.kind}, top {fmt_length(obstacle.top_m, u)}", fontsize=7,
                    ha="center", va="bottom" if above else "top", zorder=7)
        elif isinstance(obstacle, Line):
            s, e = (obstacle.start[0] * k, obstacle.start[1] * k), (obstacle.end[0] * k, obstacle.end[1] * k)
            ax.add_patch(Polygon(approach_zone(s, e, obstacle.approach_m * k), closed=True, facecolor=APPROACH,
                                 alpha=0.5, edgecolor="none", gid=f"approach-{obstacle.name}", zorder=2,
                                 label=f"{obstacle.name}: approach zone {fmt_length(obstacle.approach_m, u)}"))
            ax.plot([s[0], e[0]], [s[1], e[1]], color="k", linewidth=1.2, gid=f"obstacle-{obstacle.name}", zorder=3)
            ax.text((s[0] + e[0]) / 2, (s[1] + e[1]) / 2, f"{obstacle.name}\n{obstacle.kind},"
                    f" {fmt_length(obstacle.start[2], u)} up, keep {fmt_length(obstacle.approach_m, u)} away",
                    fontsize=7, ha="center", va="bottom", zorder=7)
    _finish(fig, ax, scene, u, (x0 * k, x1 * k, y0 * k, y1 * k), scale, f"Plan, slew {start:g} -> {end:g} deg")
    return fig


def layout_figure(scene: "Scene", units: "UnitSystem", max_size_in: tuple[float, float] = (6.6, 3.4)) -> Figure:
    """The outrigger layout of ``scene`` at a larger scale than the plan: carrier, outrigger
    beams, pads and mats to scale, the spreads, the tail swing and the exclusion zone.

    Parameters
    ----------
    scene : Scene
        The lift's scene.
    units : UnitSystem
        Display units.
    max_size_in : (float, float)
        Room for the drawing, inches.

    Returns
    -------
    matplotlib.figure.Figure
        Its axes carry ``scale`` (N of 1:N) as the attribute ``drawing_scale``.
    """
    u = units
    k = u.length(1.0)
    half = 0.0 if scene.mat is None else max(scene.mat.width_m, scene.mat.length_m) / 2
    pads = np.asarray(scene.pads_m)
    reach = max(scene.exclusion_radius_m, float(np.abs(pads).max()) + half)
    x0, x1 = min(-reach, float(pads[:, 0].min()) - half), max(reach, float(pads[:, 0].max()) + half)
    y0, y1 = min(-reach, float(pads[:, 1].min()) - half), max(reach, float(pads[:, 1].max()) + half)
    pad_x, pad_y = 0.35 * (x1 - x0), 0.15 * (y1 - y0)
    x0, x1, y0, y1 = x0 - pad_x, x1 + pad_x, y0 - 1.6 * pad_y, y1 + pad_y
    scale = choose_scale(x1 - x0, y1 - y0, *max_size_in)
    fig, ax = scaled_axes((x0 * k, x1 * k), (y0 * k, y1 * k), scale, 1.0 / k, LEGEND_IN)
    ax.drawing_scale = scale  # type: ignore[attr-defined]
    _swing_circles(ax, scene, k, u)
    _draw_crane(ax, scene, k, u)
    _finish(fig, ax, scene, u, (x0 * k, x1 * k, y0 * k, y1 * k), scale, "Outrigger layout")
    return fig


def _swing_circles(ax: Axes, scene: "Scene", k: float, u: "UnitSystem") -> None:
    """The exclusion zone and the tail-swing circle, labelled for the legend."""
    ax.add_patch(Circle((0, 0), scene.exclusion_radius_m * k, facecolor=EXCLUSION, alpha=0.35, edgecolor=EXCLUSION,
                        hatch="//", gid="exclusion-zone", zorder=1,
                        label=f"exclusion zone R {fmt_length(scene.exclusion_radius_m, u)} (tail swing +"
                              f" {fmt_length(scene.exclusion_margin_m, u)}): keep clear"))
    ax.add_patch(Circle((0, 0), scene.tail_radius_m * k, fill=False, edgecolor=CRANE, linestyle="--", linewidth=0.8,
                        gid="tail-swing", zorder=1, label=f"tail swing R {fmt_length(scene.tail_radius_m, u)}"))


def _finish(fig: Figure, ax: Axes, scene: "Scene", u: "UnitSystem", box: tuple[float, float, float, float],
            scale: int, title: str) -> None:
    """Legend under the axes, scale bar, front (and north) arrow, axis labels and title."""
    x0, x1, y0, y1 = box
    wide = fig.get_size_inches()[0] > 5.5
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=2 if wide else 1, fontsize=6, frameon=False)
    span = x1 - x0
    scale_bar(ax, x0 + 0.04 * span, y0 + 0.06 * (y1 - y0), nice_length(span), u.length_unit, scale)
    arrow = 0.06 * span
    direction_arrow(ax, (x1 - 0.2 * span, y1 - 0.06 * (y1 - y0)), 0.0, arrow, "FRONT", "front-arrow")
    if scene.north_deg is not None:
        direction_arrow(ax, (x1 - 0.08 * span, y1 - 0.16 * (y1 - y0)), scene.north_deg, arrow, "N", "north-arrow")
    ax.set_xlabel(f"x ({u.length_unit}), forward", fontsize=7)
    ax.set_ylabel(f"y ({u.length_unit}), left", fontsize=7)
    ax.set_title(f"{title}\n{chr(10).join(textwrap.wrap(scene.title, 80))}", fontsize=8)
