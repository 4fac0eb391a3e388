"""Quantities with units: a bounded grammar for user input, pint for the units, SI inside.

Everything inside crane-advisor is SI (m, kg, s, N, rad) except where a name says
otherwise (``*_deg``, ``*_deg_s``). Users may write a bare number, read in the field's
documented unit, or a string with a unit such as ``"39 ft"`` or ``"1.1 rpm"``; a unit
of the wrong dimension is an error.

Text is read by a small grammar, never evaluated: a number (decimal or scientific,
finite, at most :data:`MAX_MAGNITUDE` in magnitude), then optionally a unit expression
of unit names joined by ``*``, ``/`` or a blank, each with an optional small integer
power (``**2`` or ``^2``, at most :data:`MAX_POWER` in magnitude), e.g. ``"2600 kN*m"``,
``"60000 kg m^2"``, ``"9.81 m/s**2"``, ``"0.5 1/s"``. Only the unit names go to pint,
one at a time. An angle is dimensionless to pint, so ``Hz``, ``1/s`` or ``percent/s``
would silently be read as rad/s where an angular speed is wanted, although ``0.1 Hz``
may well mean 0.1 rev/s (36 deg/s, not 5.7): a quantity that should carry an angle
(deg, deg/s, rpm, ...) must name one. Likewise a unit whose size differs by market is
refused, not guessed (:data:`AMBIGUOUS_UNITS`): ``ton`` is 2,000 lb in the US, 2,240 lb in
the UK and 1,000 kg elsewhere, so ``"5 ton"`` must be written ``"5 t"`` (or ``tonne``),
``"5 short_ton"`` or ``"5 long_ton"``. The pint registry is built on first use (it
costs about 0.4 s, 0.08 s from its cache), so commands given bare numbers never pay for it;
and the size pint gives a unit expression in a field's unit (a factor: pint converts a
multiplicative unit by that one product) is kept in the user's cache
(:mod:`crane_advisor.core.unit_factors`), so a later run given the same units does not import
pint at all (0.3 s).

>>> round(to_unit("39 ft", "m"), 6)
11.8872
>>> to_unit(2, "m")
2.0
>>> to_unit("2600 kN*m", "N*m")
2600000.0
>>> to_unit("9**9**9 m", "m")
Traceback (most recent call last):
...
crane_advisor.core.errors.InputError: cannot read '9**9**9 m' as a quantity with a unit: ...
>>> to_unit("0.1 Hz", "deg/s", "max_speed")
Traceback (most recent call last):
...
crane_advisor.core.errors.InputError: max_speed: '0.1 Hz' is ambiguous as an angular speed: ...
>>> to_unit("5 ton", "kg", "--load")
Traceback (most recent call last):
...
crane_advisor.core.errors.InputError: --load: '5 ton' is ambiguous: a ton is 2,000 lb (907.2 kg) in the US, ...
>>> round(to_unit("5 short_ton", "kg"), 4), to_unit("5 t", "kg")
(4535.9237, 5000.0)
>>> rpm_from_deg_s(33.0)
5.5
"""

from __future__ import annotations

import math
import re
from functools import cache
from typing import TYPE_CHECKING, Any

from crane_advisor.core.errors import InputError
from crane_advisor.core.unit_factors import save_factors, saved_factors
from crane_advisor.core.user_cache import default_cache_dir, homeless

if TYPE_CHECKING:
    import pint

__all__ = [
    "registry",
    "to_unit",
    "parse_quantity",
    "FT",
    "LB",
    "LBF",
    "DEG_S_PER_RPM",
    "MAX_MAGNITUDE",
    "MAX_POWER",
    "MAX_TEXT_LENGTH",
    "MAX_LENGTH_M",
    "GRAVITY_RANGE_M_S2",
    "MAX_SLEW_SPEED_DEG_S",
    "MIN_LOAD_KG",
    "AMBIGUOUS_UNITS",
    "rpm_from_deg_s",
    "inclination_deg",
]

FT = 0.3048  # m per international foot
LB = 0.45359237  # kg per avoirdupois pound
LBF = LB * 9.80665  # N per pound-force
DEG_S_PER_RPM = 6.0  # 1 rev/min = 360 deg / 60 s

#: Largest |number| written in a quantity's text. Above every physical bound of a spec
#: field (spec.py: masses 1e7 kg, torques 1e10 N m, inertias 1e13 kg m^2), so a field's
#: own bound is what a user meets; it only keeps absurd magnitudes out of the arithmetic.
MAX_MAGNITUDE = 1e15
#: Largest |power| of a unit in a quantity's text: m**3 is the most any quantity here needs.
MAX_POWER = 3
#: Longest quantity text, characters ("60000 kg*m**2" is 13), and most unit names in it.
MAX_TEXT_LENGTH = 100
_MAX_FACTORS = 6

#: Physical ranges shared by the spec's validation and the library's checks. A length (boom,
#: rope, footprint) beyond 10 km is no crane's; gravity from a small moon (0.1 m/s^2) to ten
#: times Earth's; a slew speed above 1 rev/s (360 deg/s: ten times a model crane's, fifty
#: times a full-size one's). Beyond them the arithmetic only produces infinities and NaN.
MAX_LENGTH_M = 1e4
GRAVITY_RANGE_M_S2 = (0.1, 100.0)
MAX_SLEW_SPEED_DEG_S = 360.0
#: The lightest payload a lift is checked with, kg (1 g): below it the number is a slip (a
#: unit left out or wrong), not a load; the lab crane's lightest rated load is 0.17 kg.
MIN_LOAD_KG = 1e-3

#: Units whose size differs by market, refused rather than guessed (pint's own reading is
#: the US one), by pint's name of the unit: why, and what to write instead. A name with
#: ``short`` in it (``short_ton``, ``short_hundredweight``, ``short_ton_force``) is explicit.
AMBIGUOUS_UNITS = {
    "ton": "a ton is 2,000 lb (907.2 kg) in the US, 2,240 lb (1,016 kg) in the UK and 1,000 kg in most of the"
           " world; write t or tonne for 1,000 kg, short_ton for 2,000 lb or long_ton for 2,240 lb",
    "hundredweight": "a hundredweight (cwt) is 100 lb (45.36 kg) in the US and 112 lb (50.80 kg) in the UK; write"
                     " short_hundredweight or long_hundredweight, or the mass in kg, t or lb",
    "quarter": "a quarter is 25 lb (11.34 kg) in the US and 28 lb (12.70 kg) in the UK; write the mass in kg, t or"
               " lb",
    "force_ton": "a ton-force is the weight of 2,000 lb (8.896 kN) in the US, of 2,240 lb (9.964 kN) in the UK and"
                 " of 1,000 kg (9.807 kN) elsewhere; write tf for a tonne-force (1,000 kgf), short_ton_force,"
                 " long_ton_force, or kN",
}

_NUMBER = re.compile(r"\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)")
_TOKEN = re.compile(
    r"(?P<blank>\s+)|(?P<power>(?:\*\*|\^)\s*\(?\s*(?P<exp>[+-]?\d+)\s*\)?)|(?P<op>[*/])"
    r"|(?P<one>1(?=\s*/))|(?P<name>[^\W\d]\w*)"
)
_NOT_FINITE = re.compile(r"\s*[+-]?(nan|inf|infinity)\b", re.IGNORECASE)
_NUMBER_POWER = re.compile(r"\s*(\*\*|\^)")
#: A fraction right after the number: ``1/240`` (a slash, then a number, not a unit).
_FRACTION = re.compile(r"\s*/\s*(\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)(?![\w.])")
# What to write instead of an angle-less unit, by (radian power, second power) of the target.
_ANGLE_KINDS = {
    (1, 0): ("an angle", "", "deg or rad"),
    (1, -1): ("an angular speed", " (0.1 Hz is 5.7 deg/s as rad/s, 36 deg/s as rev/s)", "deg/s, rad/s or rpm"),
    (1, -2): ("an angular acceleration", "", "deg/s^2 or rad/s^2"),
}


def rpm_from_deg_s(deg_s: float) -> float:
    """A slew speed in rev/min from deg/s (1 rpm = 360 deg / 60 s = 6 deg/s).

    Parameters
    ----------
    deg_s : float
        Slew speed, deg/s.

    Returns
    -------
    float
        The same speed, rpm.
    """
    return deg_s / DEG_S_PER_RPM


#: A grade in percent: a number, then ``%``.
_GRADE = re.compile(r"\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*%\s*$")


def inclination_deg(value: object, what: str | None = None) -> float:
    """An inclination from horizontal in deg: a number (deg), an angle with a unit
    (``"0.5 deg"``, ``"10 mrad"``), or a grade in percent of rise over run (``"1 %"``:
    ``atan(0.01)`` = 0.573 deg, the way makers quote a level tolerance).

    Parameters
    ----------
    value : float or str
        The inclination.
    what : str, optional
        The field or option name that error messages start with.

    Returns
    -------
    float
        deg.

    Raises
    ------
    InputError
        For what :func:`to_unit` refuses, or a grade that is not a finite number.

    Examples
    --------
    >>> round(inclination_deg("1 %"), 4), inclination_deg(0.5), round(inclination_deg("17.45 mrad"), 3)
    (0.5729, 0.5, 1.0)
    """
    if isinstance(value, str):
        grade = _GRADE.match(value)
        if grade is not None:
            percent = float(grade.group(1))
            if not abs(percent) <= MAX_MAGNITUDE:
                raise InputError(f"{what + ': ' if what else ''}{value.strip()!r} is too large a grade")
            return math.degrees(math.atan(percent / 100.0))
    return to_unit(value, "deg", what)


@cache
def registry() -> "pint.UnitRegistry":
    """The shared pint unit registry, built on first use: from pint's own cache of its parsed
    definitions in the user's cache folder (``pint/`` in
    :func:`~crane_advisor.core.user_cache.default_cache_dir`; 0.08 s instead of 0.4 s), or
    without it where that folder cannot be used.

    Returns
    -------
    pint.UnitRegistry
    """
    import pint

    folder = default_cache_dir()
    if not homeless(folder):  # no home directory: no cache
        try:
            return pint.UnitRegistry(cache_folder=folder / "pint")
        except Exception:  # a folder that cannot be written, a file that another process is writing
            pass
    return pint.UnitRegistry()


def to_unit(value: object, unit: str, what: str | None = None) -> float:
    """Return ``value`` as a float in ``unit``.

    Parameters
    ----------
    value : float or str
        A number (already in ``unit``) or a string such as ``"39 ft"`` (the grammar of
        the module docstring).
    unit : str
        The pint unit wanted, e.g. ``"m"`` or ``"deg/s"`` (trusted: written in the code).
    what : str, optional
        The field or option name that error messages start with.

    Returns
    -------
    float
        The magnitude in ``unit``.

    Raises
    ------
    InputError
        For text the grammar does not read, a number beyond :data:`MAX_MAGNITUDE`, an
        unknown unit, a unit of the wrong dimension, one that names no angle where an
        angle is wanted (``Hz`` for an angular speed), NaN or infinity.
    """
    try:
        return _to_unit(value, unit)
    except InputError as error:
        raise InputError(f"{what}: {error}" if what else str(error)) from None


def _to_unit(value: object, unit: str) -> float:
    if isinstance(value, bool):
        raise InputError(f"expected a number or a quantity with a unit, got {value!r}")
    if isinstance(value, int):
        if abs(value) > MAX_MAGNITUDE:  # also keeps float() from overflowing on a huge integer
            raise InputError(f"{_short(value)} is too large: at most {MAX_MAGNITUDE:g} in magnitude")
        number = float(value)
    elif isinstance(value, float):
        number = value
    elif isinstance(value, str):
        number = _parse_text(value, unit)
    else:
        raise InputError(f"expected a number or a quantity with a unit, got {type(value).__name__}")
    if not math.isfinite(number):
        raise InputError(f"must be a finite number, got {_short(value)}")
    return number


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}...{text[-8:]} ({len(text)} characters)"


def parse_quantity(text: str) -> tuple[float, list[tuple[str, int]]]:
    """Read a quantity's text with the module's grammar, without pint.

    Parameters
    ----------
    text : str
        E.g. ``"2600 kN*m"``.

    Returns
    -------
    number : float
        The number, in the unit that follows.
    factors : list of (str, int)
        Unit names and their powers (``/`` makes a power negative); empty for a bare
        number (read in the field's own unit).

    Raises
    ------
    InputError
        Naming what was not understood.

    Examples
    --------
    >>> parse_quantity("60000 kg m^2")
    (60000.0, [('kg', 1), ('m', 2)])
    >>> parse_quantity("9.81 m/s**2")
    (9.81, [('m', 1), ('s', -2)])
    >>> parse_quantity("0.5 1/s")
    (0.5, [('s', -1)])
    >>> parse_quantity("1/240 s")  # a fraction: the number divided by the one after the slash
    (0.004166666666666667, [('s', 1)])
    """
    if not isinstance(text, str):
        raise InputError(f"expected text, got {type(text).__name__}")
    if len(text) > MAX_TEXT_LENGTH:
        raise InputError(f"{_short(text)} is too long for a quantity (at most {MAX_TEXT_LENGTH} characters)")

    def refuse(reason: str) -> InputError:
        return InputError(f"cannot read {text!r} as a quantity with a unit: {reason}")

    if _NOT_FINITE.match(text):
        raise InputError(f"must be a finite number, got {text!r}")
    match = _NUMBER.match(text)
    if match is None:
        raise refuse("expected a number first (e.g. '12.5' or '2.5e3'), then a unit such as 'm', 'ft' or 'rpm'")
    number = float(match.group(1))
    end = match.end()
    fraction = _FRACTION.match(text, end)
    if fraction is not None:
        denominator = float(fraction.group(1))
        if not denominator > 0:
            raise refuse("the fraction's denominator must be a positive number")
        number, end = number / denominator, fraction.end()
    if _NUMBER_POWER.match(text, end):
        raise refuse("a power of the number is not read: write it in scientific notation, e.g. 2.5e3")
    if not abs(number) <= MAX_MAGNITUDE:
        raise InputError(f"{text.strip()!r} is too large: the number must be at most {MAX_MAGNITUDE:g} in magnitude")
    factors = _unit_factors(text, end, refuse)
    return number, factors


def _unit_factors(text: str, pos: int, refuse: Any) -> list[tuple[str, int]]:
    rest = text[pos:].strip()
    rest = re.sub(r"^1\s*(?=/)", "", rest)  # '1/s' is '/s'
    factors: list[tuple[str, int]] = []
    sign, expect_name, powered = 1, True, False
    i = 0
    while i < len(rest):
        token = _TOKEN.match(rest, i)
        if token is None or token.lastgroup == "one":
            raise refuse(f"did not understand {rest[i:]!r} (a unit is names such as kN, m, s joined by *, / or a"
                         f" blank, each with a whole power up to {MAX_POWER}: 'kN*m', 'kg m^2', 'm/s**2')")
        kind, piece = token.lastgroup, token.group(0)
        i = token.end()
        if kind == "blank":
            continue
        if kind == "name":
            factors.append((piece, sign))
            if len(factors) > _MAX_FACTORS:
                raise refuse(f"more than {_MAX_FACTORS} unit names")
            sign, expect_name, powered = 1, False, False
        elif kind == "op":
            if expect_name and not (piece == "/" and not factors):
                raise refuse(f"expected a unit name before {rest[token.start():]!r}")
            sign, expect_name = (-1 if piece == "/" else 1), True
        else:  # a power
            if expect_name or powered:
                raise refuse(f"did not understand {rest[token.start():]!r}: a power follows a unit name, once")
            exponent = int(token.group("exp"))
            name, power = factors[-1]
            if not 0 < abs(exponent) <= MAX_POWER:
                raise refuse(f"the power {piece!r} is not a whole number from -{MAX_POWER} to {MAX_POWER} (not 0)")
            factors[-1], powered = (name, power * exponent), True
    if expect_name and factors:
        raise refuse("a unit name is missing after the last operator")
    if expect_name and rest:
        raise refuse(f"expected a unit name in {rest!r}")
    return factors


def _refuse_ambiguous(ureg: Any, text: str, name: str) -> None:
    """Raise InputError if ``name`` is (a multiple of) a unit of :data:`AMBIGUOUS_UNITS`."""
    if "short" in name.lower():
        return
    try:
        readings = ureg.parse_unit_name(name)
    except Exception:  # pint's own error for a name it cannot read: the caller says "unknown unit"
        return
    for _, base, _ in readings:
        if base in AMBIGUOUS_UNITS:
            raise InputError(f"{text!r} is ambiguous: {AMBIGUOUS_UNITS[base]}")


def _parse_text(text: str, unit: str) -> float:
    number, factors = parse_quantity(text)
    if not factors:
        return number  # a bare number written as text is in the field's unit: no pint
    key = f"{' '.join(f'{name}^{power}' for name, power in factors)} -> {unit}"
    saved = saved_factors()
    factor = saved.get(key)
    if factor is None:
        factor = _pint_factor(text, factors, unit)
        saved[key] = factor
        save_factors(saved)
    return number * factor  # pint's own conversion of a multiplicative unit, bit for bit


def _pint_factor(text: str, factors: list[tuple[str, int]], unit: str) -> float:
    """The size of one of ``factors`` in ``unit`` by pint, or InputError (``text`` names the input)."""
    import pint

    ureg: Any = registry()
    source: Any = ureg.dimensionless
    for name, power in factors:
        _refuse_ambiguous(ureg, text, name)
        try:
            source = source * ureg.Unit(name) ** power
        except Exception:  # pint raises several unrelated types for a name it does not know
            raise InputError(f"cannot read {text!r} as a quantity with a unit: unknown unit {name!r}") from None
    target: Any = ureg.Unit(unit)
    try:
        value = float(ureg.Quantity(1.0, source).to(target).magnitude)
    except pint.DimensionalityError:
        raise InputError(
            f"{text!r} has the wrong dimension: expected a quantity convertible to {unit} ({target.dimensionality})"
        ) from None
    except Exception:  # offset units (degC) and the like
        raise InputError(f"cannot read {text!r} as a quantity convertible to {unit}") from None
    angle = dict(ureg.get_root_units(source / target)[1]._units).get("radian", 0)
    if angle:
        root = dict(ureg.get_root_units(target)[1]._units)
        kind = _ANGLE_KINDS.get((root.get("radian", 0), root.get("second", 0)))
        if kind is None or angle > 0:
            raise InputError(f"{text!r} has the wrong dimension: its unit and {unit} differ by an angle")
        what, example, use = kind
        raise InputError(
            f"{text!r} is ambiguous as {what}: its unit names no angle, so it could count radians or"
            f" revolutions{example}; use {use}"
        )
    return value
