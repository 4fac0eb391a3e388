"""The lift file: one planned lift as a planner writes it (YAML), validated with pydantic like
the crane spec (:mod:`crane_advisor.crane_spec`): unknown keys refused, every number a
quantity with its unit (a bare number in the field's unit: m, kg, N, deg, V), the ambiguous
``ton`` refused, every failure one line naming the field by its path in the file.

Coordinates are the crane spec's: origin on the slew axis at ground level, x forward along
the carrier, y to the left, z up; slew angles from +x towards +y (anticlockwise seen from
above). Obstacles are placed in this frame (the crane's set-up position on the site plan).
"""

from __future__ import annotations

import datetime as _dt
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, model_validator

from crane_advisor.crane_spec.fields import (
    FINITE,
    MAX_NAME_LENGTH,
    AngleDeg,
    Coordinate,
    Force,
    Inclination,
    Length,
    Mass,
    MassOrZero,
    Section,
    WindSpeed,
    positive,
)
from crane_advisor.crane_spec.fields import physical_range as _within
from crane_advisor.crane_spec.fields import quantity_validator as _quantity

__all__ = ["LiftFile", "Job", "CraneChoice", "Position", "Load", "Leg", "Rigging", "Reeving", "BoxObstacle",
           "PowerLine", "Obstacles", "Ground", "Wind", "MAX_LEGS", "MAX_OBSTACLES", "DEFAULT_MIN_CLEARANCE_M"]

#: Most sling legs a lift file may give: a four-leg bridle is the common largest; 8 covers
#: two bridles under a spreader.
MAX_LEGS = 8
#: Most obstacles of each kind: a site plan's dozens, bounded so the clearance scan stays quick.
MAX_OBSTACLES = 100
#: The clearance the boom, rope, hook block and load keep to every box obstacle unless the
#: lift file says otherwise, m: a site rule of this tool, above the 600 mm that BS 7121-1
#: asks between a crane's slewing parts and fixed structures (a trapping gap), because a
#: swinging load and a deflecting boom need more than a fixed gap; set ``obstacles.min_clearance``
#: to the site's own rule.
DEFAULT_MIN_CLEARANCE_M = 1.0

Text = Annotated[str, Field(min_length=1, max_length=MAX_NAME_LENGTH)]
Area = Annotated[float, _quantity("m**2"), FINITE, AfterValidator(positive), _within(0.0, 1e4, "m^2",
                 "a hundred metres square: far beyond any load's sail area")]
Voltage = Annotated[float, _quantity("V"), FINITE, _within(0.0, 2e6, "V", "2 MV: beyond any transmission line")]
Height = Annotated[float, _quantity("m"), FINITE, _within(0.0, 1e3, "m", "1 km above ground: beyond any crane")]
Point = tuple[Coordinate, Coordinate]


class Job(Section):
    """Who and where: what the plan's first page says."""

    name: Text = Field(description="the job, as the plan names it")
    location: Text | None = Field(default=None, description="the site's address")
    date: _dt.date | None = Field(default=None, description="YYYY-MM-DD; the plan's date unless --date")
    planner: Text | None = Field(default=None, description="who wrote the plan")
    appointed_person: Text | None = Field(default=None, description="who is in charge of the lift (BS 7121)")
    over_people: bool = Field(default=False, description="the load passes over people: a critical lift")
    tandem: bool = Field(default=False, description="a tandem lift (two cranes): a critical lift, not checked here")


class CraneChoice(Section):
    """The crane spec (a path relative to the lift file) and its configuration."""

    spec: Text = Field(description="the crane spec's path, relative to the lift file")
    configuration: Text | None = Field(default=None, description="one of the spec's configurations (default: the"
                                                                 " first)")
    boom_length: Length = Field(description="m")
    rope: Length | None = Field(default=None, description="m, the actual rope for the slews (default: the spec's)")
    uncalibrated: bool = Field(default=False, description="decide on a spec whose ratings are a model's guess")


class Position(Section):
    """Where the hook is at the pick or the set."""

    radius: Length = Field(description="m, slew axis to the hoist line")
    slew: AngleDeg = Field(description="deg, anticlockwise from forward")
    hook_height: Height = Field(description="m above ground, of the hook (the bottom of the hook block)")


class Load(Section):
    """The load: its weight, where that figure comes from, its centre of gravity and size."""

    weight: Mass = Field(description="kg (or with a unit: '2.4 t')")
    weight_source: Text = Field(description="where the weight comes from: weighed, drawing, data plate, ...")
    dimensions: tuple[Length, Length, Length] = Field(description="m: length (along the attachment line), width,"
                                                                  " height")
    cog_offset: tuple[Coordinate, Coordinate] | None = Field(
        default=None, description="m: the centre of gravity from the load's middle along its length, and its"
                                  " height above the attachment points, which are on the load's top (negative:"
                                  " below; default: the middle of the load, (0, -height / 2))")
    sail_area: Area | None = Field(default=None, description="m^2 facing the wind (default: the chart's 1.2 m^2/t)")
    drag_coefficient: Annotated[float, FINITE, _within(0.1, 3.0, "", "a drag coefficient")] = Field(
        default=1.2, description="c_w of the load")


    @property
    def cog_m(self) -> tuple[float, float]:
        """The centre of gravity (along the length from the middle, height above the
        attachment points on the top), m: given, or the middle of the load."""
        return self.cog_offset if self.cog_offset is not None else (0.0, -self.dimensions[2] / 2)


class Leg(Section):
    """One sling leg: its working load limit, and either its angle from horizontal (legs of a
    symmetric bridle) or where it is attached along the load and its length (a two-leg
    bridle with the centre of gravity off the middle)."""

    wll: Mass = Field(description="kg (or t): the working load limit of the leg at this angle's rating")
    angle: AngleDeg | None = Field(default=None, description="deg from horizontal, in (0, 90]")
    attach: Coordinate | None = Field(default=None, description="m along the load's length from its middle")
    length: Length | None = Field(default=None, description="m, hook to attachment point")

    @model_validator(mode="after")
    def _form(self) -> "Leg":
        if self.angle is not None:
            if self.attach is not None or self.length is not None:
                raise ValueError("angle: give the angle or attach and length, not both")
            if not 0 < self.angle <= 90:
                raise ValueError(f"angle: {self.angle:g} deg is not a leg angle from horizontal: it must lie in"
                                 " (0, 90] deg (90: a vertical leg)")
        elif self.attach is None or self.length is None:
            raise ValueError("angle: give the leg's angle from horizontal, or its attach point and length")
        return self


class Rigging(Section):
    """Everything below the hook: its weight, the sling legs, a spreader."""

    weight: MassOrZero = Field(default=0.0, description="kg: slings, shackles, spreader (counts as load)")
    spreader: bool = Field(default=False, description="the legs hang from a spreader beam (its weight in weight): they"
                                                      " may be vertical")
    equalised: bool = Field(default=False, description="the legs of a 3- or 4-leg bridle share the load equally"
                                                       " (an equalising gear or a flexible load)")
    height: Length | None = Field(default=None, description="m, hook to the top of the load (default: from the legs)")
    legs: list[Leg] = Field(default=[], max_length=MAX_LEGS, description="the sling legs (none: not checked)")

    @model_validator(mode="after")
    def _legs(self) -> "Rigging":
        by_geometry = [leg.attach is not None for leg in self.legs]
        if any(by_geometry):
            if len(self.legs) != 2 or not all(by_geometry):
                raise ValueError("legs: attach points and lengths are for a two-leg bridle: give exactly two legs,"
                                 " both with attach and length")
            a, b = self.legs
            assert a.attach is not None and b.attach is not None and a.length is not None and b.length is not None
            span = abs(b.attach - a.attach)
            if not (span > 0 and abs(a.length - b.length) < span < a.length + b.length):
                raise ValueError(f"legs: legs of {a.length:g} m and {b.length:g} m cannot meet at one hook over"
                                 f" attach points {span:g} m apart (need |L1 - L2| < span < L1 + L2)")
        elif len({leg.angle for leg in self.legs}) > 1:
            raise ValueError("legs: legs at different angles need their geometry: give attach and length for each"
                             " (a two-leg bridle)")
        elif len(self.legs) == 1 and self.legs[0].angle != 90:
            raise ValueError(f"legs[0].angle: a single leg hangs vertical (90 deg), not at {self.legs[0].angle:g} deg")
        elif len(self.legs) > 1 and self.legs[0].angle == 90 and not self.spreader:
            raise ValueError("legs: two or more vertical legs (90 deg) cannot meet at one hook: they hang from a"
                             " spreader beam (set spreader: true)")
        return self


class Reeving(Section):
    """The hoist's reeving: parts of line reeved and the single-line pull of the hoist rope."""

    parts: Annotated[int, Field(ge=1, le=64, strict=True)] = Field(description="parts of line reeved")
    line_pull: Force | None = Field(default=None, description="N (or kN): the maker's permitted single-line pull"
                                                              " (default: the spec's hoist.line_pull)")


class BoxObstacle(Section):
    """A building, a roof edge, a parapet: an upright box over its plan footprint."""

    name: Text = Field(description="as the plan names it")
    kind: Literal["building", "roof_edge", "parapet", "structure"] = Field(default="building",
                                                                          description="what it is")
    footprint: tuple[Point, Point] = Field(description="m: two opposite corners (x, y) in the crane's frame")
    top: Height = Field(description="m above ground")
    bottom: Height = Field(default=0.0, description="m above ground (0: standing on it)")

    @model_validator(mode="after")
    def _box(self) -> "BoxObstacle":
        (x0, y0), (x1, y1) = self.footprint
        if x0 == x1 or y0 == y1:
            raise ValueError("footprint: the two corners must differ in both x and y")
        if not self.top > self.bottom:
            raise ValueError(f"top: {self.top:g} m is not above the bottom, {self.bottom:g} m")
        return self


class PowerLine(Section):
    """An overhead power line: a straight span at its lowest (sagged) height."""

    name: Text = Field(description="as the plan names it")
    start: Point = Field(description="m, (x, y) of one end of the span in the crane's frame")
    end: Point = Field(description="m, (x, y) of the other end")
    height: Height = Field(description="m above ground, the conductor's lowest point in the span")
    voltage: Voltage = Field(description="V (or kV), phase to phase")
    approach_distance: Length | None = Field(default=None, description="m (default: by voltage, OSHA 1926.1408"
                                                                       " Table A)")

    @model_validator(mode="after")
    def _span(self) -> "PowerLine":
        if self.start == self.end:
            raise ValueError("end: the span's ends must differ")
        return self


class Obstacles(Section):
    """What the boom, rope, hook block and load must clear over the slew."""

    min_clearance: Length = Field(default=DEFAULT_MIN_CLEARANCE_M, description="m, to every box (site rule)")
    boxes: list[BoxObstacle] = Field(default=[], max_length=MAX_OBSTACLES, description="buildings, roof edges,"
                                                                                        " parapets")
    power_lines: list[PowerLine] = Field(default=[], max_length=MAX_OBSTACLES, description="overhead lines")


class Ground(Section):
    """The ground under the pads: the soil (a class or an allowable pressure) and the mats."""

    soil: Text | None = Field(default=None, description="a soil class (stiff-clay, ...) or a pressure ('200 kPa')")
    mat: Text | None = Field(default=None, description="each pad's mat, 'W x L' ('1.2 m x 1.2 m')")


class Wind(Section):
    """The wind of the lift: the 3-second gust at the boom tip, or the 10-minute mean at 10 m."""

    gust: WindSpeed | None = Field(default=None, description="m/s, the 3-second gust at the boom tip")
    mean: WindSpeed | None = Field(default=None, description="m/s, the 10-minute mean at 10 m")

    @model_validator(mode="after")
    def _one(self) -> "Wind":
        if self.gust is not None and self.mean is not None:
            raise ValueError("mean: give the gust at the tip or the mean wind at 10 m, not both")
        return self


class LiftFile(Section):
    """The whole lift file (module docstring)."""

    job: Job = Field(description="who and where")
    crane: CraneChoice = Field(description="the crane spec and its configuration")
    pick: Position = Field(description="the hook at the pick")
    set: Position = Field(description="the hook over the landing")
    travel_height: Height | None = Field(default=None, description="m, the hook's height during the slew (default:"
                                                                   " the higher of pick and set)")
    load: Load = Field(description="the load")
    rigging: Rigging = Field(default=Rigging(), description="below the hook")
    reeving: Reeving | None = Field(default=None, description="the hoist's parts of line (None: not checked)")
    obstacles: Obstacles = Field(default=Obstacles(), description="what must be cleared")
    ground: Ground = Field(default=Ground(), description="soil and mats")
    wind: Wind = Field(default=Wind(), description="the wind of the lift (none: still air)")
    slope_deg: Inclination | None = Field(default=None, description="deg out of level, or a grade (--slope)")
    slope_toward_deg: AngleDeg | None = Field(default=None, description="deg, the fall line (--slope-toward)")

    @model_validator(mode="after")
    def _path(self) -> "LiftFile":
        if self.pick.slew == self.set.slew:
            raise ValueError("set.slew: must differ from pick.slew (a lift slews from the pick to the set)")
        if abs(self.set.slew - self.pick.slew) > 360:
            raise ValueError(f"set.slew: {self.set.slew:g} deg is more than one turn from pick.slew"
                             f" {self.pick.slew:g} deg")
        lowest = min(self.pick.hook_height, self.set.hook_height)
        if self.travel_height is not None and self.travel_height < lowest:
            raise ValueError(f"travel_height: {self.travel_height:g} m is below both the pick and the set")
        if self.slope_toward_deg is not None and self.slope_deg is None:
            raise ValueError("slope_toward_deg: give slope_deg too (how far out of level the crane stands)")
        return self
