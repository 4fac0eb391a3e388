"""What the lift drawings show, as plain data: the crane's footprint and boom, the pick and
set positions, the obstacles, the mats and the exclusion zone (:class:`Scene`), and the
scene of a checked lift, from its lift file where it has one (:func:`scene_of_lift`).

Coordinates are the crane's own (:mod:`crane_advisor.crane_spec`): origin on the slew axis at
ground level, x forward (the carrier's front), y left, z up, metres; slew angles in deg
anticlockwise from +x seen from above. Where the spec gives no outline the drawings derive
one, and say so:

* **Carrier.** A rectangle from the rearmost to the foremost pad, :data:`CARRIER_WIDTH_M`
  wide (the EU road-width limit for a mobile crane, Directive 96/53/EC as amended: 2.55 m),
  or 40 % of the outrigger spread across where that is narrower (scale models).
* **Tail swing.** The counterweight's rear face taken :data:`TAIL_BEYOND_COM` beyond its
  centre of mass (a slab ``0.3 |r|`` deep): on the LTM 1050-3.1 this gives 3.50 m against the
  3.53 m of the maker's superstructure outline the spec cites.
* **Exclusion zone.** The tail-swing circle plus :data:`EXCLUSION_MARGIN_M`, the 600 mm
  BS 7121-1 asks to be kept clear between a crane's slewing parts and anything fixed, so
  that no one is trapped.
* **Carrier height.** Twice its centre of mass's height (the box the carrier's inertia is
  taken as, :class:`~crane_advisor.statics.crane.Crane`).
* **Load.** A square of the side whose area is the load's projected area of the wind check
  (given, or the chart's 1.2 m^2/t assumption), hung under the hook.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from crane_advisor.lift.clearance import approach_distance
from crane_advisor.statics.ground import Mat

if TYPE_CHECKING:
    from crane_advisor.lift.outcome import Lift
    from crane_advisor.lift.plan_file import LiftFile

__all__ = ["CARRIER_WIDTH_M", "TAIL_BEYOND_COM", "EXCLUSION_MARGIN_M", "Box", "Line", "Position", "Scene",
           "scene_of_lift", "carrier_outline", "tail_radius"]

#: Width of the carrier when the spec gives none, m (EU road-width limit, Directive 96/53/EC).
CARRIER_WIDTH_M = 2.55

#: The counterweight's rear face beyond its centre of mass, as a fraction of its radius.
TAIL_BEYOND_COM = 0.15

#: Clearance kept round the slewing parts, m (BS 7121-1: 600 mm against trapping).
EXCLUSION_MARGIN_M = 0.6


@dataclass(frozen=True)
class Box:
    """An obstacle with a rectangular footprint: a building, a roof, a parapet, a tank.

    Attributes
    ----------
    name : str
        Its label on the drawings.
    x0, y0, x1, y1 : float
        Opposite corners of the footprint, m, in the crane's frame.
    top_m : float
        Height of its top above the crane's ground level, m.
    kind : str
        What it is, e.g. ``"building"``, ``"parapet"``.
    """

    name: str
    x0: float
    y0: float
    x1: float
    y1: float
    top_m: float
    kind: str = "building"

    @property
    def corners(self) -> tuple[tuple[float, float], ...]:
        """The footprint's four corners, m, anticlockwise from (min x, min y)."""
        xa, xb = sorted((self.x0, self.x1))
        ya, yb = sorted((self.y0, self.y1))
        return ((xa, ya), (xb, ya), (xb, yb), (xa, yb))


@dataclass(frozen=True)
class Line:
    """A line obstacle, e.g. an overhead power line, straight between two points.

    Attributes
    ----------
    name : str
        Its label on the drawings.
    start, end : (float, float, float)
        Its ends (x, y, z), m.
    approach_m : float
        The distance no part of the crane or load may come within, m (drawn as a zone).
    kind : str
        What it is, e.g. ``"power line"``.
    """

    name: str
    start: tuple[float, float, float]
    end: tuple[float, float, float]
    approach_m: float
    kind: str = "power line"


@dataclass(frozen=True)
class Position:
    """Where the hook is at the pick or the set.

    Attributes
    ----------
    radius_m : float
        Slew axis to hoist line, m.
    slew_deg : float
        Slew angle, deg (0 = boom over the front, anticlockwise).
    hook_height_m : float
        Height of the hook block above ground, m.
    """

    radius_m: float
    slew_deg: float
    hook_height_m: float

    @property
    def xy(self) -> tuple[float, float]:
        """The hoist line's point on the ground, m: ``(R cos a, R sin a)``."""
        a = math.radians(self.slew_deg)
        return self.radius_m * math.cos(a), self.radius_m * math.sin(a)


@dataclass(frozen=True)
class Scene:
    """Everything the plan and the elevation draw (module docstring), plain data in m.

    Attributes
    ----------
    title : str
        The crane and configuration, for the drawings' titles.
    pads_m : tuple of (float, float)
        Outrigger pad centres, m, in order round the carrier.
    carrier_outline_m : tuple of (float, float)
        The carrier's footprint, a polygon, m.
    boom_foot_m : (float, float)
        Boom foot pin (r along the boom, z), m.
    boom_length_m : float
        m.
    tip_height_m : float
        Boom-tip sheave above ground at the pick, m.
    pick, set : Position
        The hook at the pick and at the set.
    tail_radius_m : float
        Radius swept by the superstructure's tail (the counterweight), m.
    load_size_m : float
        Side of the square the load is drawn as, m.
    rigging_m : float
        Hook block to the load's centre of mass, m.
    carrier_height_m : float
        Height the carrier is drawn to in the elevation, m.
    mat : Mat or None
        The mat under each pad (None: none).
    obstacles : tuple of Box or Line
        What the boom and the load must clear.
    exclusion_margin_m : float
        Clearance kept round the tail, m.
    north_deg : float or None
        Where north is, deg anticlockwise from the carrier's front (None: not known).
    notes : tuple of str
        What the drawing assumes (derived outlines), printed under it.
    """

    title: str
    pads_m: tuple[tuple[float, float], ...]
    carrier_outline_m: tuple[tuple[float, float], ...]
    boom_foot_m: tuple[float, float]
    boom_length_m: float
    tip_height_m: float
    pick: Position
    set: Position
    tail_radius_m: float
    load_size_m: float
    rigging_m: float
    carrier_height_m: float
    mat: Mat | None = None
    obstacles: tuple[Box | Line, ...] = ()
    exclusion_margin_m: float = EXCLUSION_MARGIN_M
    north_deg: float | None = None
    notes: tuple[str, ...] = field(default=())

    @property
    def boom_angle_deg(self) -> float:
        """The boom's elevation at the pick, deg: ``acos((R - r_foot) / L)``."""
        cos_b = (self.pick.radius_m - self.boom_foot_m[0]) / self.boom_length_m
        return math.degrees(math.acos(min(1.0, max(-1.0, cos_b))))

    @property
    def exclusion_radius_m(self) -> float:
        """The exclusion zone's radius, m: tail swing plus the margin."""
        return self.tail_radius_m + self.exclusion_margin_m

    @property
    def sector_deg(self) -> tuple[float, float]:
        """The slew from the pick to the set, deg."""
        return self.pick.slew_deg, self.set.slew_deg


def carrier_outline(pads: tuple[tuple[float, float], ...]) -> tuple[tuple[float, float], ...]:
    """The carrier's footprint derived from its pads (module docstring), anticlockwise.

    Parameters
    ----------
    pads : tuple of (float, float)
        Pad centres, m.

    Returns
    -------
    tuple of (float, float)

    Examples
    --------
    >>> carrier_outline(((3.9, -3.6), (3.9, 3.6), (-3.3, 3.6), (-3.3, -3.6)))
    ((-3.3, -1.275), (3.9, -1.275), (3.9, 1.275), (-3.3, 1.275))
    """
    xs, ys = [p[0] for p in pads], [p[1] for p in pads]
    half = min(CARRIER_WIDTH_M, 0.4 * (max(ys) - min(ys))) / 2
    centre = (max(ys) + min(ys)) / 2
    return ((min(xs), centre - half), (max(xs), centre - half), (max(xs), centre + half), (min(xs), centre + half))


def tail_radius(counterweight_r: float | None, superstructure_r: float, pads: tuple[tuple[float, float], ...]) -> float:
    """The tail-swing radius derived from the slewing masses (module docstring), m.

    Parameters
    ----------
    counterweight_r : float or None
        The counterweight's centre of mass along the boom, m (negative: behind; None: none).
    superstructure_r : float
        The superstructure's centre of mass along the boom, m.
    pads : tuple of (float, float)
        Pad centres, m (without anything behind the slew axis: a quarter of the narrower spread).

    Returns
    -------
    float

    Examples
    --------
    >>> round(tail_radius(-3.0431, 0.0, ((1, 1), (-1, 1), (-1, -1), (1, -1))), 3)
    3.5
    """
    behind = max(-(counterweight_r or 0.0), -superstructure_r, 0.0)
    if behind > 0:
        return (1 + TAIL_BEYOND_COM) * behind
    xs, ys = [p[0] for p in pads], [p[1] for p in pads]
    return 0.25 * min(max(xs) - min(xs), max(ys) - min(ys))


def scene_of_lift(lift: "Lift", plan: "LiftFile | None" = None) -> Scene:
    """The scene of a checked lift: from its lift file ``plan`` the pick and the set (radius,
    slew, hook height) and the obstacles (boxes; power lines at their lowest height, with
    their approach distance: the file's, or by voltage, OSHA 1926.1408 Table A); without one,
    the pick at the slew sector's start and the set at its end, both at the lift's radius and
    rope, and no obstacles.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    plan : LiftFile, optional
        The lift file it was checked from.

    Returns
    -------
    Scene
    """
    crane, request = lift.crane, lift.request
    spec = crane.spec
    pads = tuple((float(x), float(y)) for x, y in crane.pads)
    radius = request.radius_m
    tip = crane.tip_height(request.boom_length_m, radius)
    side = math.sqrt(lift.wind.projected_area_m2)
    # the rope reaches the hook block, or without rigging the load's centre: the hook sits on the load
    rigging = side / 2 if crane.rigging_length is None else crane.rigging_length
    hook = tip - crane.rope_length + (side / 2 if crane.rigging_length is None else 0.0)
    counterweight = None if spec.counterweight is None or crane.counterweight_mass == 0 else \
        spec.counterweight.center_of_mass[0]
    tail = tail_radius(counterweight, spec.superstructure.center_of_mass[0], pads)
    config = f", {crane.configuration_name}" if crane.configuration_name else ""
    notes = (f"carrier outline derived from the pads (the EU road width, or 40 % of the spread across); tail swing"
             f" derived from the counterweight's centre of mass ({100 * TAIL_BEYOND_COM:g} % beyond it); exclusion zone"
             " = tail swing + the BS 7121-1 clearance against trapping; the load drawn as a square of its projected"
             " area",)
    pick, put = Position(radius, request.start_deg, hook), Position(radius, request.end_deg, hook)
    obstacles: tuple[Box | Line, ...] = ()
    if plan is not None:
        pick, put = (Position(p.radius, p.slew, p.hook_height) for p in (plan.pick, plan.set))
        tip = crane.tip_height(request.boom_length_m, pick.radius_m)
        obstacles = (*(Box(b.name, b.footprint[0][0], b.footprint[0][1], b.footprint[1][0], b.footprint[1][1], b.top,
                           b.kind.replace("_", " ")) for b in plan.obstacles.boxes),
                     *(Line(line.name, (*line.start, line.height), (*line.end, line.height),
                            approach_distance(line.voltage) if line.approach_distance is None
                            else line.approach_distance) for line in plan.obstacles.power_lines))
    return Scene(
        title=f"{crane.name}{config}", pads_m=pads, carrier_outline_m=carrier_outline(pads),
        boom_foot_m=(float(spec.boom.foot[0]), float(spec.boom.foot[1])), boom_length_m=request.boom_length_m,
        tip_height_m=tip, pick=pick, set=put,
        tail_radius_m=tail, load_size_m=side, rigging_m=rigging,
        carrier_height_m=2.0 * float(spec.carrier.center_of_mass[2]), mat=request.mat, obstacles=obstacles, notes=notes)
