"""The advisory PDF's first sections: the title block (the crane, the spec's digests, the
date, the tool, the key findings by outcome and the outcomes' colour key) and the static load chart with its
governing limits.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import escape

from reportlab.lib.styles import ParagraphStyle
from reportlab.pdfbase.pdfmetrics import stringWidth
from reportlab.platypus import PageBreak, Paragraph, Spacer, Table, TableStyle

from crane_advisor import __version__
from crane_advisor.core.display import (
    fmt_moment,
    fmt_percent,
    fmt_rpm,
    fmt_speed,
)
from crane_advisor.core.formatting import fmt_length, fmt_mass
from crane_advisor.dynamics.drive_loop import drive_torque
from crane_advisor.envelope import Envelope, EnvelopeRow, NotSimulated, code_version
from crane_advisor.report import outcome_style
from crane_advisor.report.advisory import RowAdvice, RowStatus
from crane_advisor.report.chart_text import chart_table
from crane_advisor.report.layout import (
    BOLD,
    FONT,
    GRID,
    HEADER_FILL,
    PORTRAIT_W,
    Layout,
    kv_table,
    mono,
    p,
)
from crane_advisor.report.outcome_table import colour_key

__all__ = ["title_section", "chart_section"]


def title_section(ctx: Layout) -> list:
    """The title block of ``ctx``'s advisory: what it is about, and the key findings.

    Parameters
    ----------
    ctx : Layout
        The advisory being laid out.

    Returns
    -------
    list of Flowable
    """
    st, u, crane, env, a = ctx.st, ctx.units, ctx.crane, ctx.envelope, ctx.advisory
    s = env.settings
    lengths = env.simulated_lengths
    all_lengths = list(crane.boom_lengths)
    skipped = [x for x in all_lengths if not any(math.isclose(x, y) for y in lengths)]
    scan_top = s.scan_limit * ctx.drive_max
    rows = [
        ("Crane", crane.name),
        ("Spec file", a.spec_name),
        ("Spec file SHA-256", mono(a.spec_sha256)),
        ("Validated spec digest", mono(crane.digest)),
        ("Date", a.date.isoformat()),
        ("Tool version", f"crane-advisor {__version__} (result code {code_version()})"),
        ("Units", ("SI (m, kg)" if u.name == "si" else "imperial (ft, lb)")
         + "; slew speeds in deg/s and rpm, angles in deg"),
        ("Engine", a.engine.description),
        ("Rope length", f"{fmt_length(crane.rope_length, u)} (boom-tip sheave to payload centre of mass)"),
        ("Hook block", f"{fmt_mass(crane.hook_mass, u)} (counts as load: ratings are gross)"),
        ("Slew drive", f"max {fmt_speed(ctx.drive_max)} ({fmt_rpm(ctx.drive_max)}), torque"
         f" {fmt_moment(drive_torque(crane), u)}"
         + ("" if crane.drive.max_torque_n_m is not None else
            " (no slew.max_torque: from the slew acceleration, a x J_eq max)")),
        ("Simulated boom lengths", ", ".join(fmt_length(x, u) for x in lengths)
         + (f" (not simulated here: {', '.join(fmt_length(x, u) for x in skipped)})" if skipped else "")),
        ("Simulated slew", f"{s.end_deg - s.start_deg:g} deg, {s.start_deg:g} -> {s.end_deg:g} deg"
         " (boom from the side to over the rear), each cell at its rated load"),
        ("Speed scan", f"failure map at {', '.join(fmt_percent(f) for f in s.speed_fractions)} of the drive max;"
         f" safe-speed scan in {s.scan_words} of the drive max,"
         f" up to {s.scan_limit:g} x drive max = {fmt_speed(scan_top)}"),
        ("Screening", _screening(env, a.engine.value)),
        ("Shaper", f"{a.shaper.name.upper()}" + "".join(f", {k} {v:g}" for k, v in s.shaper_params)
         + " (see the shaper card)"),
    ]
    story = [
        p("Slew-speed advisory", st["title"]),
        p(escape(crane.name), st["subtitle"]),
        p("MODEL-BASED ADVISORY. The manufacturer's load chart and the crane's own limits always govern. This"
           " document never permits a lift or a slew speed that they do not. Its numbers come from the spec file"
           " named below and from the models described in section 5.", st["warn"]),
        kv_table(rows, PORTRAIT_W),
        Spacer(1, 10),
    ]
    story += _findings(ctx)
    story += [p("Colours", st["h2"]),
              p("Every table and figure names each slew by its outcome, in one colour per outcome. Only"
                " <b>tipped</b> (red) is a tip-over; none of the other failures is safe.", st["body"]),
              colour_key(PORTRAIT_W),
              p("Contents", st["h2"])]
    for line in ("1. Static load chart", "2. Slew-speed advisory: recommended max slew speed per configuration,"
                 " failure map, details, and dynamic limits and shaped vs unshaped per boom length",
                 "3. Input shaper card", "4. Automated 90 deg comparison, unshaped vs shaped",
                 "5. Assumptions and limits"):
        story.append(p(escape(line), st["bullet"]))
    return story


def _screening(env: Envelope, engine: str) -> str:
    """How the envelope's slews were split between the screen and the engine, in words."""
    if env.settings.screen_engine is None:
        return f"none: every slew simulated by {engine}"
    misses = f"{env.screen_misses} screen {'miss' if env.screen_misses == 1 else 'misses'}"
    return (f"the reduced-order engine screened each scan ({env.screen_slews} slews) and {engine} simulated the"
            f" {env.reference_slews} slews that decide it (the bracket around each threshold, the failure map, every"
            f" speed the screen found within {env.settings.screen_margin:g} of the static margin of failure); every"
            f" number here is a {engine} run. {misses}: scans whose {engine} slews contradicted the screen (another"
            f" verdict, or a margin off by more than {env.settings.screen_tolerance:g}), rescanned on {engine} alone")


def _names(rows: list[RowAdvice], ctx: Layout) -> str:
    return "; ".join(f"boom {fmt_length(x.row.boom_length_m, ctx.units)} at {fmt_length(x.row.radius_m, ctx.units)}"
                     for x in rows)


def _findings(ctx: Layout) -> list:
    st, env, a, drive = ctx.st, ctx.envelope, ctx.advisory, ctx.drive_max
    simulated = [x for x in a.rows if x.status is not RowStatus.NOT_SIMULATED]
    failing = a.with_status(RowStatus.FAILS_AT_FULL_SPEED)
    shaped_slow = [x for x in simulated if (x.recommended_on_deg_s or 0.0) < drive]
    lower = a.with_status(RowStatus.REDUCED_SPEED)
    items = [f"{len(simulated)} chart configurations simulated at their rated load"
             + (f" ({len(env.rows) - len(simulated)} more not simulated: the load would rest on the ground)"
                if len(env.rows) > len(simulated) else "") + "."]
    found = outcome_style.order([x.full_speed for x in failing if x.full_speed is not None])
    for outcome in sorted(found, key=lambda o: not o.is_tip_over):  # a tip-over first
        rows = [x for x in failing if x.full_speed is outcome]
        s = outcome_style.style(outcome)
        speed = escape(fmt_speed(drive))
        what = (f"are statically safe but TIP without shaping at full speed ({speed})" if outcome.is_tip_over
                else f"are statically safe, but their slew without shaping at full speed ({speed}) ended"
                f" '{escape(s.words)}': not a tip-over, and not safe either")
        items.append(f"<b>{len(rows)} of them {what}</b>: {escape(_names(rows, ctx))}. They are marked {s.name}"
                     " in section 2; their recommended speeds keep them to slews that ended ok.")
    if failing:
        rescued = [x for x in failing if x.recommended_on_deg_s == drive]
        items.append(f"With the shaper on, {len(rescued)} of these {len(failing)} are ok up to the drive max.")
    else:
        items.append(f"No simulated configuration's slew without shaping failed at full speed"
                     f" ({escape(fmt_speed(drive))}).")
    if lower:
        causes = ", ".join(o.words for o in outcome_style.order([x.off_limited_by for x in lower
                                                                  if x.off_limited_by is not None]))
        items.append(f"{len(lower)} more ended ok at full speed but a slower scanned speed failed (limited by:"
                     f" {escape(causes or 'not recorded')}): without shaping keep them to the recommended speed.")
    early = [x for x in simulated if x.status is RowStatus.OK and x.first_failure is not None]
    for outcome in outcome_style.order([x.first_failure[1] for x in early if x.first_failure is not None]):
        rows = [x for x in early if x.first_failure is not None and x.first_failure[1] is outcome]
        items.append(f"{len(rows)} more ended '{escape(outcome.words)}' without shaping at a tested speed up to full"
                     f" speed (marked {outcome_style.style(outcome).name}), though their speed scan passed:"
                     f" {escape(_names(rows, ctx))}.")
    if shaped_slow:
        items.append(f"{len(shaped_slow)} configuration(s) need a speed below the drive max even with shaping:"
                     " see the 'shaper ON' columns of section 2.")
    story = [p("Key findings", st["h2"])]
    story += [Paragraph(text, st["bullet"], bulletText="-") for text in items]
    return story


def chart_section(ctx: Layout) -> list:
    """Section 1 of ``ctx``'s advisory: the static load chart with its governing limits.

    Parameters
    ----------
    ctx : Layout
        The advisory being laid out.

    Returns
    -------
    list of Flowable
    """
    st, u, chart = ctx.st, ctx.units, ctx.advisory.chart
    n = len(chart.boom_lengths_m)
    size = 8.0 if n <= 7 else max(5.5, 8.0 * 7 / n)
    radius_w = 54.0
    col_w = (PORTRAIT_W - radius_w) / n
    head = ParagraphStyle("ch", fontName=BOLD, fontSize=size, leading=size * 1.2, alignment=1)
    heads, rows = chart_table(ctx.advisory.crane, chart, u)
    data: list[list] = [[Paragraph(f"radius ({u.length_unit})", head)] + [Paragraph(escape(h), head) for h in heads]]
    data += rows
    table = Table(data, colWidths=[radius_w] + [col_w] * n, repeatRows=1, hAlign="LEFT")
    table.setStyle(TableStyle([
        ("FONT", (0, 1), (-1, -1), FONT, size, size * 1.2),
        ("ALIGN", (0, 1), (-1, -1), "RIGHT"),
        ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
        ("GRID", (0, 0), (-1, -1), 0.4, GRID),
        ("BACKGROUND", (0, 0), (-1, 0), HEADER_FILL),
        ("BACKGROUND", (0, 1), (0, -1), HEADER_FILL),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 2),
    ]))
    hook = fmt_mass(chart.hook_mass_kg, u)
    return [
        PageBreak(),
        p("1. Static load chart", st["h1"]),
        p(f"Rated gross load ({u.mass_unit}) and boom angle (deg from horizontal) per working radius (rows) and"
           f" boom length (columns), over the whole slew working range"
           + (f", configuration {escape(ctx.crane.configuration_name)}" if ctx.crane.configuration_name else "")
           + f". Rated load = min({escape(chart.stability_formula)}, structural limits), with T the load that tips"
           f" the crane at rest over its least stable slew direction and F the boom's mass reduced to its tip"
           f" ({escape(chart.stability_rule)}). The letter after each rating names the governing"
           " limit: <b>S</b> = stability (tipping), <b>B</b> = boom strength, <b>T</b> = turntable (slew"
           " bearing) moment, <b>H</b> = hoist / hook-block capacity. A blank cell is out of reach, beyond the"
           " boom-strength table, too low for the rope to hang clear, or not workable.", st["body"]),
        table,
        Spacer(1, 6),
        p(f"<b>Gross vs net:</b> the ratings are gross. They include the hook block ({escape(hook)}) and all"
           " rigging. Net payload = rating - hook block - slings and other rigging.", st["body"]),
        p("Static only: these ratings assume the crane at rest. Slewing swings the load outward and can tip a"
           " crane that is statically safe; section 2 gives the slew speeds at which each rating holds.",
           st["body"]),
    ]


def _fit_widths(header: list[list], body: list[list], size: float, font: str, skip: set[int],
                min_widths: list[float]) -> list[float]:
    """Column widths that fit every body line (except rows in ``skip``, which wrap) without
    wrapping, and every header word; at least ``min_widths``."""
    widths = list(min_widths)
    pad = 10.0  # the table's cell padding, 4 pt a side, and a little air
    for j, line in enumerate(body):
        if j in skip:
            continue
        for i, text in enumerate(line):
            if isinstance(text, str):
                for part in text.split("\n"):
                    widths[i] = max(widths[i], stringWidth(part, font, size) + pad)
    for row in header:
        for i, item in enumerate(row):
            if isinstance(item, str) and i < len(widths):
                longest = max((stringWidth(w, BOLD, size) for w in item.split()), default=0.0)
                widths[i] = max(widths[i], longest + pad)
    return widths


def _note_text(ctx: Layout, row: EnvelopeRow) -> str:
    """Why a cell was not simulated, in the report's units."""
    if row.reason is NotSimulated.LOAD_ON_GROUND:
        tip = ctx.crane.pose(row.boom_length_m, row.radius_m).tip_z
        return (f"{row.reason.describe()} (boom tip {fmt_length(tip, ctx.units)} high,"
                f" rope {fmt_length(ctx.crane.rope_length, ctx.units)})")
    return row.reason.describe() if row.reason is not None else "not simulated"
