"""A checked lift in words and as JSON data: every sentence a lift's refusal is told in, and
the lift's JSON. The domain classes hold numbers (SI);
these functions say them, in the units asked for.
"""

from __future__ import annotations

import math
from typing import Any

from crane_advisor.core.display import fmt_area, fmt_pressure, fmt_reaction, wind_limit_text, wind_speed_text
from crane_advisor.core.formatting import Units, UnitSystem, fmt_length, fmt_mass
from crane_advisor.core.units import rpm_from_deg_s
from crane_advisor.crane_spec.provenance import RatingsSource
from crane_advisor.lift.outcome import Lift, SpeedLimits, ground_ok
from crane_advisor.lift.request import Finding, Note, NoteKind, Reason
from crane_advisor.lift.speeds import ENGINE_ALLOWANCE
from crane_advisor.report.plan_render import PLAN_REASONS, plan_finding_text
from crane_advisor.statics.chart_reading import ChartReading, Side
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.rating import Rating

__all__ = ["finding_text", "lift_json", "speed_limits_json", "rating_text", "rating_json", "provenance_json",
           "gross_text", "gross_terms", "summed_masses", "load_text", "rated_text", "INTERPOLATION_LABEL", "note_text"]


def finding_text(finding: Finding, units: UnitSystem | None = None) -> str:
    """The reason in words, numbers in ``units`` (default SI).

    Parameters
    ----------
    finding : Finding
        One reason against the lift.
    units : UnitSystem, optional
        Display units.

    Returns
    -------
    str

    Examples
    --------
    >>> finding_text(Finding(Reason.ABOVE_CHART, {"gross_kg": 14450.0, "rated_kg": 13763.0, "radius_m": 18.0}))
    'gross load 14,450 kg is 105 % of the rated 13,763 kg at 18 m'
    """
    u = units or UnitSystem()
    v = finding.values
    if finding.code is Reason.NOT_RATED:
        return (f"the chart has no rating at {fmt_length(v['radius_m'], u)} on the {fmt_length(v['boom_m'], u)}"
                f" boom with this rope: {v['note']}")
    if finding.code is Reason.ABOVE_CHART:
        gross = summed_masses([v["gross_kg"]], u)[1]  # as the gross line prints it: never below the true one
        return (f"gross load {gross} is {100 * v['gross_kg'] / v['rated_kg']:.0f} % of the"
                f" rated {fmt_mass(v['rated_kg'], u)} at {fmt_length(v['radius_m'], u)}")
    if finding.code is Reason.TIPS_AT_REST:
        return (f"with {fmt_mass(v['gross_kg'], u)}{' and the wind' if v['wind'] else ''} the crane tips at rest"
                f" at slew angle {v['slew_angle_deg']:g} deg: no pad loads hold it")
    if finding.code is Reason.WIND:
        return (f"the 3-s gust at the boom tip, {wind_speed_text(v['speed_m_s'], u)}, is above the"
                f" {wind_limit_text(v['permissible_m_s'], u, si_km_h=False)} permitted for this load"
                f" ({fmt_area(v['resistance_area_m2'], u)} of wind resistance area)")
    if finding.code is Reason.GROUND:
        pads = v["pads"]
        if not pads:  # the dynamic pad reaction of a recommended slew
            return (f"a pad's reaction {v['governed_by']}: up to {fmt_pressure(v['pressure_pa'], u)} under the mat,"
                    f" the ground allows {fmt_pressure(v['allowable_pa'], u)}; mats of at least"
                    f" {fmt_area(v['needed_m2'], u)} are needed")
        return (f"pad{'s' if len(pads) > 1 else ''} {', '.join(map(str, pads))}: up to"
                f" {fmt_pressure(v['pressure_pa'], u)} under the mat, the ground allows"
                f" {fmt_pressure(v['allowable_pa'], u)}; mats of at least {fmt_area(v['needed_m2'], u)} are"
                " needed")
    if finding.code in PLAN_REASONS:
        return plan_finding_text(finding, u)
    if finding.code is Reason.NO_SAFE_SPEED:
        return f"no scanned slew speed keeps the {v['reserve']:.0%} stability reserve, shaped or unshaped"
    return f"the slew cannot be simulated: {v['error']}"


def note_text(note: Note, units: UnitSystem | None = None) -> str:
    """A note on the lift in words, numbers in ``units`` (default SI).

    Parameters
    ----------
    note : Note
        One note of :attr:`crane_advisor.lift.outcome.Lift.notes`.
    units : UnitSystem, optional
        Display units.

    Returns
    -------
    str

    Examples
    --------
    >>> note_text(Note(NoteKind.MAT_NEEDED, {"needed_m2": 1.4}), UnitSystem("imperial"))
    'no mat given: the ground is not checked; mats of at least 15.1 ft^2 are needed'
    """
    u = units or UnitSystem()
    v = note.values
    if note.kind is NoteKind.CHART_LABEL:
        given = f"{v['given_m']:.6g} m" if u.name == Units.SI.value else fmt_length(v["given_m"], u)
        return (f"boom {given} is the imperial chart's label of the listed {fmt_length(v['listed_m'], u)} boom:"
                " checked as that boom")
    if note.kind is NoteKind.BETWEEN_BOOMS:
        return (f"the boom extended to {fmt_length(v['length_m'], u)} lies between the listed"
                f" {fmt_length(v['shorter_m'], u)} and {fmt_length(v['longer_m'], u)}: rated by the smaller"
                " bracketing rating, the ground and the slews checked on both")
    if note.kind is NoteKind.HOIST_ROPE:
        return (f"the slews are checked on the {fmt_length(v['rope_m'], u)} rope; the hoist to"
                f" {fmt_length(v['hoist_to_m'], u)} is not simulated: check the lift again with that rope")
    if note.kind is NoteKind.SAIL_AREA:
        return (f"no sail area given: the chart's 1.2 m^2/t of wind resistance area assumed"
                f" ({fmt_area(v['area_m2'], u)} at c_w {v['cw']:g})")
    if note.kind is NoteKind.SIDE_LOAD:
        return f"boom side-load limit {fmt_reaction(v['newtons'], u)} at the tip ({v['source']})"
    if note.kind is NoteKind.MAT_NEEDED:
        return f"no mat given: the ground is not checked; mats of at least {fmt_area(v['needed_m2'], u)} are needed"
    return str(v["text"])


def speed_limits_json(limits: SpeedLimits) -> dict[str, Any]:
    """One command's speed limits as plain data for JSON (units in the names).

    Parameters
    ----------
    limits : SpeedLimits
        One command's speed limits.

    Returns
    -------
    dict
    """
    at, side = limits.at_recommended, limits.side_load_limit
    return {
        "max_safe_deg_s": limits.max_safe_deg_s,
        "limited_by_scan": limits.limited,
        "limited_by": None if limits.limited_by is None else limits.limited_by.value,
        "lift_off_deg_s": limits.lift_off_deg_s,
        "tip_over_deg_s": limits.tip_over_deg_s,
        "scan_limit_deg_s": limits.scan_limit_deg_s,
        "recommended_deg_s": limits.recommended_deg_s,
        "recommended_rpm": rpm_from_deg_s(limits.recommended_deg_s),
        "joystick_percent": limits.joystick_percent,
        "peak_swing_deg": None if at is None else at.peak_swing_deg,
        "residual_swing_deg": None if at is None else at.residual_swing_deg,
        "completion_time_s": None if at is None else at.completion_time_s,
        "min_stability_margin": None if at is None else at.min_stability_margin,
        "peak_side_load_n": None if at is None else at.peak_side_load_n,
        "side_load_limit_n": None if side is None else side.newtons,
        "side_load_limit_default": None if side is None else side.default,
        "peak_pad_reaction_n": None if at is None else at.peak_pad_reaction_n,
        "simulations": limits.simulations,
        "screen_slews": limits.screen_slews,
        "screen_misses": limits.screen_misses,
    }


def rating_text(rating: Rating, units: UnitSystem | None = None) -> str:
    """What a rating rests on, in words: which chart (or the model at this radius; "on this
    slope" for a rating from a slope's chart), which cell, and the rating.

    Parameters
    ----------
    rating : Rating
        The rating of a decision.
    units : UnitSystem, optional
        Display units (default SI).

    Returns
    -------
    str

    Examples
    --------
    >>> from crane_advisor import Crane, load_spec
    >>> from crane_advisor.statics.rating import rate
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> rating_text(rate(crane, 0.9144, 0.65))
    'model chart, boom 0.9144 m, next longer radius 0.7 m: 0.488 kg'
    """
    u = units or UnitSystem()
    if rating.rated_kg is None:
        return f"not rated: {rating.note}"
    reading = rating.governing_reading
    on_slope = "" if rating.slope.level else " on this slope"
    if reading is None or reading.governing is None:
        here = min(rating.here, key=lambda c: c.rated_load_kg or 0.0)
        return (f"the model at {fmt_length(rating.radius_m, u)} on the {fmt_length(here.boom_length_m, u)}"
                f" boom{on_slope}: {fmt_mass(rating.rated_kg, u)}")
    cell = reading.governing
    boom = "" if cell.boom_side is Side.LISTED else f"{cell.boom_side.value} "
    radius = "radius" if cell.radius_side is Side.LISTED else f"{cell.radius_side.value} radius"
    return (f"{reading.source}{on_slope}, {boom}boom {fmt_length(cell.boom_length_m, u)}, {radius}"
            f" {fmt_length(cell.radius_m, u)}: {fmt_mass(rating.rated_kg, u)}")


def rating_json(rating: Rating) -> dict[str, Any]:
    """A rating and what it rests on, as plain data for JSON (kg, m).

    Parameters
    ----------
    rating : Rating
        The rating of a decision.

    Returns
    -------
    dict
    """
    def reading_json(r: ChartReading) -> dict[str, Any]:
        cell = r.governing
        return {
            "source": r.source, "rating_kg": r.rating_kg, "note": r.note,
            "governing_cell": None if cell is None else {
                "boom_length_m": cell.boom_length_m, "radius_m": cell.radius_m, "rating_kg": cell.rating_kg,
                "boom": cell.boom_side.value, "radius": cell.radius_side.value},
            "interpolated_kg": r.interpolated_kg,
        }

    return {
        "rated_load_kg": rating.rated_kg,
        "rule": "between listed radii or boom lengths, the smallest bracketing listed rating",
        "governing": rating.governing,
        "basis": rating_text(rating),
        "charts": [reading_json(r) for r in rating.readings],
        "model_here": [{"boom_length_m": c.boom_length_m, "rated_load_kg": c.rated_load_kg} for c in rating.here],
        "interpolation": (INTERPOLATION_LABEL if rating.interpolate else None),
        "note": rating.note,
    }


def summed_masses(terms_kg: list[float], units: UnitSystem) -> tuple[list[str], str]:
    """Masses and their sum as printed, so that the printed terms add up to the printed sum
    and the sum is never printed below the true one: the sum rounded up to the step of its
    3 significant digits, each term to that step, down or up (the largest remainders up)
    so that they add up to it.

    Parameters
    ----------
    terms_kg : list of float
        The masses, kg (at least one, their sum positive).
    units : UnitSystem
        Display units.

    Returns
    -------
    terms : list of str
        Each mass with its unit.
    total : str
        Their sum with its unit.

    Examples
    --------
    >>> summed_masses([15000.0, 0.0, 500.0], UnitSystem("imperial"))  # 33,069.3 + 1,102.3 = 34,171.6 lb
    (['33,070 lb', '0 lb', '1,102 lb'], '34,172 lb')
    >>> summed_masses([0.1, 0.0123, 0.0456], UnitSystem("si"))
    (['0.100 kg', '0.012 kg', '0.046 kg'], '0.158 kg')
    """
    values = [units.mass(kg) for kg in terms_kg]
    digits = max(0, 2 - math.floor(math.log10(abs(sum(values)))))
    scaled = [round(v * 10**digits, 6) for v in values]  # 18.0000000001 steps are 18 steps
    counts = [math.floor(x) for x in scaled]
    total = math.ceil(round(sum(scaled), 6))
    for i in sorted(range(len(values)), key=lambda i: scaled[i] - counts[i], reverse=True)[:total - sum(counts)]:
        counts[i] += 1

    def text(count: int) -> str:
        return f"0 {units.mass_unit}" if count == 0 else f"{count / 10**digits:,.{digits}f} {units.mass_unit}"

    return [text(c) for c in counts], text(total)


def gross_terms(lift: Lift, units: UnitSystem) -> tuple[list[tuple[str, str]], str]:
    """The gross load's terms (load, rigging, hook block, the chart's deductions) and the
    gross, printed so that they add up (:func:`summed_masses`).

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    terms : list of (str, str)
        Each term's name and mass.
    gross : str
        The gross load.
    """
    r, crane = lift.request, lift.crane
    terms = [("load", r.load_kg), ("rigging", r.rigging_kg), ("hook block", crane.hook_mass)]
    terms += [(d.name, d.mass) for d in crane.deductions]
    texts, gross = summed_masses([kg for _, kg in terms], units)
    return [(name, t) for (name, _), t in zip(terms, texts)], gross


def gross_text(lift: Lift, units: UnitSystem) -> tuple[str, str]:
    """The gross load's sum as a table row (label, value): load + rigging + hook block (+
    the chart's deductions) = gross, each term in ``units``; the printed terms add up to the
    printed gross, never printed below the true one (:func:`summed_masses`).

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    (str, str)
    """
    terms, gross = gross_terms(lift, units)
    return " + ".join(name for name, _ in terms), " + ".join(t for _, t in terms) + f" = {gross} gross"


def load_text(lift: Lift, units: UnitSystem | None = None) -> str:
    """The load as given and as understood, in kg (and in lb when ``units`` are imperial):
    ``5 short_ton = 4,536 kg``, ``5 short_ton = 4,536 kg = 10,000 lb``.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem, optional
        Display units (default SI).

    Returns
    -------
    str
    """
    kg = lift.request.load_kg
    text = f"{lift.load_as_given} = {fmt_mass(kg, UnitSystem())}"
    return text if units is None or units.mass_unit == "kg" else f"{text} = {fmt_mass(kg, units)}"


def rated_text(lift: Lift, units: UnitSystem) -> str:
    """The rating the lift is checked against, with what it rests on (or why it is not
    rated).

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    str
    """
    if lift.clearance_note is not None:
        return f"not rated: {lift.clearance_note}"
    return rating_text(lift.rating, units)


#: How an interpolated rating is labelled wherever it is shown.
INTERPOLATION_LABEL = ("interpolated between listed values: only where the manufacturer permits it, e.g. through"
                       " the LMI; never used for the decision, which takes the smallest bracketing listed rating")


def provenance_json(crane: Crane) -> dict[str, Any]:
    """What the crane's ratings rest on, as plain data for JSON.

    Parameters
    ----------
    crane : Crane
        The crane in its configuration.

    Returns
    -------
    dict
        ``kind``, ``calibrated``, ``note``, the published chart (file, SHA-256) and the fit.
    """
    p, ref = crane.provenance, crane.published_ref
    return {
        "kind": p.kind.value,
        "calibrated": p.kind is RatingsSource.CALIBRATED,
        "banner": p.kind.banner,
        "note": p.note or None,
        "published_chart": None if ref is None else {"file": ref.file, "sha256": ref.sha256,
                                                     "hook_block_included": ref.hook_block_included},
        "fit": None if p.calibration is None else p.calibration.model_dump(mode="json"),
    }


def lift_json(lift: Lift) -> dict[str, Any]:
    """The checked lift as plain data for JSON (units in the names).

    Parameters
    ----------
    lift : Lift
        The checked lift.

    Returns
    -------
    dict
    """
    request = lift.request
    off, on = lift.unshaped, lift.shaped
    band = lift.rope_band_m
    return {
        "permitted": lift.permitted,
        "reasons": [{"code": f.code.value, "message": finding_text(f), **f.values} for f in lift.reasons],
        "notes": [note_text(note) for note in lift.notes],
        "crane": lift.crane.name,
        "slope": {"slope_deg": lift.crane.slope.angle_deg, "slope_toward_deg": lift.crane.slope.toward_deg,
                  "level_tolerance_deg": lift.crane.limits.level_tolerance,
                  "rated_on_slope": not lift.rating.slope.level, "statement": lift.slope_note},
        "configuration": lift.crane.configuration_name,
        "boom_length_m": request.boom_length_m,
        "radius_m": request.radius_m,
        "rope_length_m": lift.crane.rope_length,
        "load_given": lift.load_as_given,
        "load_kg": request.load_kg,
        "rigging_kg": request.rigging_kg,
        "hook_block_kg": lift.crane.hook_mass,
        "deductions": [{"name": d.name, "mass_kg": d.mass} for d in lift.crane.deductions],
        "hanging_load_kg": lift.hanging_kg,
        "gross_load_kg": lift.gross_load_kg,
        "rated_load_kg": lift.rated_kg,
        "chart_note": lift.clearance_note or lift.rating.note,
        "rating": rating_json(lift.rating),
        "booms_checked_m": list(lift.booms_m),
        "provenance": provenance_json(lift.crane),
        "utilisation": lift.utilisation,
        "reserve": request.reserve,
        "engine_allowance": ENGINE_ALLOWANCE,
        "engine": request.engine.value,
        "sector": {"start_deg": request.start_deg, "end_deg": request.end_deg},
        "drive_max_deg_s": lift.drive_max_deg_s,
        "recommended": {
            "shaper_off_deg_s": None if off is None else off.recommended_deg_s,
            "shaper_on_deg_s": None if on is None else on.recommended_deg_s,
            "joystick_percent_off": None if off is None else off.joystick_percent,
            "joystick_percent_on": None if on is None else on.joystick_percent,
        },
        "unshaped": None if off is None else speed_limits_json(off),
        "shaped": None if on is None else speed_limits_json(on),
        "pads": [
            {"x_m": p.x_m, "y_m": p.y_m, "reaction_n": p.reaction_n, "slew_angle_deg": p.slew_angle_deg,
             "min_reaction_n": p.min_reaction_n, "pressure_pa": p.pressure_pa, "ok": p.ok}
            for p in lift.pads
        ],
        "ground": {
            "soil": None if request.soil is None else request.soil.name,
            "allowable_pa": None if request.soil is None else request.soil.allowable_pa,
            "mat_m": None if request.mat is None else [request.mat.width_m, request.mat.length_m],
            "needed_mat_area_m2": lift.needed_mat_area_m2,
            "ok": ground_ok(lift.pads) if lift.ground is None or not lift.ground.dynamic_governs else lift.ground.ok,
            "static_pad_reaction_n": None if lift.ground is None else lift.ground.static_n,
            "dynamic_pad_reaction_n": None if lift.ground is None else lift.ground.dynamic_n,
            "governing_pad_reaction_n": None if lift.ground is None else lift.ground.reaction_n,
            "governing_pressure_pa": None if lift.ground is None else lift.ground.pressure_pa,
            "governed_by": None if lift.ground is None else lift.ground.governed_by,
        },
        "pads_360": None if lift.pads_360 is None else lift.pads_360.to_dict(),
        "wind": {
            "speed_m_s": lift.wind.speed_m_s,
            "permissible_m_s": lift.wind.permissible_m_s,
            "chart_wind_speed_m_s": lift.wind.chart_wind_speed_m_s,
            "projected_area_m2": lift.wind.projected_area_m2,
            "resistance_area_m2": lift.wind.resistance_area_m2,
            "area_assumed": lift.wind.area_assumed,
            "force_n": lift.wind.force_n,
            "ok": lift.wind.ok,
            "basis": "the 3-second gust at boom-tip height (the chart's); the force from the gust at the load",
            "tip_height_m": lift.wind.tip_height_m,
            "gust_at_tip_m_s": lift.wind.speed_m_s,
            "mean_10m_m_s": lift.wind.mean_10m_m_s,
            "load_height_m": lift.wind.load_height_m,
            "gust_at_load_m_s": lift.wind.speed_at_load_m_s,
            "permissible_mean_10m_m_s": lift.wind.permissible_mean_m_s,
        },
        "shaper": {
            **lift.shaper.to_dict(),
            "frequency_hz": lift.shaper.omega_n / (2 * math.pi),
            "rope_band_m": None if band is None else list(band),
            "hoist_to_m": request.hoist_to_m,
            "resets": None if lift.shaper_resets_m is None else [
                {"at_rope_m": edge, "set_for_rope_m": new} for edge, new in lift.shaper_resets_m],
            "band_level": lift.band.level,
        },
    }
