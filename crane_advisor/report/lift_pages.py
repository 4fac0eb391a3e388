"""The planner's lift plan of one checked lift (:class:`~crane_advisor.lift.outcome.Lift`);
its texts of speeds, the shaper's band and the ground are :mod:`crane_advisor.report.lift_text`'s,
shared with the operator's cab card (:mod:`crane_advisor.report.lift_card`) and the terminal.

The plan only renders: every verdict and number comes from the ``Lift``. Speed limits are
rounded down (a limit is never rounded up). Output is byte-for-byte reproducible for the
same lift, units and date (reportlab with ``invariant=1``).
"""

from __future__ import annotations

import datetime as _dt
import io
import math
from typing import Any
from xml.sax.saxutils import escape

from reportlab.lib import colors
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.platypus import KeepTogether, Paragraph, SimpleDocTemplate, Spacer, Table, TableStyle

from crane_advisor import __version__
from crane_advisor.core.display import (
    fmt_angle,
    fmt_area,
    fmt_fixed,
    fmt_pressure,
    fmt_reaction,
    fmt_seconds,
)
from crane_advisor.core.formatting import UnitSystem, fmt_length
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.lift.outcome import Lift, SpeedLimits
from crane_advisor.lift.plan_check import PlanChecks, critical_reasons
from crane_advisor.lift.plan_file import LiftFile
from crane_advisor.lift.speeds import ENGINE_ALLOWANCE
from crane_advisor.report import outcome_style
from crane_advisor.report.drawings import drawing_pages
from crane_advisor.report.lift_scene import Scene, scene_of_lift
from crane_advisor.report.lift_text import (
    band_text,
    ground_text,
    limit_text,
    side_load_texts,
    speed_text,
)
from crane_advisor.report.lift_wind import wind_rows
from crane_advisor.report.pad_forces import pad_rows as full_turn_rows
from crane_advisor.report.plan_document import (
    SECTIONS,
    assumption_texts,
    attach_inputs,
    contingency_items,
    inputs_page,
    job_rows,
    numbered_canvas,
)
from crane_advisor.report.plan_inputs import plan_id, plan_inputs
from crane_advisor.report.plan_render import plan_rows
from crane_advisor.report.render import (
    finding_text,
    gross_text,
    load_text,
    rated_text,
)

__all__ = ["render_plan"]



FONT, BOLD = "Helvetica", "Helvetica-Bold"


#: The verdicts of the lift as a whole (not slew outcomes): permitted in ``ok``'s green, not
#: permitted red.
GREEN, RED = colors.HexColor(outcome_style.colour(Outcome.OK)), colors.HexColor("#c62828")


GRID = colors.HexColor("#999999")


HEADER_FILL = colors.HexColor("#eeeeee")


def _styles() -> dict[str, ParagraphStyle]:
    body = ParagraphStyle("body", fontName=FONT, fontSize=9.5, leading=12, spaceAfter=4)
    return {
        "body": body,
        "small": ParagraphStyle("small", parent=body, fontSize=8, leading=10),
        "title": ParagraphStyle("title", parent=body, fontName=BOLD, fontSize=18, leading=22, spaceAfter=4),
        "h1": ParagraphStyle("h1", parent=body, fontName=BOLD, fontSize=12, leading=15, spaceBefore=8, spaceAfter=4),
        "verdict_ok": ParagraphStyle("ok", parent=body, fontName=BOLD, fontSize=14, leading=18, textColor=GREEN),
        "verdict_no": ParagraphStyle("no", parent=body, fontName=BOLD, fontSize=14, leading=18, textColor=RED),
        "cell": ParagraphStyle("cell", parent=body, fontSize=8.5, leading=10.5, spaceAfter=0),
        "cellb": ParagraphStyle("cellb", parent=body, fontName=BOLD, fontSize=8.5, leading=10.5, spaceAfter=0),
    }


def _table(rows: list[list[str]], widths: list[float], st: dict[str, ParagraphStyle], header: bool = True) -> Table:
    data = [[Paragraph(escape(str(v)), st["cellb" if (header and i == 0) or (not header and j == 0) else "cell"])
             for j, v in enumerate(row)] for i, row in enumerate(rows)]
    table = Table(data, colWidths=widths, hAlign="LEFT")
    style = [("GRID", (0, 0), (-1, -1), 0.4, GRID), ("VALIGN", (0, 0), (-1, -1), "TOP"),
             ("TOPPADDING", (0, 0), (-1, -1), 2), ("BOTTOMPADDING", (0, 0), (-1, -1), 2.5)]
    shaded = (-1, 0) if header else (0, -1)
    style.append(("BACKGROUND", (0, 0), shaded, HEADER_FILL))
    table.setStyle(TableStyle(style))
    return table


def _dynamic_rows(lift: Lift, u: UnitSystem) -> list[list[str]]:
    off, on = lift.unshaped, lift.shaped
    assert off is not None and on is not None

    def above(value: float | None, s: SpeedLimits) -> str:
        return f"none up to {s.scan_limit_deg_s:.1f} deg/s" if value is None else f"{value:.1f} deg/s"

    def at(s: SpeedLimits, name: str, fmt: object) -> str:
        result = s.at_recommended
        return "-" if result is None else fmt(getattr(result, name))  # type: ignore[operator]

    rows = [["", "shaper OFF", "shaper ON" if lift.crane.spec.slew.input_shaper else "with a shaper (none fitted)"]]
    rows.append(["recommended max (joystick)", *(f"{s.joystick_percent} % = {speed_text(s.recommended_deg_s)}"
                                                 for s in (off, on))])
    rows.append(["max speed keeping the reserve", *(("at least " if s.limited else "") + f"{s.max_safe_deg_s:.1f} deg/s"
                                                    for s in (off, on))])
    rows.append(["limited by", *(limit_text(s, lift.drive_max_deg_s).removeprefix("limited by: ") for s in (off, on))])
    rows.append(["lowest lift-off speed", *(above(s.lift_off_deg_s, s) for s in (off, on))])
    rows.append(["lowest tip-over speed", *(above(s.tip_over_deg_s, s) for s in (off, on))])
    rows.append(["peak swing at recommended", *(at(s, "peak_swing_deg", fmt_angle) for s in (off, on))])
    rows.append(["swing left after the stop", *(at(s, "residual_swing_deg", fmt_angle) for s in (off, on))])
    rows.append(["slew time", *(at(s, "completion_time_s", lambda v: fmt_seconds(v, 1)) for s in (off, on))])
    rows.append(["min stability margin", *(at(s, "min_stability_margin", lambda v: fmt_fixed(v, 2))
                                           for s in (off, on))])
    sides = [side_load_texts(s, u) for s in (off, on)]
    rows.append(["peak boom side load at the tip", *(t[0] for t in sides)])
    rows.append(["side-load limit at the tip", *(t[1] for t in sides)])
    rows.append(["slews simulated", *(str(s.simulations) for s in (off, on))])
    return rows


def render_plan(lift: Lift, units: UnitSystem, date: _dt.date, scene: Scene | None = None,
                plan: LiftFile | None = None, checks: PlanChecks | None = None,
                lift_file: dict[str, Any] | None = None) -> bytes:
    """The lift plan (A4 portrait) in the order of a BS 7121-1 method statement
    (:data:`~crane_advisor.report.plan_document.SECTIONS`): job, crane and configuration, load
    and rigging, ground, wind, the dynamic slew advice, contingency, sign-off; then the
    drawings (:mod:`crane_advisor.report.drawings`) and the inputs, also attached as a file.
    Every page says "page N of M" and the plan identifier, and a critical lift is marked so.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.
    date : datetime.date
        Printed on the plan.
    scene : Scene, optional
        What the drawings show (default: :func:`~crane_advisor.report.lift_scene.scene_of_lift`).
    plan : LiftFile, optional
        The lift file the lift was checked from: its job, positions and obstacles, and embedded.
    checks : PlanChecks, optional
        Its checks (pick to set, clearances, slings, reeving, the critical lift's reasons;
        default: the critical lift by the utilisation alone).
    lift_file : dict, optional
        The lift file's mapping as written, embedded in the plan.

    Returns
    -------
    bytes
        A PDF.
    """
    st = _styles()
    u = units
    r, crane = lift.request, lift.crane
    scene = scene_of_lift(lift, plan) if scene is None else scene
    inputs = plan_inputs(lift, u, lift_file)
    identifier = plan_id(inputs)
    job = None if plan is None else plan.job
    critical = critical_reasons(lift.utilisation, False, False, False) if checks is None else checks.critical
    plan_rows_ = [] if checks is None else plan_rows(checks, u)[1:]  # its first row is the category
    buffer = io.BytesIO()
    doc = SimpleDocTemplate(buffer, pagesize=A4, invariant=1, pageCompression=1, leftMargin=40, rightMargin=40,
                            topMargin=40, bottomMargin=40, title=f"Lift plan {identifier}: {crane.name}",
                            author=f"crane-advisor {__version__}", creator=f"crane-advisor {__version__}")
    full = A4[0] - 80

    def heading(number: int) -> Paragraph:
        return Paragraph(f"{number}. {SECTIONS[number - 1]}", st["h1"])

    story: list = [Paragraph(escape(f"Lift plan {identifier}: {crane.name}"), st["title"]),
                   Paragraph(escape(f"{date.isoformat()} | crane-advisor {__version__} | engine {r.engine.value}"
                                    f" | units {u.name}"), st["small"])]
    if critical:
        story.append(Paragraph(escape("CRITICAL LIFT: " + "; ".join(critical)), st["verdict_no"]))
    if lift.permitted:
        story.append(Paragraph("LIFT PERMITTED", st["verdict_ok"]))
    else:
        story.append(Paragraph("LIFT NOT PERMITTED", st["verdict_no"]))
        for finding in lift.reasons:
            text = finding_text(finding, u)
            story.append(Paragraph(escape(f"- {text}"), st["body"]))

    story += [heading(1), _table(job_rows(identifier, date.isoformat(), critical, job), [170, full - 170], st,
                                 header=False)]

    story.append(heading(2))
    rows = [
        ["crane", crane.name],
        ["configuration", crane.configuration_name or "as the spec describes it (no named configurations)"],
        ["ratings rest on", crane.provenance.kind.banner or crane.provenance.kind.value],
        ["boom, radius", f"{fmt_length(r.boom_length_m, u)}, {fmt_length(r.radius_m, u)}"],
        ["rope (tip sheave to load centre)", fmt_length(crane.rope_length, u)],
        ["slew sector", f"{r.start_deg:g} to {r.end_deg:g} deg (0 = boom over the front)"],
        ["standing", (lift.slope_note or "level")],
    ]
    story.append(_table(rows, [170, full - 170], st, header=False))

    story.append(heading(3))
    rows = [
        ["load as given", load_text(lift, u)],
        list(gross_text(lift, u)),
        ["rated load here (this rope)", rated_text(lift, u)],
        ["utilisation", "-" if lift.utilisation is None else f"{100 * lift.utilisation:.0f} % of the rated load"],
        ["category", ("CRITICAL LIFT: " + "; ".join(critical)) if critical else "standard lift"],
    ]
    if plan is not None:
        load = plan.load
        rows[1:1] = [["weight from", load.weight_source],
                     ["dimensions", " x ".join(fmt_length(d, u) for d in load.dimensions) + " (length, width, height)"]]
    story.append(_table(rows, [170, full - 170], st, header=False))
    if plan_rows_:
        story.append(Paragraph("Pick to set, clearances, slings and reeving (the lift file's checks)", st["cellb"]))
        story.append(_table([list(row) for row in plan_rows_], [170, full - 170], st, header=False))

    story.append(heading(4))
    pad_rows = [["pad", f"x, y ({u.length_unit})", "largest reaction", "at slew angle", "smallest", "under mat",
                 "ground"]]
    for i, pad in enumerate(lift.pads, 1):
        pad_rows.append([str(i), f"{u.length(pad.x_m):.2f}, {u.length(pad.y_m):.2f}", fmt_reaction(pad.reaction_n, u),
                         fmt_angle(pad.slew_angle_deg, 0), fmt_reaction(pad.min_reaction_n, u),
                         fmt_pressure(pad.pressure_pa, u),
                         "-" if pad.ok is None else ("ok" if pad.ok else "TOO HIGH")])
    story.append(_table(pad_rows, [30, 80, 85, 70, 70, 80, full - 415], st))
    if lift.pads_360 is not None:
        story.append(Paragraph("Over a full turn, 0-359 deg at rest (the pad forces figure, A.3); the ground"
                               " pressure with the mat's own weight:", st["small"]))
        story.append(_table([["pad", "largest force", "at slew angle", "under mat", "ground"],
                             *full_turn_rows(lift.pads_360, u)], [90, 120, 80, 90, full - 380], st))
    ground = []
    if r.mat is not None:
        ground.append(f"mats {fmt_length(r.mat.width_m, u)} x {fmt_length(r.mat.length_m, u)} under each pad")
    if r.soil is not None:
        soil = r.soil.description or "as given"
        ground.append(f"ground allows {fmt_pressure(r.soil.allowable_pa, u)} ({soil})")
    governing = ground_text(lift, u)
    if governing is not None:
        ground.append(f"pad reaction for the mats: {governing}")
    if lift.needed_mat_area_m2 is not None:
        ground.append(f"mat area needed: {fmt_area(lift.needed_mat_area_m2, u)} per pad")
    story.append(Paragraph(escape("; ".join(ground) or "no mats or ground given: pressures not checked"),
                           st["body"]))

    story.append(heading(5))
    story.append(_table(wind_rows(lift, u), [170, full - 170], st, header=False))

    story.append(heading(6))
    if lift.unshaped is None or lift.shaped is None:
        story.append(Paragraph("No slew was simulated (see the verdict): no speed is advised.", st["body"]))
    else:
        story.append(KeepTogether([
            _table(_dynamic_rows(lift, u), [170, (full - 170) / 2, (full - 170) / 2], st),
            Paragraph(escape(
                f"Drive max {speed_text(lift.drive_max_deg_s)}. Recommended = the highest speed up to the drive max"
                f" with every scanned speed up to it keeping the stability margin at or above {100 * r.reserve:.0f} %"
                f" of the static margin plus {100 * ENGINE_ALLOWANCE:.0f} % for the disagreement between the engines,"
                " its boom side load within the limit, and no pad lifting off (the slew also has to reach its target)."
                " Lift-off and"
                " tip-over speeds are for information: they are the model's failure events, not limits to work"
                " to."), st["small"]),
        ]))
    sh = lift.shaper
    band = lift.rope_band_m
    shaper_rows = [
        ["shaper", f"{sh.name.upper()}, set for the {fmt_length(crane.rope_length, u)} rope: swing frequency"
         f" {sh.omega_n:.3f} rad/s ({sh.omega_n / (2 * math.pi):.3f} Hz), {sh.duration:.2f} s long"],
        ["impulses", ", ".join(f"{a:.3f} at {t:.3f} s" for a, t in zip(sh.amplitudes, sh.times))],
        ["rope band", "-" if band is None else f"{band_text(band, u)}: residual swing"
         f" within {100 * lift.band.level:.0f} % of unshaped; re-set the shaper outside it"],
    ]
    story.append(Paragraph("The shaper", st["cellb"]))
    story.append(_table(shaper_rows, [170, full - 170], st, header=False))

    story.append(heading(7))
    story += [Paragraph(escape(f"- {text}"), st["body"])
              for text in contingency_items(lift, u, scene.exclusion_radius_m)]
    notes_heading = Paragraph("Assumptions and notes", st["cellb"])
    items = [Paragraph(escape(f"- {text}"), st["small"]) for text in assumption_texts(lift, u)]
    story += [KeepTogether([notes_heading, items[0]]), *items[1:]]
    story.append(Spacer(1, 10))
    sign = [["role", "name", "signature", "date"]] + [[role, "", "", ""] for role in
                                                       ("Lift planner", "Lift supervisor", "Crane operator")]
    sign_table = _table(sign, [110, 150, 150, full - 410], st)
    sign_table.setStyle(TableStyle([("BOTTOMPADDING", (0, 1), (-1, -1), 18)]))
    story.append(KeepTogether([heading(8), sign_table]))
    story += drawing_pages(lift, scene, u, st["h1"], st["small"], "A")
    story += inputs_page(inputs, st["h1"], st["small"])
    doc.build(story, canvasmaker=numbered_canvas(f"Lift plan {identifier} | {crane.name}", bool(critical)))
    return attach_inputs(buffer.getvalue(), inputs)
