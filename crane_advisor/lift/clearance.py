"""Clearances of a lift: the boom, the rope with its hook block and the load against every
obstacle, over the whole path (:mod:`crane_advisor.lift.path`).

Geometry, in the crane's frame (:mod:`crane_advisor.lift.plan_file`), the crane level:

* the **boom** is the line from the foot pin, ``(r_foot, z_foot)`` of the spec along the
  boom's direction, to the tip at the radius and ``z_foot + L sin(beta)``,
  ``cos(beta) = (R - r_foot) / L`` (:meth:`~crane_advisor.statics.boom.BoomReach.tip_height`);
  its section's width is inside the minimum clearance;
* the **rope and hook block** are the vertical line from the tip down to the hook (the block
  a point at the hook: its size inside the minimum clearance);
* the **load** is the upright cylinder that holds its box in any orientation about the
  vertical (radius half the plan diagonal, ``sqrt(l^2 + w^2) / 2``), its top the rigging's
  height below the hook.

Distances: a segment to a box exactly (the squared distance is convex and piecewise quadratic
along the segment: :func:`segment_box_distance`); the load's cylinder to a box exactly (both are products of
a plan shape and a height range, so the distance is ``hypot(plan gap, height gap)`` with the
plan gap ``max(0, d(centre, rectangle) - radius)``); segments to a power line's span exactly
(closest points of two segments); the load's cylinder to a span as its axis's distance less
its radius (a lower bound: conservative).

Limits: a box obstacle is cleared by at least ``obstacles.min_clearance``
(:data:`~crane_advisor.lift.plan_file.DEFAULT_MIN_CLEARANCE_M` unless the lift file says);
a power line by its approach distance, given or by voltage from OSHA 29 CFR 1926.1408
Table A (:data:`OSHA_TABLE_A`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from crane_advisor.core.errors import InputError
from crane_advisor.lift.path import LiftPath, PathSample
from crane_advisor.lift.plan_file import BoxObstacle, PowerLine
from crane_advisor.statics.crane import Crane

__all__ = ["OSHA_TABLE_A", "FT", "Clearance", "LoadShape", "approach_distance", "segment_box_distance",
           "segment_segment_distance", "cylinder_box_distance", "clearances", "check_hook_heights"]

FT = 0.3048
#: OSHA 29 CFR 1926.1408 Table A, minimum clearance distances: (the highest nominal voltage,
#: phase to phase, V; the clearance, m from its feet). Above 1,000 kV the utility sets it.
OSHA_TABLE_A: tuple[tuple[float, float], ...] = (
    (50e3, 10 * FT), (200e3, 15 * FT), (350e3, 20 * FT), (500e3, 25 * FT), (750e3, 35 * FT), (1000e3, 45 * FT),
)

@dataclass(frozen=True)
class LoadShape:
    """The load as the clearances see it.

    Attributes
    ----------
    radius_m : float
        Half its plan diagonal, m.
    height_m : float
        m.
    rigging_m : float
        Hook to the load's top, m.
    """

    radius_m: float
    height_m: float
    rigging_m: float


@dataclass(frozen=True)
class Clearance:
    """The smallest clearance to one obstacle over the path.

    Attributes
    ----------
    obstacle : str
        Its name.
    kind : str
        ``building``, ``roof_edge``, ``parapet``, ``structure`` or ``power_line``.
    clearance_m : float
        The smallest distance, m (0: they touch or overlap).
    required_m : float
        The minimum clearance or approach distance, m.
    part : str
        What came closest: ``boom``, ``rope`` (with the hook block) or ``load``.
    slew_deg, radius_m : float
        Where on the path, deg and m.
    """

    obstacle: str
    kind: str
    clearance_m: float
    required_m: float
    part: str
    slew_deg: float
    radius_m: float

    @property
    def ok(self) -> bool:
        """At least the required clearance."""
        return self.clearance_m >= self.required_m


def approach_distance(voltage_v: float) -> float:
    """The minimum approach distance to a power line of ``voltage_v``, m (OSHA 1926.1408
    Table A).

    Parameters
    ----------
    voltage_v : float
        Nominal, phase to phase, V.

    Returns
    -------
    float
        m.

    Raises
    ------
    InputError
        Above 1,000 kV, where the utility sets the distance.

    Examples
    --------
    >>> round(approach_distance(11e3), 3), round(approach_distance(132e3), 3)
    (3.048, 4.572)
    """
    for volts, metres in OSHA_TABLE_A:
        if voltage_v <= volts:
            return metres
    raise InputError(f"above 1,000 kV ({voltage_v / 1e3:g} kV) the utility sets the approach distance: give it")


def _point_box(points: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    gap = np.maximum(np.maximum(lo - points, points - hi), 0.0)
    return np.sqrt((gap**2).sum(axis=-1))


def segment_box_distance(a: np.ndarray, b: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    """The distance from the segment ``a``-``b`` to the box ``[lo, hi]``, m (0 when they meet):
    exact.

    Along the segment ``x(t) = a + t (b - a)``, ``0 <= t <= 1``, the squared distance to the
    box is ``sum_i (x_i - clip(x_i, lo_i, hi_i))^2``: convex and piecewise quadratic, its
    half-derivative ``sum_i (b - a)_i (x_i - clip(x_i, lo_i, hi_i))`` continuous, rising and
    linear between the knots where a coordinate crosses a face's plane. The nearest point is
    where that derivative crosses zero, found between the knots and solved there exactly.

    Parameters
    ----------
    a, b : ndarray, shape (3,)
        The segment's ends, m.
    lo, hi : ndarray, shape (3,)
        The box's lowest and highest corners, m.

    Returns
    -------
    float

    Examples
    --------
    >>> o = np.zeros(3)
    >>> segment_box_distance(np.array([-1.0, 0, 3]), np.array([1.0, 0, 3]), o - 1, o + 1)
    2.0
    >>> round(segment_box_distance(np.array([3.0, 0, 3]), np.array([0.0, 3, 3]), o - 1, o + 1) ** 2, 12)
    4.5
    """
    step = b - a
    with np.errstate(divide="ignore", invalid="ignore"):
        knots = np.concatenate(((lo - a) / step, (hi - a) / step))
    ts = np.unique(np.concatenate(((0.0, 1.0), knots[(knots > 0.0) & (knots < 1.0)])))
    points = a + ts[:, None] * step
    slope = ((points - np.clip(points, lo, hi)) * step).sum(axis=1)
    k = int(np.searchsorted(slope, 0.0))
    if k == 0:
        t = 0.0
    elif k == len(ts):
        t = 1.0
    else:
        t = ts[k - 1] - slope[k - 1] * (ts[k] - ts[k - 1]) / (slope[k] - slope[k - 1])
    return float(_point_box(a + t * step, lo, hi))


def segment_segment_distance(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> float:
    """The distance between segments ``p1``-``q1`` and ``p2``-``q2``, m: their closest points
    (Ericson, *Real-Time Collision Detection*, 5.1.9).

    Parameters
    ----------
    p1, q1, p2, q2 : ndarray, shape (3,)
        m.

    Returns
    -------
    float

    Examples
    --------
    >>> z = np.zeros(3)
    >>> segment_segment_distance(z, np.array([2.0, 0, 0]), np.array([1.0, -1, 5]), np.array([1.0, 1, 5]))
    5.0
    """
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    if a <= 1e-24 and e <= 1e-24:
        return float(np.linalg.norm(r))
    if a <= 1e-24:
        s, t = 0.0, min(1.0, max(0.0, f / e))
    else:
        c = d1 @ r
        if e <= 1e-24:
            s, t = min(1.0, max(0.0, -c / a)), 0.0
        else:
            b = d1 @ d2
            denom = a * e - b * b
            s = min(1.0, max(0.0, (b * f - c * e) / denom)) if denom > 1e-24 else 0.0
            t = (b * s + f) / e
            if t < 0:
                s, t = min(1.0, max(0.0, -c / a)), 0.0
            elif t > 1:
                s, t = min(1.0, max(0.0, (b - c) / a)), 1.0
    return float(np.linalg.norm(p1 + s * d1 - (p2 + t * d2)))


def cylinder_box_distance(centre: np.ndarray, radius: float, z0: float, z1: float, lo: np.ndarray,
                          hi: np.ndarray) -> float:
    """The distance from an upright cylinder (``centre`` (x, y), ``radius``, heights ``z0``
    to ``z1``) to the box ``[lo, hi]``, m: exact, both being a plan shape times a height range.

    Parameters
    ----------
    centre : ndarray, shape (2,)
        m.
    radius, z0, z1 : float
        m.
    lo, hi : ndarray, shape (3,)
        m.

    Returns
    -------
    float

    Examples
    --------
    >>> cylinder_box_distance(np.array([0.0, 0.0]), 1.0, 5.0, 6.0, np.array([2.0, -1, 0]), np.array([3.0, 1, 2]))
    3.1622776601683795
    """
    plan = max(0.0, float(_point_box(centre, lo[:2], hi[:2])) - radius)
    height = max(0.0, lo[2] - z1, z0 - hi[2])
    return math.hypot(plan, height)


def check_hook_heights(crane: Crane, boom_length_m: float, path: LiftPath) -> None:
    """Refuse a hook height at or above the boom tip at the pick, the set or on the way.

    Parameters
    ----------
    crane : Crane
        The crane.
    boom_length_m : float
        m.
    path : LiftPath
        The path.

    Raises
    ------
    InputError
        Naming ``pick.hook_height``, ``set.hook_height`` or ``travel_height``.
    """
    ends = ((path.pick.radius_m, path.pick.hook_height_m, "pick.hook_height"),
            (path.set.radius_m, path.set.hook_height_m, "set.hook_height"))
    for radius, height, name in (*ends, *((s.radius_m, s.high_m, "travel_height") for s in path.samples[1:-1])):
        tip = crane.tip_height(boom_length_m, radius)
        if height >= tip:
            raise InputError(f"{name}: the hook at {height:.2f} m would be at or above the boom tip, {tip:.2f} m"
                             f" high at {radius:.3g} m on the {boom_length_m:g} m boom")


def _parts(crane: Crane, boom_length_m: float, sample: PathSample, load: LoadShape) -> tuple[np.ndarray, ...]:
    """Boom foot and tip, the rope's top and bottom, and the load's plan centre (x, y, 0) with
    its lowest and highest heights, at one place of the path."""
    alpha = math.radians(sample.slew_deg)
    u = np.array([math.cos(alpha), math.sin(alpha), 0.0])
    foot_r, foot_z = crane.spec.boom.foot
    tip_z = crane.tip_height(boom_length_m, sample.radius_m)
    foot = foot_r * u + np.array([0.0, 0.0, foot_z])
    tip = sample.radius_m * u + np.array([0.0, 0.0, tip_z])
    hook = sample.radius_m * u + np.array([0.0, 0.0, sample.low_m])
    top = sample.high_m - load.rigging_m
    heights = np.array([sample.low_m - load.rigging_m - load.height_m, top, 0.0])
    return foot, tip, hook, sample.radius_m * u, heights


def clearances(crane: Crane, boom_length_m: float, path: LiftPath, load: LoadShape, boxes: list[BoxObstacle],
               lines: list[PowerLine], min_clearance_m: float) -> list[Clearance]:
    """The smallest clearance to each obstacle over the path (module docstring), boxes first.

    Parameters
    ----------
    crane : Crane
        The crane.
    boom_length_m : float
        m.
    path : LiftPath
        The hook's path.
    load : LoadShape
        The load.
    boxes, lines : list
        The box obstacles and the power lines.
    min_clearance_m : float
        The clearance each box needs, m.

    Returns
    -------
    list of Clearance
    """
    places = [(s, _parts(crane, boom_length_m, s, load)) for s in path.samples]
    found = []
    for box in boxes:
        (x0, y0), (x1, y1) = box.footprint
        lo, hi = np.array([min(x0, x1), min(y0, y1), box.bottom]), np.array([max(x0, x1), max(y0, y1), box.top])
        best = min((c for s, (foot, tip, hook, centre, z) in places
                    for c in ((segment_box_distance(foot, tip, lo, hi), "boom", s),
                              (segment_box_distance(tip, hook, lo, hi), "rope", s),
                              (cylinder_box_distance(centre[:2], load.radius_m, z[0], z[1], lo, hi), "load", s))),
                   key=lambda c: c[0])
        found.append(_clearance(box.name, box.kind, best, min_clearance_m))
    for i, line in enumerate(lines):
        a, b = (np.array([x, y, line.height]) for x, y in (line.start, line.end))
        required = line.approach_distance
        if required is None:
            try:
                required = approach_distance(line.voltage)
            except InputError as error:
                raise InputError(f"obstacles.power_lines[{i}].approach_distance: {error}") from None
        best = min((c for s, (foot, tip, hook, centre, z) in places
                    for c in ((segment_segment_distance(foot, tip, a, b), "boom", s),
                              (segment_segment_distance(tip, hook, a, b), "rope", s),
                              (max(0.0, segment_segment_distance(centre + np.array([0, 0, z[0]]),
                                                                 centre + np.array([0, 0, z[1]]), a, b)
                                   - load.radius_m), "load", s))),
                   key=lambda c: c[0])
        found.append(_clearance(line.name, "power_line", best, required))
    return found


def _clearance(name: str, kind: str, best: tuple[float, str, PathSample], required: float) -> Clearance:
    distance, part, sample = best
    return Clearance(name, kind, distance, required, part, sample.slew_deg, sample.radius_m)
