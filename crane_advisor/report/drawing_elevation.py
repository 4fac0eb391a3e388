"""The lift's elevation, drawn to scale (:mod:`crane_advisor.report.drawing_sheet`): a section in
the boom's plane at the pick, distance from the slew axis across and height up: the carrier
and superstructure, the boom from its foot pin to the tip, the rope, the hook block and the
load, the obstacles' profiles, and dimensions: radius, hook and tip heights, boom length and
angle, and the clearances of the boom and the load to each obstacle the slew passes over.

An obstacle is drawn by its nearest and farthest distance from the slew axis up to its top
(its profile as the slew sweeps past it: the closest the boom can come to it anywhere in the
sector); a line by its nearest point to the slew axis in plan, with its approach distance
round it. A clearance is the shortest distance in that section: boom (the segment from the
foot pin to the tip) to the profile (0 where they meet), and the load's underside to the top
of an obstacle it passes over.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Arc, Circle, Rectangle

from crane_advisor.core.formatting import fmt_length
from crane_advisor.report.drawing_plan import APPROACH, CRANE, OBSTACLE
from crane_advisor.report.drawing_sheet import choose_scale, dimension, nice_length, scale_bar, scaled_axes
from crane_advisor.report.lift_scene import Box, Line

if TYPE_CHECKING:
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.report.lift_scene import Scene

__all__ = ["Clearance", "radial_range", "swept_over", "nearest_on_segment", "segment_to_box", "clearances",
           "elevation_figure"]

#: Sampling of the slew sector and of the boom's plan line when testing what the slew passes
#: over, deg and m.
SWEEP_STEP_DEG, SWEEP_STEP_M = 1.0, 0.1


@dataclass(frozen=True)
class Clearance:
    """One clearance dimension of the elevation.

    Attributes
    ----------
    obstacle : str
        Its name.
    part : str
        ``"boom"`` or ``"load"``.
    distance_m : float
        m (0: the boom meets it; negative: the load's underside is below its top).
    start, end : (float, float)
        The dimensioned points (r, z), m: on the obstacle, on the part.
    approach_m : float
        The approach distance to keep, m (0 for a box).
    """

    obstacle: str
    part: str
    distance_m: float
    start: tuple[float, float]
    end: tuple[float, float]
    approach_m: float = 0.0


def radial_range(box: Box) -> tuple[float, float]:
    """Nearest and farthest distance (m) of a box's footprint from the slew axis.

    Parameters
    ----------
    box : Box
        The obstacle.

    Returns
    -------
    (float, float)

    Examples
    --------
    >>> radial_range(Box("b", 3.0, -1.0, 5.0, 4.0, 2.0))
    (3.0, 6.4031242374328485)
    """
    (xa, ya), (xb, yb) = box.corners[0], box.corners[2]
    near = math.hypot(min(max(0.0, xa), xb), min(max(0.0, ya), yb))
    far = max(math.hypot(x, y) for x, y in box.corners)
    return near, far


def swept_over(box: Box, sector_deg: tuple[float, float], r_from: float, r_to: float) -> bool:
    """Whether a radial line from ``r_from`` to ``r_to`` (m) crosses the box's footprint at some
    slew angle of the sector (sampled every :data:`SWEEP_STEP_DEG` and :data:`SWEEP_STEP_M`).

    Parameters
    ----------
    box : Box
        The obstacle.
    sector_deg : (float, float)
        The slew, deg.
    r_from, r_to : float
        The radial line's ends, m.

    Returns
    -------
    bool
    """
    (xa, ya), (xb, yb) = box.corners[0], box.corners[2]
    start, end = sector_deg
    n = max(2, int(math.ceil(abs(end - start) / SWEEP_STEP_DEG)) + 1)
    angles = np.radians(np.linspace(start, end, n))
    radii = np.linspace(r_from, r_to, max(2, int(math.ceil(abs(r_to - r_from) / SWEEP_STEP_M)) + 1))
    x = np.cos(angles)[:, None] * radii
    y = np.sin(angles)[:, None] * radii
    return bool(np.any((x >= xa) & (x <= xb) & (y >= ya) & (y <= yb)))


def nearest_on_segment(point: tuple[float, float], a: tuple[float, float],
                       b: tuple[float, float]) -> tuple[float, tuple[float, float]]:
    """The distance from ``point`` to the segment ``a``-``b`` and the segment's nearest point.

    Parameters
    ----------
    point, a, b : (float, float)
        Points, m.

    Returns
    -------
    (float, (float, float))

    Examples
    --------
    >>> nearest_on_segment((1.0, 1.0), (0.0, 0.0), (2.0, 0.0))
    (1.0, (1.0, 0.0))
    """
    p, s, e = (np.asarray(v, dtype=float) for v in (point, a, b))
    d = e - s
    t = min(1.0, max(0.0, float((p - s) @ d / (d @ d)))) if d @ d > 0 else 0.0
    q = s + t * d
    return float(np.hypot(*(p - q))), (float(q[0]), float(q[1]))


def segment_to_box(a: tuple[float, float], b: tuple[float, float], low: tuple[float, float],
                   high: tuple[float, float]) -> tuple[float, tuple[float, float], tuple[float, float]]:
    """The shortest distance between the segment ``a``-``b`` and the rectangle ``low``-``high``
    (corners), with the nearest points on the rectangle and on the segment; 0 where they meet.

    Apart, the shortest distance between a segment and a convex polygon is from one's vertex to
    the other: the segment's ends to the rectangle (clamped) or its corners to the segment.

    Parameters
    ----------
    a, b : (float, float)
        The segment, m.
    low, high : (float, float)
        The rectangle's lower-left and upper-right corners, m.

    Returns
    -------
    (float, (float, float), (float, float))

    Examples
    --------
    >>> segment_to_box((0.0, 3.0), (4.0, 3.0), (1.0, 0.0), (2.0, 1.0))[0]
    2.0
    >>> segment_to_box((0.0, 0.0), (4.0, 4.0), (1.0, 0.0), (2.0, 3.0))[0]
    0.0
    """
    (x0, y0), (x1, y1) = low, high
    t_lo, t_hi = 0.0, 1.0  # Liang-Barsky: the part of the segment inside the rectangle
    dx, dy = b[0] - a[0], b[1] - a[1]
    for p, q in ((-dx, a[0] - x0), (dx, x1 - a[0]), (-dy, a[1] - y0), (dy, y1 - a[1])):
        if p == 0:
            if q < 0:
                t_lo, t_hi = 1.0, 0.0
        elif p < 0:
            t_lo = max(t_lo, q / p)
        else:
            t_hi = min(t_hi, q / p)
    if t_lo <= t_hi:
        hit = (a[0] + t_lo * dx, a[1] + t_lo * dy)
        return 0.0, hit, hit
    candidates = []
    for end in (a, b):
        clamped = (min(max(end[0], x0), x1), min(max(end[1], y0), y1))
        candidates.append((math.hypot(end[0] - clamped[0], end[1] - clamped[1]), clamped, end))
    for corner in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        distance, on = nearest_on_segment(corner, a, b)
        candidates.append((distance, corner, on))
    return min(candidates, key=lambda c: c[0])


def _line_section(line: Line) -> tuple[float, float]:
    """(r, z) of a line's point nearest the slew axis in plan, m."""
    (x0, y0, z0), (x1, y1, z1) = line.start, line.end
    _, (qx, qy) = nearest_on_segment((0.0, 0.0), (x0, y0), (x1, y1))
    span = math.hypot(x1 - x0, y1 - y0)
    t = 0.0 if span == 0 else math.hypot(qx - x0, qy - y0) / span
    return math.hypot(qx, qy), z0 + t * (z1 - z0)


def clearances(scene: "Scene") -> list[Clearance]:
    """The clearances the elevation dimensions (module docstring), in the scene's obstacle order.

    Parameters
    ----------
    scene : Scene
        The lift's scene.

    Returns
    -------
    list of Clearance
    """
    foot = scene.boom_foot_m
    tip = (scene.pick.radius_m, scene.tip_height_m)
    half = scene.load_size_m / 2
    load_bottom = scene.pick.hook_height_m - scene.rigging_m - half
    out = []
    for obstacle in scene.obstacles:
        if isinstance(obstacle, Box):
            near, far = radial_range(obstacle)
            if swept_over(obstacle, scene.sector_deg, max(foot[0], 0.0), tip[0]):
                distance, on_box, on_boom = segment_to_box(foot, tip, (near, 0.0), (far, obstacle.top_m))
                out.append(Clearance(obstacle.name, "boom", distance, on_box, on_boom))
            if near <= tip[0] + half and far >= tip[0] - half and swept_over(obstacle, scene.sector_deg,
                                                                             tip[0] - half, tip[0] + half):
                out.append(Clearance(obstacle.name, "load", load_bottom - obstacle.top_m,
                                     (tip[0], obstacle.top_m), (tip[0], load_bottom)))
        elif isinstance(obstacle, Line):
            point = _line_section(obstacle)
            distance, on_boom = nearest_on_segment(point, foot, tip)
            out.append(Clearance(obstacle.name, "boom", distance, point, on_boom, obstacle.approach_m))
    return out


def elevation_figure(scene: "Scene", units: "UnitSystem", max_size_in: tuple[float, float] = (6.6, 7.8)) -> Figure:
    """The elevation of ``scene`` (module docstring), at the largest standard scale that fits.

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
    radius, tip_z = scene.pick.radius_m, scene.tip_height_m
    half = scene.load_size_m / 2
    size = max(tip_z, radius)  # the drawing's own length scale (scale models too)
    r_lo = -scene.tail_radius_m - 0.03 * size
    r_hi = radius + half
    z_hi = tip_z
    for obstacle in scene.obstacles:
        if isinstance(obstacle, Box):
            near, far = radial_range(obstacle)
            r_hi, z_hi = max(r_hi, far), max(z_hi, obstacle.top_m)
        else:
            r, z = _line_section(obstacle)
            r_hi, z_hi = max(r_hi, r + obstacle.approach_m), max(z_hi, z + obstacle.approach_m)
    r_lo = min(r_lo, min(p[0] for p in scene.carrier_outline_m)) - 0.1 * (r_hi - r_lo)  # room for the tip height
    width, height = r_hi - r_lo, z_hi
    x0, x1 = r_lo - 0.06 * width, r_hi + 0.16 * width
    y0, y1 = -0.16 * height, z_hi + 0.1 * height
    scale = choose_scale(x1 - x0, y1 - y0, *max_size_in)
    fig, ax = scaled_axes((x0 * k, x1 * k), (y0 * k, y1 * k), scale, 1.0 / k)
    ax.drawing_scale = scale  # type: ignore[attr-defined]
    ax.axhline(0.0, color="k", linewidth=1.2, gid="ground", zorder=2)
    ax.axhspan(y0 * k, 0.0, facecolor="#efe6d8", zorder=0)

    a = math.radians(scene.pick.slew_deg)
    along = [p[0] * math.cos(a) + p[1] * math.sin(a) for p in scene.carrier_outline_m]
    ax.add_patch(Rectangle((min(along) * k, 0.0), (max(along) - min(along)) * k, scene.carrier_height_m * k,
                           facecolor="#d9d9d9", edgecolor=CRANE, linewidth=0.8, gid="carrier", zorder=2))
    for i, (px, py) in enumerate(scene.pads_m, 1):
        r = px * math.cos(a) + py * math.sin(a)
        w = 0.3 if scene.mat is None else max(scene.mat.width_m, scene.mat.length_m)
        ax.add_patch(Rectangle(((r - w / 2) * k, 0.0), w * k, 0.007 * size * k, facecolor="#c8a26b", edgecolor="k",
                               linewidth=0.5, gid=f"pad-{i}", zorder=3))
    foot_r, foot_z = scene.boom_foot_m
    top = max(foot_z + 0.02 * size, scene.carrier_height_m + 0.05 * size)
    ax.add_patch(Rectangle((-scene.tail_radius_m * k, scene.carrier_height_m * k),
                           (scene.tail_radius_m + max(foot_r, 0.0) + 0.03 * size) * k,
                           (top - scene.carrier_height_m) * k,
                           facecolor="#bdbdbd", edgecolor=CRANE, linewidth=0.8, gid="superstructure", zorder=3))
    ax.plot([foot_r * k, radius * k], [foot_z * k, tip_z * k], color=CRANE, linewidth=4, solid_capstyle="round",
            gid="boom", zorder=4)
    ax.plot([foot_r * k], [foot_z * k], "o", color="k", markersize=4, gid="boom-foot", zorder=5)
    ax.plot([radius * k], [tip_z * k], "o", color="k", markersize=4, gid="boom-tip", zorder=5)
    hook = scene.pick.hook_height_m
    block = min(0.6, 0.04 * tip_z)
    ax.plot([radius * k, radius * k], [tip_z * k, (hook + block) * k], color="k", linewidth=0.8, gid="rope", zorder=4)
    ax.add_patch(Rectangle(((radius - block / 3) * k, hook * k), 2 * block / 3 * k, block * k, facecolor="#ffd166",
                           edgecolor="k", linewidth=0.6, gid="hook-block", zorder=5))
    centre = hook - scene.rigging_m
    if centre + half < hook:
        ax.plot([(radius - half) * k, radius * k, (radius + half) * k], [(centre + half) * k, hook * k,
                (centre + half) * k], color="k", linewidth=0.6, gid="slings", zorder=4)
    ax.add_patch(Rectangle(((radius - half) * k, (centre - half) * k), 2 * half * k, 2 * half * k,
                           facecolor="#2166ac", alpha=0.75, edgecolor="k", linewidth=0.6, gid="load", zorder=5))

    gap = 0.05 * width
    dimension(ax, (0.0, y0 * k * 0.3), (radius * k, y0 * k * 0.3), f"R {fmt_length(radius, u)}", "dim-radius")
    ax.plot([0.0, 0.0], [y0 * k * 0.6, tip_z * k], color="k", linestyle="-.", linewidth=0.6, gid="slew-axis",
            zorder=1)
    dimension(ax, ((radius + half + gap) * k, 0.0), ((radius + half + gap) * k, hook * k),
              f"hook {fmt_length(hook, u)}", "dim-hook-height", offset=0.0)
    left = min(-scene.tail_radius_m, min(along)) - gap
    dimension(ax, (left * k, 0.0), (left * k, tip_z * k), f"tip {fmt_length(tip_z, u)}", "dim-tip-height")
    ax.plot([left * k, radius * k], [tip_z * k, tip_z * k], color="k", linestyle=":", linewidth=0.5, zorder=1)
    angle = scene.boom_angle_deg
    arc = 0.18 * scene.boom_length_m
    ax.add_patch(Arc((foot_r * k, foot_z * k), 2 * arc * k, 2 * arc * k, theta1=0.0, theta2=angle, linewidth=0.6,
                     gid="boom-angle", zorder=4))
    ax.text((foot_r + 1.1 * arc * math.cos(math.radians(angle / 2))) * k,
            (foot_z + 1.1 * arc * math.sin(math.radians(angle / 2))) * k, f"{angle:.1f} deg", fontsize=7, zorder=7)
    mid = ((foot_r + radius) / 2 * k, (foot_z + tip_z) / 2 * k)
    normal = (-math.sin(math.radians(angle)), math.cos(math.radians(angle)))
    ax.annotate(f"boom {fmt_length(scene.boom_length_m, u)}", mid, textcoords="offset points",
                xytext=(6 * normal[0], 6 * normal[1]),
                fontsize=7, rotation=angle, rotation_mode="anchor", ha="center", va="bottom", zorder=7)
    for obstacle in scene.obstacles:
        if isinstance(obstacle, Box):
            near, far = radial_range(obstacle)
            ax.add_patch(Rectangle((near * k, 0.0), (far - near) * k, obstacle.top_m * k, facecolor=OBSTACLE,
                                   alpha=0.6, edgecolor="k", linewidth=0.8, gid=f"obstacle-{obstacle.name}",
                                   zorder=3))
            ax.text((near + far) / 2 * k, obstacle.top_m * k / 2, f"{obstacle.name}\ntop"
                    f" {fmt_length(obstacle.top_m, u)}", fontsize=7, ha="center", va="center", zorder=7)
        else:
            r, z = _line_section(obstacle)
            ax.add_patch(Circle((r * k, z * k), obstacle.approach_m * k, facecolor=APPROACH, alpha=0.5,
                                edgecolor="none", gid=f"approach-{obstacle.name}", zorder=2))
            ax.plot([r * k], [z * k], "o", color="k", markersize=4, gid=f"obstacle-{obstacle.name}", zorder=5)
            ax.annotate(f"{obstacle.name}, {fmt_length(z, u)} up", (r * k, z * k), textcoords="offset points",
                        xytext=(6, -10), fontsize=7, zorder=7)
    listed = []
    for i, c in enumerate(clearances(scene), 1):
        what = f"C{i}: {c.part} to {c.obstacle} {fmt_length(c.distance_m, u)}"
        if c.approach_m:
            what += f" (keep {fmt_length(c.approach_m, u)} away)"
        listed.append(what)
        dimension(ax, (c.start[0] * k, c.start[1] * k), (c.end[0] * k, c.end[1] * k), f"C{i}",
                  f"clearance-{c.part}-{c.obstacle}", colour="#7b3294")
    if listed:
        ax.text(0.98, 0.98, "clearances, in this section:\n" + "\n".join(listed), transform=ax.transAxes,
                fontsize=7, va="top", ha="right", color="#7b3294", zorder=8, gid="clearance-list",
                bbox={"facecolor": "white", "edgecolor": "#7b3294", "linewidth": 0.5, "pad": 2})
    span = (x1 - x0) * k
    bar = nice_length(span)
    scale_bar(ax, x0 * k + 0.04 * span, y0 * k * 0.7, bar, u.length_unit, scale)
    ax.set_xlabel(f"distance from the slew axis along the boom at the pick ({u.length_unit})", fontsize=7)
    ax.set_ylabel(f"height above the crane's ground ({u.length_unit})", fontsize=7)
    ax.set_title(f"Elevation at the pick, slew {scene.pick.slew_deg:g} deg\n"
                 f"{chr(10).join(textwrap.wrap(scene.title, 80))}", fontsize=8)
    return fig
