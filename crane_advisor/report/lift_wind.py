"""A lift's wind in words: the one-line summary of the text output (:func:`wind_text`) and
the rows of the lift plan's wind section (:func:`wind_rows`).
"""

from __future__ import annotations

from crane_advisor.core.display import fmt_area, fmt_reaction, wind_limit_text, wind_speed_text
from crane_advisor.core.formatting import Units, UnitSystem, fmt_length
from crane_advisor.lift.outcome import Lift, WindCheck

__all__ = ["wind_text", "wind_rows"]


def wind_text(wind: WindCheck, units: UnitSystem) -> str:
    """The wind of a lift in one line: the gust at the tip (or still air), the permissible
    gust and mean for this load, and the force on the load.

    Parameters
    ----------
    wind : WindCheck
        The lift's wind check.
    units : UnitSystem
        Display units.

    Returns
    -------
    str
    """
    given = "still air" if wind.speed_m_s is None else wind_speed_text(wind.speed_m_s, units)
    if wind.mean_10m_m_s is not None:
        given += f" (from {wind_speed_text(wind.mean_10m_m_s, units, '{:g}')} mean at 10 m)"
    return (f"{given}; permitted for this load {wind_limit_text(wind.permissible_m_s, units)} at the tip"
            f" ({fmt_length(wind.tip_height_m, units)} up; a {wind_limit_text(wind.permissible_mean_m_s, units)} mean"
            f" at 10 m; chart {_chart_wind_text(wind.chart_wind_speed_m_s, units)}); force on the load"
            f" {fmt_reaction(wind.force_n, units)}")


def _chart_wind_text(m_s: float, units: UnitSystem) -> str:
    """The chart's wind speed, a limit: as given in m/s (SI), rounded down in mph (imperial)."""
    return wind_limit_text(m_s, units) if units.name == Units.IMPERIAL.value else f"{m_s:g} m/s"


def wind_rows(lift: Lift, units: UnitSystem) -> list[list[str]]:
    """The lift plan's wind section: the wind given, the load's wind area, the permissible
    wind for this load (the chart's scaled by the wind area per tonne), the force on the load
    and the verdict.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    list of list of str
    """
    w, u, r = lift.wind, units, lift.request
    given = ("still air (none given)" if w.speed_m_s is None
             else f"{wind_speed_text(w.speed_m_s, u)} 3-s gust at the boom tip ({fmt_length(w.tip_height_m, u)} up)"
             + ("" if w.mean_10m_m_s is None
                else f", from a {wind_speed_text(w.mean_10m_m_s, u, '{:g}')} 10-min mean at 10 m"))
    return [
        ["wind", given],
        ["load's wind area", f"{fmt_area(w.projected_area_m2, u)} projected"
         f" x c_w {r.drag_coefficient:g} = {fmt_area(w.resistance_area_m2, u)}"
         + (" (the chart's 1.2 m^2/t assumed)" if w.area_assumed else "")],
        ["permissible wind for this load", f"{wind_limit_text(w.permissible_m_s, u)} = chart"
         f" {_chart_wind_text(w.chart_wind_speed_m_s, u)} x sqrt(1.2 m^2/t x gross load / wind area), at most the"
         " chart's"],
        ["force on the load", f"{fmt_reaction(w.force_n, u)} (1/2 rho v^2 c_w A, EN 13000's air density) of the"
         f" gust at the load ({'-' if w.speed_at_load_m_s is None else wind_speed_text(w.speed_at_load_m_s, u)},"
         f" {fmt_length(w.load_height_m, u)} up, V(z) = [(z/10 m)^0.14 + 0.4] v), in the checks above and below,"
         " radially outward"],
        ["verdict", "-" if w.ok is None else ("ok" if w.ok else "ABOVE the permissible wind")],
    ]
