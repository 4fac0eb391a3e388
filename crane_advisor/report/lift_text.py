"""The texts of one checked lift that the plan, the cab card and the terminal share: speed
limits rounded down (a limit is never rounded up), what set them, the shaper's rope band and
re-sets, the ground's governing pad reaction, the boom's side load.

Plain text, no PDF or drawing library: ``lift`` prints them without loading either.
"""

from __future__ import annotations

import math

from crane_advisor.core.display import fmt_pressure, fmt_reaction
from crane_advisor.core.formatting import UnitSystem, fmt_length, round_to_step
from crane_advisor.core.units import rpm_from_deg_s
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.side_load import AdviceLimit
from crane_advisor.lift.outcome import Lift, SpeedLimits

__all__ = ["speed_text", "band_text", "limit_text", "limit_outcome", "ground_text", "side_load_texts", "resets_text"]


def speed_text(deg_s: float) -> str:
    """A speed limit rounded down: '19.9 deg/s, 3.32 rpm'.

    Parameters
    ----------
    deg_s : float
        deg/s.

    Returns
    -------
    str

    Examples
    --------
    >>> speed_text(19.97)
    '19.9 deg/s, 3.32 rpm'
    """
    down = round_to_step(deg_s, 0.1, "down", strip=False)
    rpm = round_to_step(rpm_from_deg_s(deg_s), 0.01, "down", strip=False)
    return f"{down} deg/s, {rpm} rpm"


def limit_text(limits: SpeedLimits, drive_max_deg_s: float) -> str:
    """What set a recommended speed, in words: the drive max, or the outcome of the slowest
    failed slew above it (``limited_by``; only ``tipped`` is 'TIPPED'), the speed rounded down.

    Parameters
    ----------
    limits : SpeedLimits
        One command's limits.
    drive_max_deg_s : float
        The drive's max slew speed, deg/s.

    Returns
    -------
    str
    """
    rec, by = limits.recommended_deg_s, limits.limited_by
    if rec >= drive_max_deg_s:
        return "limited by: the drive max"
    words = "not recorded" if by is None else by.words
    if rec <= 0:
        return f"limited by: {words} at the slowest speed scanned"
    return f"limited by: {words} above {round_to_step(rec, 0.1, 'down', strip=False)} deg/s"


def limit_outcome(limits: SpeedLimits, drive_max_deg_s: float) -> Outcome | AdviceLimit | None:
    """The outcome that colours a recommended speed: ``ok`` at the drive max, else the one
    that set it, or the side-load limit (None: not recorded).

    Parameters
    ----------
    limits : SpeedLimits
        One command's limits.
    drive_max_deg_s : float
        The drive's max slew speed, deg/s.

    Returns
    -------
    Outcome, AdviceLimit or None
    """
    return Outcome.OK if limits.recommended_deg_s >= drive_max_deg_s else limits.limited_by


def ground_text(lift: Lift, units: UnitSystem) -> str | None:
    """The pad reaction the mats are checked with, and which governed (static, or dynamic at
    a recommended speed: :mod:`crane_advisor.lift.ground`); None without pads.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    str or None
    """
    g = lift.ground
    if g is None:
        return None
    dynamic = ("no recommended slew simulated" if g.dynamic_n is None
               else f"dynamic {fmt_reaction(g.dynamic_n, units)}, {100 * (g.dynamic_n / g.static_n - 1):+.1f} %")
    pressure = "" if g.pressure_pa is None else f", {fmt_pressure(g.pressure_pa, units)} under the mat"
    return (f"{fmt_reaction(g.reaction_n, units)} ({g.governed_by} governs; static {fmt_reaction(g.static_n, units)},"
            f" {dynamic}){pressure}")


def side_load_texts(limits: SpeedLimits, units: UnitSystem) -> tuple[str, str]:
    """The recommended slew's peak boom side load at the tip, and the limit it is held to
    (``(default)`` where the spec gives none: :mod:`crane_advisor.dynamics.side_load`).

    Parameters
    ----------
    limits : SpeedLimits
        One command's limits.
    units : UnitSystem
        Display units.

    Returns
    -------
    (str, str)
    """
    at, side = limits.at_recommended, limits.side_load_limit
    peak = "-" if at is None else fmt_reaction(at.peak_side_load_n, units)
    limit = "-" if side is None else fmt_reaction(side.newtons, units) + (" (default)" if side.default else "")
    return peak, limit


def band_text(band: tuple[float, float], units: UnitSystem) -> str:
    """A rope-length band, its ends rounded inward to 3 significant digits (the band printed
    never reaches beyond the computed one).

    Parameters
    ----------
    band : (float, float)
        Shortest and longest rope, m.
    units : UnitSystem
        Display units.

    Returns
    -------
    str

    Examples
    --------
    >>> band_text((0.54200, 0.604089), UnitSystem("si"))
    '0.542 - 0.604 m'
    """
    low, high = (units.length(x) for x in band)
    step = 10.0 ** (math.floor(math.log10(high)) - 2)
    low_r, high_r = (round_to_step(low, step, "up", strip=False), round_to_step(high, step, "down", strip=False))
    return f"{low_r} - {high_r} {units.length_unit}"


def resets_text(lift: Lift, units: UnitSystem) -> str | None:
    """The shaper's re-sets on a hoist, in words, each rope length rounded into the band it
    leaves (as :func:`band_text` rounds the band), or None when there are none.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    str or None
    """
    resets, to = lift.shaper_resets_m, lift.request.hoist_to_m
    if not resets or to is None:
        return None
    rounding = "down" if to > lift.crane.rope_length else "up"
    parts = []
    for edge, new in resets:
        value = units.length(edge)
        step = 10.0 ** (math.floor(math.log10(value)) - 2)
        parts.append(f"at {round_to_step(value, step, rounding, strip=False)} {units.length_unit}"
                     f" for {fmt_length(new, units)}")
    return f"hoisting to {fmt_length(to, units)}: re-set the shaper {', '.join(parts)}"
