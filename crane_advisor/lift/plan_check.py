"""The checks a lift file adds to the lift's: the path from pick to set
(:mod:`crane_advisor.lift.path`), the clearances (:mod:`crane_advisor.lift.clearance`), the
slings and the reeving (:mod:`crane_advisor.lift.rigging`), and whether the lift is a
critical one.

The lift's own check (:func:`~crane_advisor.lift.check.check_lift`: chart, pads, wind, slews)
runs at the path's governing radius over the slew sector from the pick to the set; its
refusals and these are one list.

**Critical lift** (ASME P30.1's critical lift, as the issue states it): a utilisation of
at least :data:`CRITICAL_UTILISATION` anywhere on the path, a load over people, a power line
near the work (one the lift file lists), or a tandem lift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from crane_advisor.core.errors import InputError
from crane_advisor.lift.clearance import Clearance, LoadShape, check_hook_heights, clearances
from crane_advisor.lift.outcome import Lift
from crane_advisor.lift.path import LiftPath, lift_path
from crane_advisor.lift.plan_file import LiftFile
from crane_advisor.lift.request import Finding, Note, Reason
from crane_advisor.lift.rigging import (
    REFUSE_ANGLE_DEG,
    WARN_ANGLE_DEG,
    ReevingCheck,
    SlingCheck,
    reeving_check,
    symmetric_legs,
    two_leg_bridle,
)
from crane_advisor.statics.crane import Crane

__all__ = ["CRITICAL_UTILISATION", "PlanChecks", "plan_path", "plan_checks", "lift_checks", "with_plan",
           "critical_reasons", "rigging_height", "slew_rope"]

#: Utilisation from which a lift is critical.
CRITICAL_UTILISATION = 0.75


@dataclass(frozen=True)
class PlanChecks:
    """What the lift file's checks found.

    Attributes
    ----------
    path : LiftPath or None
        Pick to set (None: the lift was given as one radius on the command line).
    clearances : list of Clearance
    slings : SlingCheck or None
        None: no legs given.
    reeving : ReevingCheck or None
        None: no reeving given.
    critical : list of str
        Why the lift is critical, in words (empty: it is not).
    findings : list of Finding
        The refusals these checks add.
    notes : list of Note
        Their warnings.
    rope_m : float or None
        The rope of the slews from the file's heights (:func:`slew_rope`; None: the rope is
        given, or the lift was given on the command line).
    """

    path: LiftPath | None
    clearances: list[Clearance]
    slings: SlingCheck | None
    reeving: ReevingCheck | None
    critical: list[str]
    findings: list[Finding]
    notes: list[Note]
    rope_m: float | None = None


def plan_path(crane: Crane, plan: LiftFile) -> LiftPath:
    """The lift file's path, rated, its hook heights checked against the boom tip.

    Parameters
    ----------
    crane : Crane
        The crane in its configuration, on its slope.
    plan : LiftFile
        The lift file, options applied.

    Returns
    -------
    LiftPath
    """
    hanging = plan.load.weight + plan.rigging.weight + crane.hook_mass
    path = lift_path(crane, plan.crane.boom_length, (plan.pick.radius, plan.pick.slew, plan.pick.hook_height),
                     (plan.set.radius, plan.set.slew, plan.set.hook_height), hanging + crane.deductions_kg,
                     plan.travel_height)
    check_hook_heights(crane, plan.crane.boom_length, path)
    return path


def rigging_height(plan: LiftFile, slings: SlingCheck | None) -> float:
    """The hook's height above the load's top, m: given (``rigging.height``), from a bridle's
    geometry, from the legs' angle with the attachments at the load's ends
    (``l/2 tan a``), or 0 without legs.

    Parameters
    ----------
    plan : LiftFile
        The lift file.
    slings : SlingCheck or None
        The legs as checked.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For vertical legs (under a spreader) without ``rigging.height``.
    """
    rigging = plan.rigging
    if rigging.height is not None:
        return rigging.height
    if slings is None:
        return 0.0
    if slings.height_m is not None:
        return slings.height_m
    angle = slings.legs[0].angle_deg
    if angle >= 90:
        raise InputError("rigging.height: give the hook's height above the load for vertical legs (a spreader)")
    return plan.load.dimensions[0] / 2 * math.tan(math.radians(angle))


def plan_checks(crane: Crane, plan: LiftFile, path: LiftPath) -> PlanChecks:
    """The slings, the reeving, the clearances and the critical-lift reasons of a lift file.

    Parameters
    ----------
    crane : Crane
        The crane.
    plan : LiftFile
        The lift file, options applied.
    path : LiftPath
        Its path (:func:`plan_path`).

    Returns
    -------
    PlanChecks
    """
    g = crane.gravity
    slung = (plan.load.weight + plan.rigging.weight) * g  # the legs carry the load; the rigging's weight too
    legs = plan.rigging.legs
    slings = None
    if legs and legs[0].angle is not None:
        slings = symmetric_legs(slung, legs[0].angle, [leg.wll * g for leg in legs], plan.rigging.equalised)
    elif legs:
        a, b = legs
        assert a.attach is not None and b.attach is not None and a.length is not None and b.length is not None
        try:
            slings = two_leg_bridle(slung, (a.attach, b.attach), (a.length, b.length), (a.wll * g, b.wll * g),
                                    plan.load.cog_m)
        except ValueError as error:
            raise InputError(f"rigging.legs: {error}") from None
    findings: list[Finding] = []
    notes: list[Note] = []
    for i, leg in enumerate(slings.legs if slings is not None else ()):
        values = {"leg": i + 1, "angle_deg": leg.angle_deg, "tension_n": leg.tension_n, "wll_n": leg.wll_n}
        if leg.angle_deg < REFUSE_ANGLE_DEG:
            findings.append(Finding(Reason.SLING_ANGLE, {**values, "limit_deg": REFUSE_ANGLE_DEG}))
        elif leg.angle_deg < WARN_ANGLE_DEG:
            factor = 1 / math.sin(math.radians(leg.angle_deg))
            notes.append(Note.text(f"sling leg {i + 1} at {leg.angle_deg:.1f} deg from horizontal, below"
                                   f" {WARN_ANGLE_DEG:g} deg: its tension is {factor:.2f} times its share of the"
                                   " weight"))
        if not leg.ok:
            findings.append(Finding(Reason.SLING_OVERLOAD, values))
    reeving = None
    if plan.reeving is not None:
        hanging = (plan.load.weight + plan.rigging.weight + crane.hook_mass) * g
        pull = plan.reeving.line_pull if plan.reeving.line_pull is not None else crane.spec.hoist.line_pull
        if pull is None:
            raise InputError("reeving.line_pull: give the permitted single-line pull (the spec gives no"
                             " hoist.line_pull)")
        reeving = reeving_check(hanging, pull, plan.reeving.parts)
        if not reeving.ok:
            findings.append(Finding(Reason.REEVING, {"weight_n": hanging, "line_pull_n": reeving.line_pull_n,
                                                     "parts_needed": reeving.parts_needed,
                                                     "parts_reeved": reeving.parts_reeved}))
    else:
        notes.append(Note.text("no reeving given: the parts of line are not checked"))
    length, width, height = plan.load.dimensions
    shape = LoadShape(math.hypot(length, width) / 2, height, rigging_height(plan, slings))
    for end, name in ((path.pick, "pick"), (path.set, "set")):
        bottom = end.hook_height_m - shape.rigging_m - height
        if bottom < 0:
            raise InputError(f"{name}.hook_height: with the hook at {end.hook_height_m:g} m the load's bottom would be"
                             f" {-bottom:.2f} m below ground ({shape.rigging_m:.2f} m of rigging, the load"
                             f" {height:g} m high)")
    reach = max(path.pick.radius_m, path.set.radius_m)
    if path.governing_radius_m < reach:
        notes.append(Note.text(f"the smallest rating on the path is at {path.governing_radius_m:g} m, where the pads"
                               f" and slews are checked; the path reaches {reach:g} m, where the chart rates more"))
    found = clearances(crane, plan.crane.boom_length, path, shape, plan.obstacles.boxes, plan.obstacles.power_lines,
                       plan.obstacles.min_clearance)
    for c in found:
        if not c.ok:
            code = Reason.POWER_LINE if c.kind == "power_line" else Reason.CLEARANCE
            findings.append(Finding(code, {"obstacle": c.obstacle, "clearance_m": c.clearance_m,
                                           "required_m": c.required_m, "part": c.part, "slew_deg": c.slew_deg}))
    critical = critical_reasons(path.utilisation, plan.job.over_people, bool(plan.obstacles.power_lines),
                                plan.job.tandem)
    if plan.job.tandem:
        notes.append(Note.text("a tandem lift: the load's share on each crane is not checked here"))
    rope = None
    if plan.crane.rope is None:
        rope = slew_rope(crane, plan.crane.boom_length, path, shape.rigging_m - plan.load.cog_m[1])
        notes.append(Note.text(f"the slews on a {rope:.2f} m rope: from the boom tip at {path.governing_radius_m:g} m"
                               f" to the load's centre of gravity, the hook at the travel height"
                               f" {path.travel_height_m:g} m"))
    return PlanChecks(path, found, slings, reeving, critical, findings, notes, rope)


def slew_rope(crane: Crane, boom_length_m: float, path: LiftPath, below_hook_m: float) -> float:
    """The rope the slews are simulated with, from the lift file's heights: boom tip (at the
    governing radius) to the hook at the travel height, plus the hook to the load's centre of
    gravity when the spec's rope ends at the payload (no ``hoist.rigging_length``; with one,
    the spec's rope ends at the hook block and the rigging length is the spec's).

    Parameters
    ----------
    crane : Crane
        The crane.
    boom_length_m : float
        m.
    path : LiftPath
        The path.
    below_hook_m : float
        The load's centre of gravity below the hook, m.

    Returns
    -------
    float
        m.
    """
    to_hook = crane.tip_height(boom_length_m, path.governing_radius_m) - path.travel_height_m
    return to_hook if crane.rigging_length is not None else to_hook + below_hook_m


def lift_checks(lift: Lift) -> PlanChecks:
    """The plan checks of a lift given on the command line (one radius, no lift file): the
    critical-lift reasons from its utilisation alone.

    Parameters
    ----------
    lift : Lift
        The checked lift.

    Returns
    -------
    PlanChecks
    """
    return PlanChecks(None, [], None, None, critical_reasons(lift.utilisation, False, False, False), [], [])


def critical_reasons(utilisation: float | None, over_people: bool, power_lines: bool, tandem: bool) -> list[str]:
    """Why a lift is critical (module docstring), in words.

    Parameters
    ----------
    utilisation : float or None
        The largest on the path (None: not rated, and so critical).
    over_people, power_lines, tandem : bool
        The load passes over people; the lift file lists power lines; a tandem lift.

    Returns
    -------
    list of str

    Examples
    --------
    >>> critical_reasons(0.8, False, True, False)
    ['utilisation 80 % (75 % or more)', 'near power lines']
    >>> critical_reasons(0.7499, False, False, False), critical_reasons(0.7599, False, False, False)
    ([], ['utilisation 75 % (75 % or more)'])
    """
    reasons = []
    if utilisation is None:  # not rated here (the lift is refused): not known to be below
        reasons.append("the load is not rated here: its utilisation is unknown")
    elif utilisation >= CRITICAL_UTILISATION:  # rounded down: 74.6 % is not printed as 75 %
        reasons.append(f"utilisation {math.floor(100 * utilisation):.0f} % ({100 * CRITICAL_UTILISATION:.0f} % or"
                       " more)")
    if over_people:
        reasons.append("over people")
    if power_lines:
        reasons.append("near power lines")
    if tandem:
        reasons.append("a tandem lift")
    return reasons


def with_plan(lift: Lift, checks: PlanChecks) -> Lift:
    """The lift with the plan checks' refusals and notes added to its own.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    checks : PlanChecks
        The plan's checks.

    Returns
    -------
    Lift
    """
    return replace(lift, reasons=[*lift.reasons, *checks.findings], notes=[*lift.notes, *checks.notes])
