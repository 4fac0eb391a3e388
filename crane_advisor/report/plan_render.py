"""The lift file's checks (:mod:`crane_advisor.lift.plan_check`) in words and as JSON data: the
reasons they refuse a lift with, the rows of the text output, and the JSON keys ``critical``,
``pick``, ``set``, ``clearances``, ``rigging`` and ``reeving``.
"""

from __future__ import annotations

from typing import Any

from crane_advisor.core.display import fmt_force
from crane_advisor.core.formatting import UnitSystem, fmt_length, fmt_mass
from crane_advisor.lift.outcome import Lift
from crane_advisor.lift.path import PathEnd, boom_angle_deg
from crane_advisor.lift.plan_check import PlanChecks
from crane_advisor.lift.request import Finding, Reason

__all__ = ["PLAN_REASONS", "plan_finding_text", "plan_json", "plan_rows"]

#: The reasons the lift file's checks give.
PLAN_REASONS = frozenset({Reason.SLING_ANGLE, Reason.SLING_OVERLOAD, Reason.REEVING, Reason.CLEARANCE,
                          Reason.POWER_LINE})


def plan_finding_text(finding: Finding, units: UnitSystem | None = None) -> str:
    """One of :data:`PLAN_REASONS` in words, numbers in ``units`` (default SI).

    Parameters
    ----------
    finding : Finding
        The reason.
    units : UnitSystem, optional
        Display units.

    Returns
    -------
    str

    Examples
    --------
    >>> plan_finding_text(Finding(Reason.REEVING, {"weight_n": 200e3, "line_pull_n": 55e3, "parts_needed": 4,
    ...                                            "parts_reeved": 3}))
    'the hoist needs 4 parts of line for 200 kN at 55.0 kN single-line pull; 3 are reeved'
    """
    u = units or UnitSystem()
    v = finding.values
    if finding.code is Reason.SLING_ANGLE:
        return (f"sling leg {v['leg']} is at {v['angle_deg']:.1f} deg from horizontal, below the {v['limit_deg']:g} deg"
                " allowed")
    if finding.code is Reason.SLING_OVERLOAD:
        return (f"sling leg {v['leg']} carries {fmt_force(v['tension_n'], u)}, above its working load limit of"
                f" {fmt_force(v['wll_n'], u)} at {v['angle_deg']:.1f} deg")
    if finding.code is Reason.REEVING:
        return (f"the hoist needs {v['parts_needed']} parts of line for {fmt_force(v['weight_n'], u)} at"
                f" {fmt_force(v['line_pull_n'], u)} single-line pull; {v['parts_reeved']} are reeved")
    what = "power line " if finding.code is Reason.POWER_LINE else ""
    need = "its approach distance" if finding.code is Reason.POWER_LINE else "the minimum clearance"
    return (f"the {v['part']} comes within {fmt_length(round(v['clearance_m'], 2), u)} of {what}{v['obstacle']} at"
            f" slew {v['slew_deg']:.0f} deg; {need} is {fmt_length(round(v['required_m'], 3), u)}")


def _end_json(end: PathEnd) -> dict[str, Any]:
    return {"radius_m": end.radius_m, "slew_deg": end.slew_deg, "hook_height_m": end.hook_height_m,
            "boom_angle_deg": end.boom_angle_deg, "tip_height_m": end.tip_height_m, "rated_load_kg": end.rated_kg,
            "utilisation": end.utilisation}


def plan_json(lift: Lift, checks: PlanChecks) -> dict[str, Any]:
    """The plan checks' JSON keys (SI, units in the names), added to the lift's.

    Parameters
    ----------
    lift : Lift
        The checked lift (for a lift given on the command line: its radius and sector).
    checks : PlanChecks
        The plan checks.

    Returns
    -------
    dict
    """
    path = checks.path
    if path is None:  # one radius: the pick and the set are the sector's ends, hook heights not given
        r = lift.request
        angle = boom_angle_deg(lift.crane, r.boom_length_m, r.radius_m)
        ends = [{"radius_m": r.radius_m, "slew_deg": slew, "hook_height_m": None, "boom_angle_deg": angle,
                 "tip_height_m": lift.wind.tip_height_m, "rated_load_kg": lift.rated_kg,
                 "utilisation": lift.utilisation} for slew in (r.start_deg, r.end_deg)]
    else:
        ends = [_end_json(path.pick), _end_json(path.set)]
    slings = checks.slings
    reeving = checks.reeving
    return {
        "critical": bool(checks.critical),
        "critical_reasons": checks.critical,
        "pick": ends[0],
        "set": ends[1],
        "path": None if path is None else {"governing_radius_m": path.governing_radius_m,
                                           "governing_rated_load_kg": path.governing_rated_kg,
                                           "utilisation": path.utilisation, "travel_height_m": path.travel_height_m},
        "clearances": [{"obstacle": c.obstacle, "kind": c.kind, "clearance_m": c.clearance_m,
                        "required_m": c.required_m, "ok": c.ok, "part": c.part, "slew_deg": c.slew_deg,
                        "radius_m": c.radius_m} for c in checks.clearances],
        "rigging": {"weight_kg": lift.request.rigging_kg,
                    "legs": [] if slings is None else [{"angle_deg": leg.angle_deg, "tension_n": leg.tension_n,
                                                        "wll_n": leg.wll_n, "ok": leg.ok} for leg in slings.legs],
                    "legs_carrying": None if slings is None else slings.carrying,
                    "tilt_deg": None if slings is None else slings.tilt_deg},
        "reeving": None if reeving is None else {"line_pull_n": reeving.line_pull_n,
                                                 "parts_needed": reeving.parts_needed,
                                                 "parts_reeved": reeving.parts_reeved, "ok": reeving.ok},
    }


def _end_text(end: PathEnd, u: UnitSystem) -> str:
    used = "not rated" if end.utilisation is None else f"{100 * end.utilisation:.0f} % of {fmt_mass(end.rated_kg, u)}"
    return (f"radius {fmt_length(end.radius_m, u)}, slew {end.slew_deg:g} deg, boom at {end.boom_angle_deg:.1f} deg,"
            f" tip {fmt_length(round(end.tip_height_m, 2), u)} up, hook at {fmt_length(end.hook_height_m, u)}: {used}")


def plan_rows(checks: PlanChecks, u: UnitSystem) -> list[tuple[str, str]]:
    """The rows of the text output's "Lift file" table: critical, pick, set, the governing
    cell, each clearance, each sling leg, the reeving; every number with its unit.

    Parameters
    ----------
    checks : PlanChecks
        The plan checks.
    u : UnitSystem
        Display units.

    Returns
    -------
    list of (str, str)
    """
    rows = [("critical lift", "yes: " + ", ".join(checks.critical) if checks.critical else "no")]
    path = checks.path
    if path is not None:
        rows += [("pick", _end_text(path.pick, u)), ("set", _end_text(path.set, u))]
        governing = ("not rated" if path.governing_rated_kg is None or path.utilisation is None else
                     f"{fmt_mass(path.governing_rated_kg, u)} at {fmt_length(path.governing_radius_m, u)}"
                     f" ({100 * path.utilisation:.0f} %)")
        rows += [("governing on the path", governing),
                 ("hook during the slew", f"at {fmt_length(path.travel_height_m, u)}")]
    for c in checks.clearances:
        need = "approach distance" if c.kind == "power_line" else "minimum"
        rows.append((f"clearance to {c.obstacle}",
                     f"{fmt_length(round(c.clearance_m, 2), u)} ({c.part} at slew {c.slew_deg:.0f} deg);"
                     f" {need} {fmt_length(round(c.required_m, 3), u)}: {'ok' if c.ok else 'TOO CLOSE'}"))
    if checks.slings is not None:
        for i, leg in enumerate(checks.slings.legs, 1):
            rows.append((f"sling leg {i}", f"{leg.angle_deg:.1f} deg from horizontal, {fmt_force(leg.tension_n, u)}"
                         f" of WLL {fmt_force(leg.wll_n, u)}: {'ok' if leg.ok else 'OVER WLL'}"))
        if abs(checks.slings.tilt_deg) > 0.05:
            rows.append(("load tilt as it hangs", f"{checks.slings.tilt_deg:.1f} deg"))
    if checks.reeving is not None:
        r = checks.reeving
        parts = "1 part" if r.parts_needed == 1 else f"{r.parts_needed} parts"
        rows.append(("reeving", f"{parts} needed at {fmt_force(r.line_pull_n, u)} single-line pull,"
                     f" {r.parts_reeved} reeved: {'ok' if r.ok else 'TOO FEW'}"))
    return rows
