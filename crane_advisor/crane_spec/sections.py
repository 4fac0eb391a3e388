"""The sections of a crane spec, one pydantic model each: carrier, superstructure, boom, hoist,
slew drive, limits (the rating rule and structural limits), chart radii and simulation
defaults. Units and coordinates as in :mod:`crane_advisor.crane_spec` (the field types:
:mod:`crane_advisor.crane_spec.fields`).
"""

from __future__ import annotations

import math
from typing import Annotated, Any

import numpy as np
from pydantic import (
    AfterValidator,
    BeforeValidator,
    Field,
    ModelWrapValidatorHandler,
    model_validator,
)

from crane_advisor.core.errors import CraneAdvisorError
from crane_advisor.core.geometry import counterclockwise, polygon_problem, strictly_inside
from crane_advisor.crane_spec.fields import (
    DEFAULT_LEVEL_TOLERANCE_DEG,
    FINITE,
    MAX_BOOM_LENGTHS,
    MAX_CHART_RADII,
    MAX_DEDUCTIONS,
    MAX_PADS,
    ONE_OR_LIST,
    PERIODS_RANGE,
    WHEN_SET,
    AngleDeg,
    Coordinate,
    Duration,
    Force,
    Fraction,
    Inclination,
    Inertia,
    Length,
    Mass,
    MassOrZero,
    Section,
    SlewAcceleration,
    SpeedDegS,
    Torque,
    WindSpeed,
    positive,
    working_range_problem,
)
from crane_advisor.crane_spec.provenance import Deduction, PublishedChartRef
from crane_advisor.crane_spec.rigging import BoomWind, StrengthTable
from crane_advisor.crane_spec.rules import DEFAULT_RULE, StabilityRule, stability_rule


class Carrier(Section):
    """Lower structure: chassis, outrigger beams and counterweight fixed to it."""

    mass: Mass = Field(description="kg, counterweights fixed to the carrier included")
    center_of_mass: tuple[Coordinate, Coordinate, Coordinate] = Field(
        description="m, (x, y, z) from the slew axis at ground level"
    )
    outriggers: list[tuple[Coordinate, Coordinate]] = Field(
        min_length=3, max_length=MAX_PADS, description="pad centres (x, y) on the ground, m, in order round the polygon"
    )
    pad_radius: Length | None = Field(
        default=None,
        description="m, radius of the spherical contact pads in the simulation "
        "(default 1 % of the smallest pad spacing: small, so the support polygon is the chart's)",
    )

    @model_validator(mode="after")
    def _polygon(self) -> "Carrier":
        pads = np.asarray(self.outriggers, dtype=float)
        problem = polygon_problem(pads)
        if problem:
            raise ValueError(f"outriggers: {problem}")
        if not strictly_inside(np.asarray(self.center_of_mass[:2]), counterclockwise(pads)):
            x, y = self.center_of_mass[:2]
            raise ValueError(
                f"center_of_mass: ({x:g}, {y:g}) m lies outside the outrigger support polygon:"
                " the carrier alone would tip over"
            )
        if self.center_of_mass[2] <= 0:
            raise ValueError("center_of_mass: height z must be above ground (> 0 m)")
        return self


class Superstructure(Section):
    """Parts that slew with the boom: cab, winch, slewing counterweight."""

    mass: MassOrZero = Field(description="kg (0 when the carrier mass includes everything but the boom)")
    center_of_mass: tuple[Coordinate, Coordinate] = Field(
        description="m, (r, z): r along the boom direction (negative: behind the slew axis)"
    )


class Boom(Section):
    """The telescopic boom: its lengths (kept sorted, with the per-length lists) and strength."""

    mass: Annotated[list[Mass], ONE_OR_LIST] = Field(
        max_length=MAX_BOOM_LENGTHS, description="kg; one value, or one per boom length"
    )
    foot: tuple[Coordinate, Coordinate] = Field(description="m, boom pivot (r, z)")
    center_of_mass_fraction: Annotated[list[Fraction], ONE_OR_LIST] = Field(
        default=[0.5],
        max_length=MAX_BOOM_LENGTHS,
        description="c: boom CoM at c * length from the foot; one value or one per length",
    )
    lengths: list[Length] = Field(min_length=1, max_length=MAX_BOOM_LENGTHS, description="available boom lengths, m")
    elevation_limits: tuple[AngleDeg, AngleDeg] = Field(description="deg, (min, max) boom angle")
    strength: list[StrengthTable] = Field(json_schema_extra=WHEN_SET,
        default=[], max_length=MAX_BOOM_LENGTHS,
        description="structural rated load per boom length (lengths not listed are not limited by it)",
    )
    side_load: Annotated[list[Force], ONE_OR_LIST] | None = Field(
        default=None, json_schema_extra=WHEN_SET, max_length=MAX_BOOM_LENGTHS,
        description="N, the horizontal force across the boom's plane at the tip the boom may take from"
        " slewing (the maker's side-load limit); one value, or one per boom length, the smaller of the"
        " two bracketing lengths' between them (default: 2 % of the rated load's weight at the tip,"
        " crane_advisor.dynamics.side_load)",
    )

    @model_validator(mode="wrap")
    @classmethod
    def _sorted(cls, data: Any, handler: ModelWrapValidatorHandler["Boom"]) -> "Boom":
        """The boom with its lengths in increasing order, per-length lists re-ordered with them."""
        boom = handler(data)
        order = sorted(range(len(boom.lengths)), key=lambda i: boom.lengths[i])
        if order == list(range(len(order))):
            return boom
        fields = boom.model_dump()
        fields["lengths"] = [boom.lengths[i] for i in order]
        for name in ("mass", "center_of_mass_fraction", "side_load"):
            values = fields[name]
            fields[name] = values if values is None or len(values) == 1 else [values[i] for i in order]
        return cls.model_validate(fields)

    @model_validator(mode="after")
    def _consistent(self) -> "Boom":
        n = len(self.lengths)
        for name in ("mass", "center_of_mass_fraction", "side_load"):
            value = getattr(self, name)
            if value is not None and len(value) not in (1, n):
                raise ValueError(
                    f"{name}: has {len(value)} values but lengths has {n}: give one per boom length"
                )
        for i, c in enumerate(self._as_list(self.center_of_mass_fraction)):
            if not 0 < c < 1:
                raise ValueError(f"center_of_mass_fraction: must lie in (0, 1), got {c:g} (index {i})")
        if len(set(self.lengths)) != n:
            raise ValueError("lengths: each boom length may appear only once")
        low, high = self.elevation_limits
        if not (0 <= low < high <= 90):
            raise ValueError(
                f"elevation_limits: need 0 <= min < max <= 90 deg, got [{low:g}, {high:g}]"
            )
        if self.foot[1] <= 0:
            raise ValueError("foot: pivot height z must be above ground (> 0 m)")
        seen: set[int] = set()
        for i, table in enumerate(self.strength):
            index = self._find(table.length)
            if index is None:
                listed = ", ".join(f"{x:g}" for x in self.lengths)
                raise ValueError(
                    f"strength[{i}].length: {table.length:g} m is not one of the boom lengths ({listed} m)"
                )
            if index in seen:
                raise ValueError(f"strength[{i}].length: the {table.length:g} m boom has a strength table already")
            seen.add(index)
        return self

    def _as_list(self, value: list[float]) -> list[float]:
        return value * len(self.lengths) if len(value) == 1 else value

    def position(self, length: float) -> int | None:
        """Position of ``length`` (m) in :attr:`lengths`, None if it is not listed.

        Parameters
        ----------
        length : float
            m.

        Returns
        -------
        int or None
        """
        return self._find(length)

    def _find(self, length: float) -> int | None:
        for i, candidate in enumerate(self.lengths):
            if math.isclose(candidate, length, rel_tol=1e-9, abs_tol=1e-9):
                return i
        return None

    def mass_for(self, length: float) -> float:
        """Boom mass in kg for one of the listed lengths.

        Parameters
        ----------
        length : float
            A listed boom length, m.

        Returns
        -------
        float
        """
        return self._as_list(self.mass)[self.index(length)]

    def com_fraction_for(self, length: float) -> float:
        """CoM fraction c for one of the listed lengths.

        Parameters
        ----------
        length : float
            A listed boom length, m.

        Returns
        -------
        float
        """
        return self._as_list(self.center_of_mass_fraction)[self.index(length)]

    def side_load_for(self, length: float) -> float | None:
        """The spec's side-load limit at the tip for a boom of ``length``, N: a listed length's,
        or between listed lengths the smaller of the two bracketing lengths' (the trade's rule:
        never more than either neighbour allows); None when the spec gives none.

        Parameters
        ----------
        length : float
            Boom length, m, within the listed lengths.

        Returns
        -------
        float or None

        Examples
        --------
        >>> boom = Boom(mass=[900, 1500], foot=[0, 2], lengths=[10, 20], elevation_limits=[0, 80],
        ...             side_load=[8000, 5000])
        >>> boom.side_load_for(10.0), boom.side_load_for(12.5), boom.side_load_for(20.0)
        (8000.0, 5000.0, 5000.0)
        """
        if self.side_load is None:
            return None
        values = self._as_list(self.side_load)
        found = self._find(length)
        if found is not None:
            return values[found]
        below = [v for x, v in zip(self.lengths, values) if x < length]
        above = [v for x, v in zip(self.lengths, values) if x > length]
        return min(below[-1:] + above[:1])

    def strength_for(self, length: float) -> StrengthTable | None:
        """The strength table of one of the listed lengths; None if it has none.

        Parameters
        ----------
        length : float
            A listed boom length, m.

        Returns
        -------
        StrengthTable or None
        """
        index = self.index(length)
        return next((t for t in self.strength if self._find(t.length) == index), None)

    def index(self, length: float) -> int:
        """Position of ``length`` (m) in :attr:`lengths`; CraneAdvisorError if it is not listed.

        Parameters
        ----------
        length : float
            Boom length, m.

        Returns
        -------
        int
        """
        found = self._find(length)
        if found is not None:
            return found
        listed = ", ".join(f"{x:g}" for x in self.lengths)
        raise CraneAdvisorError(f"boom length {length:g} m is not in the spec (lengths: {listed} m)")


class Hoist(Section):
    """The hoist: rope length, hook block, (for a double pendulum) rigging length, and the
    permitted single-line pull."""

    rope_length: Length = Field(
        description="m, boom-tip sheave to payload centre of mass (with rigging_length: to the hook block)"
    )
    hook_mass: MassOrZero = Field(default=0.0, description="kg, hook block and rigging; counts as load")
    rigging_length: Length | None = Field(
        default=None, json_schema_extra=WHEN_SET,
        description="m, hook block to payload centre of mass: the load swings as a double pendulum, the hook"
        " block (hook_mass, positive) at the end of the rope and the payload this far below it (None: one"
        " pendulum, the hook block part of the load)",
    )
    line_pull: Force | None = Field(
        default=None, json_schema_extra=WHEN_SET,
        description="N, the maker's permitted single-line pull of the hoist rope (a lift file's reeving is checked"
        " with it unless the file gives its own)",
    )

    @model_validator(mode="after")
    def _double(self) -> "Hoist":
        if self.rigging_length is not None and not self.hook_mass > 0:
            raise ValueError(
                "hook_mass: a rigging_length makes the hook block a mass of its own on the rope; give its mass"
                f" (positive), got {self.hook_mass:g} kg"
            )
        return self


class Slew(Section):
    """The slew drive: max speed and torque, inertia, working range and ramp."""

    max_speed: SpeedDegS = Field(description="deg/s (or rpm with a unit)")
    max_torque: Torque | None = Field(
        default=None, json_schema_extra=WHEN_SET,
        description="N m at the slew drive (default: acceleration x the largest equivalent inertia at a rated"
        " load over the chart, the torque that reaches the data sheet's acceleration in every cell)",
    )
    inertia: Inertia = Field(
        default=0.0,
        description="kg m^2, slewing inertia beyond the point masses: turntable, drive reflected inertia",
    )
    working_range: tuple[AngleDeg, AngleDeg] = Field(
        default=(0.0, 360.0), description="deg, (from, to) slew angles the chart covers"
    )
    acceleration: SlewAcceleration | None = Field(
        default=None, json_schema_extra=WHEN_SET,
        description="deg/s^2, the slew controls' ramp (None: the torque limit alone)",
    )
    input_shaper: bool = Field(
        default=False, json_schema_extra=WHEN_SET,
        description="the slew drive has an input shaper the operator can switch on (the cab card offers shaped"
        " speeds only then)",
    )

    @model_validator(mode="after")
    def _range(self) -> "Slew":
        problem = working_range_problem(*self.working_range)
        if problem:
            raise ValueError(problem)
        if self.max_torque is None and self.acceleration is None:
            raise ValueError(
                "max_torque: give the slew drive's torque limit (N m), or slew.acceleration (deg/s^2, the data"
                " sheet's slew acceleration) to derive it from"
            )
        return self


def _rule(value: Any) -> Any:
    if isinstance(value, StabilityRule):
        return value
    try:
        return stability_rule(str(value))
    except CraneAdvisorError as error:
        raise ValueError(str(error)) from None


class Limits(Section):
    """The rating rule and the structural limits: turntable moment, hoist capacity, chart wind speed."""

    tipping_fraction: Fraction = Field(
        default=0.85, description="asme-b30.5: rated = fraction x tipping load (0.85 on outriggers)"
    )
    turntable_moment: Torque = Field(description="N m, allowable moment about the slew bearing")
    max_load: Mass | None = Field(
        default=None, description="kg, hoist / hook-block capacity (gross), if it caps the chart"
    )
    stability_rule: Annotated[StabilityRule, BeforeValidator(_rule)] = Field(
        default=DEFAULT_RULE, json_schema_extra=WHEN_SET,
        description="the rating rule: asme-b30.5, en-13000 or asme-b30.5-on-rubber",
    )
    chart_wind_speed: WindSpeed = Field(
        default=9.0, json_schema_extra=WHEN_SET,
        description="m/s, the 3-s gust at the boom tip the chart allows for a load of 1.2 m^2 wind area per t",
    )
    chart_wind_by_boom: list[BoomWind] = Field(
        default=[], max_length=MAX_BOOM_LENGTHS, json_schema_extra=WHEN_SET,
        description="the chart's wind speed per boom length, where the maker's differs by boom (default: one for all)",
    )
    level_tolerance: Inclination = Field(
        default=DEFAULT_LEVEL_TOLERANCE_DEG, json_schema_extra=WHEN_SET,
        description="deg, or a grade such as '1 %': how far out of level the chart holds as printed (default"
        " ASME B30.5's 1 % of grade, 0.573 deg); beyond it a lift is rated from the slope's own chart",
    )

    @model_validator(mode="after")
    def _fraction(self) -> "Limits":
        if not 0 < self.tipping_fraction <= 1:
            raise ValueError(
                f"tipping_fraction: must lie in (0, 1], got {self.tipping_fraction:g}"
            )
        rule = self.stability_rule.definition
        default = Limits.model_fields["tipping_fraction"].default
        if not rule.uses_tipping_fraction and self.tipping_fraction not in (default, rule.fixed_fraction):
            raise ValueError(
                f"tipping_fraction: {self.tipping_fraction:g} is not used by stability_rule {rule.name}, which"
                f" rates {rule.formula(self.tipping_fraction)}; remove it, or use stability_rule asme-b30.5"
            )
        return self


class Chart(Section):
    """The chart's rows, and what its ratings are checked against and count as load."""

    radii: list[Length] = Field(min_length=1, max_length=MAX_CHART_RADII, description="m, the chart's rows")
    published: PublishedChartRef | None = Field(
        default=None, json_schema_extra=WHEN_SET,
        description="the maker's published chart of record, the ceiling of every decision (a spec with"
        " configurations gives one per configuration instead)",
    )
    deductions: list[Deduction] = Field(
        default=[], max_length=MAX_DEDUCTIONS, json_schema_extra=WHEN_SET,
        description="stowed jib, auxiliary head and the like: counted as load, deducted for the net capacity",
    )


class Simulation(Section):
    """Simulation defaults: the physics time step and the settling after the slew."""

    time_step: Duration = Field(default=1 / 240, description="s, physics time step")
    settle_periods: Annotated[float, FINITE, AfterValidator(positive), PERIODS_RANGE] = Field(
        default=3.0, description="swing periods simulated after the slew stops"
    )
