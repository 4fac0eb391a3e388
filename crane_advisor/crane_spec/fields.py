"""Field types of the crane spec: quantities with units, physical ranges and list bounds.

A bare number is in the field's unit; a string such as ``"39 ft"`` is read by the bounded
grammar of :mod:`crane_advisor.core.units` and converted with pint. Every number has a generous
physical range (``MASS_RANGE`` and its siblings), every list a length bound
(:data:`MAX_PADS`, ...): a value outside them is a typing error or hostile input, never a
crane. The sections of the spec (:mod:`crane_advisor.crane_spec.document`,
:mod:`crane_advisor.crane_spec.rigging`) are built from these types.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field
from pydantic.json_schema import JsonDict

from crane_advisor.core.errors import CraneAdvisorError
from crane_advisor.core.units import GRAVITY_RANGE_M_S2, MAX_LENGTH_M, MAX_SLEW_SPEED_DEG_S, inclination_deg, to_unit

__all__ = [
    "MAX_PADS", "MAX_BOOM_LENGTHS", "MAX_CHART_RADII", "MAX_CHART_CELLS", "MAX_NAME_LENGTH",
    "MAX_STRENGTH_POINTS", "MAX_CONFIGURATIONS", "MAX_DEDUCTIONS", "WHEN_SET", "working_range_problem",
    "MAX_SLOPE_DEG", "DEFAULT_LEVEL_TOLERANCE_DEG", "quantity_validator", "physical_range",
]


def _quantity(unit: str) -> BeforeValidator:
    def parse(value: Any) -> Any:
        if isinstance(value, bool):
            raise ValueError(f"expected a number or a quantity with a unit, got {value!r}")
        if isinstance(value, (str, int, float)):
            try:
                return to_unit(value, unit)
            except CraneAdvisorError as error:
                raise ValueError(str(error)) from None
        return value

    return BeforeValidator(parse)


def _inclination(value: Any) -> Any:
    """An inclination in deg, or as a grade in percent (:func:`~crane_advisor.core.units.inclination_deg`)."""
    if isinstance(value, bool):
        raise ValueError(f"expected a number, an angle or a grade in percent, got {value!r}")
    if isinstance(value, (str, int, float)):
        try:
            return inclination_deg(value)
        except CraneAdvisorError as error:
            raise ValueError(str(error)) from None
    return value


def positive(value: float) -> float:
    """``value`` if it is greater than 0; else ValueError.

    Parameters
    ----------
    value : float
        The field's value.

    Returns
    -------
    float
    """
    if not value > 0:
        raise ValueError(f"must be greater than 0, got {value:g}")
    return value


def non_negative(value: float) -> float:
    """``value`` if it is not negative; else ValueError.

    Parameters
    ----------
    value : float
        The field's value.

    Returns
    -------
    float
    """
    if not value >= 0:
        raise ValueError(f"must not be negative, got {value:g}")
    return value


def _within(low: float, high: float, unit: str, why: str) -> AfterValidator:
    """A physical range: a value outside it is a typing error (or hostile), never a crane."""

    def check(value: float) -> float:
        if not low <= value <= high:
            raise ValueError(f"{value:g} {unit} is outside the physical range [{low:g}, {high:g}] {unit} ({why})")
        return value

    return AfterValidator(check)


def quantity_validator(unit: str) -> BeforeValidator:
    """The validator of a quantity field in ``unit`` (a bare number in it, or text with a
    unit), for the other input files built like the spec (the lift file:
    :mod:`crane_advisor.lift.plan_file`).

    Parameters
    ----------
    unit : str
        The field's pint unit.

    Returns
    -------
    pydantic.BeforeValidator
    """
    return _quantity(unit)


def physical_range(low: float, high: float, unit: str, why: str) -> AfterValidator:
    """The validator of a field's physical range ``[low, high]`` (``why`` says why a value
    outside it is no real one).

    Parameters
    ----------
    low, high : float
        The range, in the field's ``unit``.
    unit : str
        For the message.
    why : str
        For the message.

    Returns
    -------
    pydantic.AfterValidator
    """
    return _within(low, high, unit, why)

# Physical bounds per kind of field, generous: ten to a thousand times the largest mobile
# crane (Liebherr LR 13000: about 3,000 t capacity, 2,500 t of counterweight, a 250 m boom,
# a load moment of about 1.3e9 N m). They keep absurd magnitudes (1e308 kg) out of the
# arithmetic, where they would turn into infinities and NaN in the chart and the JSON.
LENGTH_RANGE = _within(-MAX_LENGTH_M, MAX_LENGTH_M, "m", "10 km: far beyond any crane's boom, rope or footprint")
MASS_RANGE = _within(0.0, 1e7, "kg", "10,000 t: several times the heaviest mobile crane")
TORQUE_RANGE = _within(0.0, 1e10, "N m", "10 GN m: several times the largest crane's load moment")
FORCE_RANGE = _within(0.0, 1e9, "N", "1 GN: the weight of 100,000 t, far beyond any crane's load")
INERTIA_RANGE = _within(0.0, 1e13, "kg m^2", "a thousand times 10,000 t at 30 m")
ANGLE_RANGE = _within(-3600.0, 3600.0, "deg", "ten turns either way")
SPEED_RANGE = _within(0.0, MAX_SLEW_SPEED_DEG_S, "deg/s",
                      "1 rev/s: ten times a model crane, fifty times a full-size one")
GRAVITY_RANGE = _within(*GRAVITY_RANGE_M_S2, "m/s^2", "from a small moon to ten times Earth's")
DURATION_RANGE = _within(0.0, 60.0, "s", "a physics time step of a minute resolves nothing")
PERIODS_RANGE = _within(0.0, 1000.0, "periods", "a thousand swing periods of settling")
WIND_RANGE = _within(0.0, 100.0, "m/s", "100 m/s: beyond the strongest hurricane gusts")
# List lengths: a crane has 3 to 16 outrigger pads, a few boom lengths and a few dozen
# chart radii; the bounds also keep the pairwise checks (pads, radii x lengths) quick.
MAX_PADS = 64
MAX_BOOM_LENGTHS = 100
MAX_CHART_RADII = 100
MAX_CHART_CELLS = 2_500  # radii x boom lengths: about 1.5 ms a cell, so a chart stays within seconds
MAX_NAME_LENGTH = 200
MAX_STRENGTH_POINTS = 100  # radii of one boom length's strength table
MAX_CONFIGURATIONS = 50  # named riggings of one crane
MAX_DEDUCTIONS = 20  # stowed jibs, auxiliary heads and the like of one chart

#: The steepest slope the tool rates a crane on, deg (17.6 % grade): beyond it no maker
#: sets a mobile crane up, and the rigid carrier on its pads stops being the model.
MAX_SLOPE_DEG = 10.0
#: The level tolerance of a maker's chart, deg: ASME B30.5's 1 % of grade, as makers quote
#: it (``atan(0.01)`` = 0.573 deg). Within it the published chart holds as printed.
DEFAULT_LEVEL_TOLERANCE_DEG = math.degrees(math.atan(0.01))

FINITE = Field(allow_inf_nan=False, strict=False)
Coordinate = Annotated[float, _quantity("m"), FINITE, LENGTH_RANGE]
Length = Annotated[float, _quantity("m"), FINITE, AfterValidator(positive), LENGTH_RANGE]
Mass = Annotated[float, _quantity("kg"), FINITE, AfterValidator(positive), MASS_RANGE]
MassOrZero = Annotated[float, _quantity("kg"), FINITE, AfterValidator(non_negative), MASS_RANGE]
AngleDeg = Annotated[float, _quantity("deg"), FINITE, ANGLE_RANGE]
SpeedDegS = Annotated[float, _quantity("deg/s"), FINITE, AfterValidator(positive), SPEED_RANGE]
Torque = Annotated[float, _quantity("N*m"), FINITE, AfterValidator(positive), TORQUE_RANGE]
Force = Annotated[float, _quantity("N"), FINITE, AfterValidator(positive), FORCE_RANGE]
Inertia = Annotated[float, _quantity("kg*m**2"), FINITE, AfterValidator(non_negative), INERTIA_RANGE]
Acceleration = Annotated[float, _quantity("m/s**2"), FINITE, AfterValidator(positive), GRAVITY_RANGE]
Duration = Annotated[float, _quantity("s"), FINITE, AfterValidator(positive), DURATION_RANGE]
SlewAcceleration = Annotated[float, _quantity("deg/s**2"), FINITE, AfterValidator(positive),
                             _within(0.0, 3600.0, "deg/s^2", "ten turns per second squared")]
WindSpeed = Annotated[float, _quantity("m/s"), FINITE, AfterValidator(positive), WIND_RANGE]
Fraction = Annotated[float, FINITE]
Inclination = Annotated[float, BeforeValidator(_inclination), FINITE,
                        _within(0.0, MAX_SLOPE_DEG, "deg", "the steepest slope the tool rates a crane on")]
ONE_OR_LIST = BeforeValidator(lambda v: v if isinstance(v, list) else [v])


#: ``Field(json_schema_extra=WHEN_SET)``: a field added after specs were written, that enters
#: the spec's digest only when it differs from its default (:func:`~crane_advisor.crane_spec.document.spec_digest`),
#: so that a spec without it keeps the digest it always had.
WHEN_SET: JsonDict = {"digest": "when set"}


class Section(BaseModel):
    """A section of the spec: unknown keys refused, immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def working_range_problem(start: float, end: float) -> str | None:
    """What is wrong with a slew working range, or None.

    Parameters
    ----------
    start, end : float
        The range's ends, deg.

    Returns
    -------
    str or None
        The message, naming the field ``working_range``.
    """
    if not 0 < end - start <= 360:
        return f"working_range: need from < to and at most 360 deg apart, got [{start:g}, {end:g}]"
    return None
