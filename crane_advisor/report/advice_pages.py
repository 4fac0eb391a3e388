"""The advice pages of the advisory PDF: title block with the key findings and the
colour key, the static load chart, and the slew-speed advisory: the recommendation
table first, then the failure map, the details and the figures per boom length.

Every colour is a slew outcome's (:mod:`crane_advisor.report.outcome_style`), the same in
the tables and the figures; only ``tipped`` (red) is worded as a tip-over; grey = not
simulated. Each recommended speed says which outcome set it ("limited by")."""

from __future__ import annotations

from xml.sax.saxutils import escape

from reportlab.lib import colors
from reportlab.lib.styles import ParagraphStyle
from reportlab.platypus import CondPageBreak, KeepTogether, Paragraph, Spacer, Table, TableStyle

from crane_advisor.core.display import (
    fmt_angle,
    fmt_fixed,
    fmt_percent,
    fmt_rpm,
    fmt_seconds,
    fmt_speed,
    fmt_speed_rpm,
)
from crane_advisor.core.formatting import fmt_length, fmt_mass
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.side_load import AdviceLimit
from crane_advisor.report import outcome_style
from crane_advisor.report.advisory import RowAdvice, RowStatus
from crane_advisor.report.front_pages import _fit_widths, _note_text
from crane_advisor.report.layout import (
    BOLD,
    FONT,
    GRID,
    HEADER_FILL,
    PORTRAIT_W,
    Layout,
    p,
)
from crane_advisor.report.outcome_style import at_speed_word
from crane_advisor.report.outcome_table import colour_key, outcome_cell

__all__ = ["advisory_section", "status_text", "limit_text", "limit_outcome"]


def status_text(advice: RowAdvice) -> str:
    """The result column of ``advice``'s row: what the slews without the shaper showed up
    to the drive max, by outcome: '<outcome> at full speed' when the full-speed slew failed
    (only ``tipped`` is 'TIPS'), 'reduced speed' when a slower scanned speed failed, the
    first failed tested speed ('lifts at 75 %'), or 'ok'.

    Parameters
    ----------
    advice : RowAdvice
        One chart cell's advice.

    Returns
    -------
    str
    """
    if advice.status is RowStatus.NOT_SIMULATED:
        return "not simulated"
    if advice.status is RowStatus.FAILS_AT_FULL_SPEED:
        assert advice.full_speed is not None
        return f"{at_speed_word(advice.full_speed)} at full speed"
    if advice.status is RowStatus.REDUCED_SPEED:
        return "reduced speed"
    if advice.first_failure is not None:
        fraction, outcome = advice.first_failure
        return f"{at_speed_word(outcome)} at {fmt_percent(fraction)}"
    return "ok"


def limit_outcome(recommended_deg_s: float, limited_by: Outcome | AdviceLimit | None,
                  drive_max_deg_s: float) -> Outcome | AdviceLimit | None:
    """The outcome that colours a recommended speed: ``ok`` at the drive max, else the one
    that set it (None: not recorded).

    Parameters
    ----------
    recommended_deg_s : float
        The recommended speed, deg/s (0: none safe).
    limited_by : Outcome, AdviceLimit or None
        What set it (the scan's ``limited_by``).
    drive_max_deg_s : float
        The drive's max slew speed, deg/s.

    Returns
    -------
    Outcome, AdviceLimit or None
    """
    return Outcome.OK if recommended_deg_s >= drive_max_deg_s else limited_by


def limit_text(recommended_deg_s: float, limited_by: Outcome | AdviceLimit | None, drive_max_deg_s: float) -> str:
    """What set a recommended speed, in words: 'drive max', or the outcome of the slowest
    failed slew above it ('drive overpowered'; only ``tipped`` is 'TIPPED').

    Parameters
    ----------
    recommended_deg_s : float
        The recommended speed, deg/s (0: none safe).
    limited_by : Outcome or None
        What set it (the scan's ``limited_by``).
    drive_max_deg_s : float
        The drive's max slew speed, deg/s.

    Returns
    -------
    str
    """
    if recommended_deg_s >= drive_max_deg_s:
        return "drive max"
    return "-" if limited_by is None else limited_by.words


def _table(data: list[list], widths: list[float], style: list, header_rows: int, size: float) -> Table:
    base = [
        ("FONT", (0, header_rows), (-1, -1), FONT, size, size * 1.2),
        ("ALIGN", (0, header_rows), (-1, -1), "RIGHT"),
        ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
        ("GRID", (0, 0), (-1, -1), 0.4, GRID),
        ("BACKGROUND", (0, 0), (-1, header_rows - 1), HEADER_FILL),
        ("TOPPADDING", (0, 0), (-1, -1), 2),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 2.5),
        ("LEFTPADDING", (0, 0), (-1, -1), 4),
        ("RIGHTPADDING", (0, 0), (-1, -1), 4),
    ]
    table = Table(data, colWidths=widths, repeatRows=header_rows, hAlign="LEFT")
    table.setStyle(TableStyle(base + style))
    return table


def _fit(header: list[list], body: list[list], skip: set[int], min_widths: list[float],
         size: float, smallest: float) -> tuple[list[float], float]:
    """Column widths and the largest font size (from ``size`` down to ``smallest``) at
    which the table fits the portrait frame; spare width spread over the columns."""
    while True:
        widths = _fit_widths(header, body, size, FONT, skip, min_widths)
        if sum(widths) <= PORTRAIT_W or size <= smallest:
            break
        size -= 0.25
    spare = max(0.0, PORTRAIT_W - sum(widths))
    return [w + spare / len(widths) for w in widths], size


def _recommendation_table(ctx: Layout) -> Table:
    """Boom, radius, rated load, the recommended max slew speed shaper OFF and ON (deg/s,
    % of the drive max and the outcome that set it) and what the unshaped slews showed, one
    row per chart cell, each in its outcome's colour."""
    u, drive = ctx.units, ctx.drive_max
    head0 = [f"boom ({u.length_unit})", f"radius ({u.length_unit})", f"rated load ({u.mass_unit}, gross)",
             "shaper OFF", "", "", "shaper ON", "", "", "without the shaper, up to full speed"]
    head1 = ["", "", "", "max slew speed", "% of max", "limited by", "max slew speed", "% of max", "limited by", ""]
    body: list[list] = []
    style: list = []
    bold: list[tuple[tuple[int, int], tuple[int, int]]] = []
    notes: set[int] = set()
    for advice in ctx.advisory.rows:
        row, i = advice.row, len(body) + 2
        line: list = [fmt_length(row.boom_length_m, u), fmt_length(row.radius_m, u), fmt_mass(row.rated_load_kg, u)]
        if advice.status is RowStatus.NOT_SIMULATED:
            notes.add(len(body))
            body.append(line + [_note_text(ctx, row)] + [""] * 6)
            style += [("SPAN", (3, i), (-1, i))] + outcome_cell(None, (3, i), (-1, i))
            continue
        for column, rec, by in ((3, advice.recommended_off_deg_s, advice.off_limited_by),
                                (6, advice.recommended_on_deg_s, advice.on_limited_by)):
            assert rec is not None
            line += ["none safe:", "do not slew"] if rec <= 0 else [fmt_speed(rec), fmt_percent(rec / drive)]
            line.append(limit_text(rec, by, drive))
            outcome = limit_outcome(rec, by, drive)
            style += outcome_cell(outcome, (column, i), (column + 2, i))
            if outcome is not Outcome.OK:
                bold.append(((column, i), (column + 2, i)))
        outcome = advice.result(drive)
        line.append(status_text(advice))
        style += outcome_cell(outcome, (9, i))
        if outcome is not None and outcome.is_tip_over:
            bold.append(((9, i), (9, i)))
        body.append(line)
    widths, size = _fit([head0, head1], body, notes, [34.0] * 9 + [70.0], 8.5, 7.0)
    style += [("FONT", a, b, BOLD, size, size * 1.2) for a, b in bold]
    head_st = ParagraphStyle("rh", fontName=BOLD, fontSize=size, leading=size * 1.2, alignment=1)
    note_st = ParagraphStyle("rn", fontName=FONT, fontSize=size - 1.5, leading=(size - 1.5) * 1.15)
    data = [[Paragraph(escape(t), head_st) for t in head0], [Paragraph(escape(t), head_st) for t in head1]]
    for j, line in enumerate(body):
        data.append(line[:3] + [Paragraph(escape(line[3]), note_st)] + line[4:] if j in notes else line)
    style = [("SPAN", (3, 0), (5, 0)), ("SPAN", (6, 0), (8, 0)), ("SPAN", (0, 0), (0, 1)), ("SPAN", (1, 0), (1, 1)),
             ("SPAN", (2, 0), (2, 1)), ("SPAN", (9, 0), (9, 1)), ("ALIGN", (9, 2), (9, -1), "CENTER"),
             ("ALIGN", (5, 2), (5, -1), "CENTER"), ("ALIGN", (8, 2), (8, -1), "CENTER"),
             ("LINEAFTER", (2, 0), (2, -1), 1.2, colors.black), ("LINEAFTER", (5, 0), (5, -1), 1.2, colors.black),
             ("LINEAFTER", (8, 0), (8, -1), 1.2, colors.black)] + style
    return _table(data, widths, style, 2, size)


def _details_table(ctx: Layout) -> Table:
    """Per simulated configuration: the max safe speed without and with the shaper
    (deg/s and rpm; '>=' = safe to the scan limit), and the peak swing and 90 deg time
    of the slew at that speed."""
    u, drive = ctx.units, ctx.drive_max
    shaper = ctx.advisory.shaper.name.upper()
    head0 = ["", "", "WITHOUT the shaper", "", "", f"WITH the shaper ({shaper})", "", ""]
    head1 = [f"boom ({u.length_unit})", f"radius ({u.length_unit})", "max safe speed", "peak swing", "90 deg time",
             "max safe speed", "peak swing", "90 deg time"]
    body: list[list] = []
    style: list = []
    for advice in ctx.advisory.rows:
        row = advice.row
        if advice.status is RowStatus.NOT_SIMULATED:
            continue
        i = len(body) + 2
        line: list = [fmt_length(row.boom_length_m, u), fmt_length(row.radius_m, u)]
        for column, scan in ((2, row.unshaped), (5, row.shaped)):
            assert scan is not None
            line += [fmt_speed_rpm(scan.max_safe_speed_deg_s, scan.scan_limited), fmt_angle(scan.peak_swing_deg),
                     fmt_seconds(scan.completion_time_s)]
            style += outcome_cell(limit_outcome(min(scan.max_safe_speed_deg_s, drive), scan.limited_by, drive),
                                  (column, i))
        body.append(line)
    widths, size = _fit([head0, head1], body, set(), [34.0] * 8, 8.0, 6.5)
    head_st = ParagraphStyle("dh", fontName=BOLD, fontSize=size, leading=size * 1.2, alignment=1)
    data = [[Paragraph(escape(t), head_st) for t in head0], [Paragraph(escape(t), head_st) for t in head1]] + body
    style = [("SPAN", (0, 0), (1, 0)), ("SPAN", (2, 0), (4, 0)), ("SPAN", (5, 0), (7, 0)),
             ("LINEAFTER", (1, 0), (1, -1), 1.2, colors.black), ("LINEAFTER", (4, 0), (4, -1), 1.2, colors.black)
             ] + style
    return _table(data, widths, style, 2, size)


def _map_table(ctx: Layout) -> Table:
    """Per simulated configuration: each failure-map slew (unshaped, at a fraction of the
    drive max) with its minimum stability margin, and the margins of the slews at the max
    safe speeds."""
    u, env = ctx.units, ctx.envelope
    fractions = sorted(env.settings.speed_fractions)
    head0 = ["", "", "failure map: slews WITHOUT the shaper, result and min stability margin"] + [""] * (
        len(fractions) - 1) + ["min stability margin at the max safe speed", ""]
    head1 = [f"boom ({u.length_unit})", f"radius ({u.length_unit})"]
    head1 += [f"at {fmt_percent(f)} = {fmt_speed(f * ctx.drive_max)}" for f in fractions]
    head1 += ["without the shaper", "with the shaper"]
    body: list[list] = []
    style: list = []
    n = len(fractions)
    for advice in ctx.advisory.rows:
        row = advice.row
        if advice.status is RowStatus.NOT_SIMULATED or row.failure_map is None:
            continue
        i = len(body) + 2
        line: list = [fmt_length(row.boom_length_m, u), fmt_length(row.radius_m, u)]
        for j, f in enumerate(fractions):
            point = row.failure_map[f"{f:g}"]
            word = at_speed_word(point.outcome)
            untold = point.outcome in (Outcome.TIPPED, Outcome.NOT_FINISHED)  # no margin worth printing
            line.append(word if untold else f"{word} {fmt_fixed(point.min_stability_margin)}")
            style += outcome_cell(point.outcome, (2 + j, i))
        for scan in (row.unshaped, row.shaped):
            assert scan is not None
            line.append(fmt_fixed(scan.min_stability_margin))
        body.append(line)
    widths, size = _fit([head0, head1], body, set(), [40.0] * (4 + n), 8.0, 6.5)
    head_st = ParagraphStyle("mh", fontName=BOLD, fontSize=size, leading=size * 1.2, alignment=1)
    data = [[Paragraph(escape(t), head_st) for t in head0], [Paragraph(escape(t), head_st) for t in head1]] + body
    style = [("SPAN", (0, 0), (1, 0)), ("SPAN", (2, 0), (1 + n, 0)), ("SPAN", (2 + n, 0), (3 + n, 0)),
             ("ALIGN", (2, 2), (1 + n, -1), "CENTER"),
             ("LINEAFTER", (1, 0), (1, -1), 1.2, colors.black),
             ("LINEAFTER", (1 + n, 0), (1 + n, -1), 1.2, colors.black)] + style
    return _table(data, widths, style, 2, size)


def _word_list(outcomes: list[Outcome | AdviceLimit], suffix: str = "") -> str:
    """What each of ``outcomes`` is printed as, its colour and meaning, for a caption."""
    styles = [outcome_style.style(o) for o in outcome_style.order(outcomes)]
    return "; ".join(f"'{escape(x.at_speed + suffix)}' ({x.name}): {escape(x.meaning)}" for x in styles)


def _outcomes_shown(ctx: Layout) -> list[Outcome | AdviceLimit]:
    """The outcomes the recommendation table and the failure map show."""
    drive, shown = ctx.drive_max, set[Outcome | AdviceLimit]()
    for advice in ctx.advisory.rows:
        if advice.status is RowStatus.NOT_SIMULATED:
            continue
        shown |= {o for o in (advice.result(drive), advice.off_limited_by, advice.on_limited_by) if o is not None}
        speeds = (advice.recommended_off_deg_s, advice.recommended_on_deg_s)
        shown |= {Outcome.OK for r in speeds if (r or 0.0) >= drive}
        shown |= {point.outcome for point in (advice.row.failure_map or {}).values()}
    return outcome_style.order(shown)


def advisory_section(ctx: Layout) -> list:
    """Section 2 of ``ctx``'s advisory: the recommendation table, the failure map, the
    details, and the figures per boom length.

    Parameters
    ----------
    ctx : Layout
        The advisory being laid out.

    Returns
    -------
    list of Flowable
    """
    st, u, env, drive = ctx.st, ctx.units, ctx.envelope, ctx.drive_max
    s = env.settings
    scan_top = s.scan_limit * drive
    shown = _outcomes_shown(ctx)
    story = [
        KeepTogether([p("2. Slew-speed advisory", st["h1"]),
        p(f"<b>Recommended max slew speed</b> = min(max safe speed, drive max {escape(fmt_speed(drive))} ="
          f" {escape(fmt_rpm(drive))}), for a {s.end_deg - s.start_deg:g} deg slew from rest to rest at the rated"
          " load of section 1. Use the <b>shaper OFF</b> columns when the input shaper is off and the <b>shaper"
          " ON</b> columns when it is on; bold = below the drive max. <b>Limited by</b>: what set the speed, the"
          " drive max or the outcome of the slowest failed slew above it, in that outcome's colour. The last"
          " column says how the slews without the shaper ended at the tested speeds up to full speed (every"
          " outcome but ok is a failure and none of them is safe; only a slew that tipped is called a tip-over);"
          " the recommended speeds keep every row to slews that ended ok. '% of max' = % of the drive max.",
          st["body"]),
        _recommendation_table(ctx), Spacer(1, 3), colour_key(PORTRAIT_W, 7.5, shown)]),
        Spacer(1, 8),
    ]
    fractions = ", ".join(escape(fmt_percent(f)) for f in sorted(s.speed_fractions))
    story.append(KeepTogether([
        p("Fig. 3a - failure map", st["h2"]),
        ctx.slot("failure_map", PORTRAIT_W, 330),
        p(f"Each cell: the rated load, and the result of the slews without the shaper at {fractions} of the drive"
          f" max ({escape(fmt_speed(drive))}): per failed outcome the lowest of these speeds at which it"
          f" happened ({_word_list([o for o in shown if o.failure], ' x %') or 'none failed here'});"
          " '... &lt; 100 %': none of them failed, but the speed scan between them did, with this outcome;"
          " 'ok': none. The fill is"
          " the colour of the last column of the table above; the squares along a cell's foot are each tested speed's"
          " outcome, slowest left.", st["caption"]),
    ]))
    story += [
        CondPageBreak(200),
        p("2.2 Details: max safe speeds", st["h2"]),
        p(f"<b>Max safe speed</b>: every commanded speed scanned up to it ({escape(s.scan_words)} of the drive max)"
          " ended ok"
          + (" or with a side lifted (the seed's criterion)" if s.reserve is None else "") + "."
          " Failures do not grow steadily with speed, so a speed above a failed one is never reported safe."
          f" <b>'&gt;='</b>: safe up to the scan limit ({escape(fmt_speed(scan_top))} = {s.scan_limit:g} x drive"
          " max), the true limit is higher. Peak swing (rope angle from vertical) and the 90 deg completion time"
          " are those of the slew at the max safe speed itself, which can be above the drive max. Green (ok): at"
          " or above the drive max; below it, the colour of the outcome that set it.", st["small"]),
        _details_table(ctx),
        Spacer(1, 8),
        CondPageBreak(160),
        p("2.3 Details: failure-map slews and stability margins", st["h2"]),
        p("Stability margin: the ground reaction's centre of pressure to the nearest tipping line, relative to"
          " the crane at rest (1 = as at rest, 0 = on the tipping line: a side of the carrier lifts). Each slew"
          f" is named and coloured by its outcome: {_word_list(shown)}.", st["small"]),
        _map_table(ctx),
    ]
    story.append(CondPageBreak(250))
    for k, length in enumerate(env.simulated_lengths):
        name = escape(fmt_length(length, u))
        story += [
            KeepTogether(([p("2.4 Dynamic limits and shaped vs unshaped, per boom length", st["h1"])] if k == 0 else [])
                         + [p(f"Boom {name}", st["h2"]),
                            ctx.slot(f"fig4_{length!r}", PORTRAIT_W, 350, min_scale=0.75, reserve=40),
                            p(f"Fig. 4, boom {name}. Top: max safe slew speed per radius without (purple) and with"
                              " (blue) the shaper, against the drive max (triangles: safe to the scan limit, the"
                              " true limit is higher). Middle and bottom: peak swing and 90 deg completion time of"
                              " the slew at that speed.", st["caption"])]),
            KeepTogether([
                ctx.slot(f"fig7_{length!r}", PORTRAIT_W, 245, min_scale=0.75, reserve=40),
                p(f"Fig. 7, boom {name}. Bars: max safe slew speed without and with the shaper (dotted: safe up to"
                  " the scan limit). Above the bars: the 90 deg completion time with the shaper compared with"
                  " without it, each at its own max safe speed: 'x % longer' = the shaped slew takes x % more"
                  " time (slower), 'x % shorter' = it is done sooner.", st["caption"]),
            ]),
        ]
    return story
