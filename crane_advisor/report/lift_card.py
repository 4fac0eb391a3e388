"""The operator's one-page cab card of a checked lift (A5 landscape, in type readable at arm's
length): the slew limits as joystick percentages, what not to do, the wind to stop at and
the rope the shaper is set for.
"""

from __future__ import annotations

import datetime as _dt
import io

from reportlab.lib import colors
from reportlab.lib.pagesizes import A5, landscape
from reportlab.pdfgen.canvas import Canvas

from crane_advisor import __version__
from crane_advisor.core.display import wind_limit_text
from crane_advisor.core.formatting import UnitSystem, fmt_length
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.side_load import AdviceLimit
from crane_advisor.lift.outcome import Lift
from crane_advisor.lift.speeds import reserve_statement
from crane_advisor.report import outcome_style
from crane_advisor.report.lift_pages import BOLD, FONT, RED
from crane_advisor.report.lift_text import band_text, limit_outcome, limit_text, resets_text, speed_text
from crane_advisor.report.render import finding_text, gross_terms, load_text

__all__ = ["render_card", "card_lines"]


def card_lines(lift: Lift, units: UnitSystem) -> dict[str, object]:
    """What the cab card says, as text: the header, the two slew limits, the warnings.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    dict
        ``header`` (list of str), ``permitted`` (bool), ``slew`` (list of (label, percent
        text, speed text)), ``limits`` (list of (limit text, Outcome or None)), one per ``slew``:
        what set each limit ('limited by: drive overpowered above 6.6 deg/s') and its outcome,
        ``warnings`` (list of str), ``reasons`` (list of str), ``footer`` (str).
    """
    r, crane = lift.request, lift.crane
    terms, gross = gross_terms(lift, units)
    header = [
        crane.name,
        *([f"Configuration: {crane.configuration_name}"] if crane.configuration_name else []),
        f"Boom {fmt_length(r.boom_length_m, units)}   Radius {fmt_length(r.radius_m, units)}   Rope"
        f" {fmt_length(crane.rope_length, units)}   Slew {r.start_deg:g} to {r.end_deg:g} deg",
        f"Gross load {gross} ({', '.join(f'{name} {mass}' for name, mass in terms)})",
        f"Load as given: {load_text(lift, units)}",
    ]
    slew: list[tuple[str, str, str]] = []
    limits_text: list[tuple[str, Outcome | AdviceLimit | None]] = []
    warnings: list[str] = []
    banner = crane.provenance.kind.banner
    if banner is not None:
        header.insert(0, banner)
    has_shaper = crane.spec.slew.input_shaper
    if lift.shaped is not None and lift.unshaped is not None:
        rows = ((("Shaper ON", lift.shaped), ("Shaper OFF", lift.unshaped)) if has_shaper
                else (("Slew", lift.unshaped),))
        drive = lift.drive_max_deg_s
        for label, limits in rows:
            if limits.recommended_deg_s > 0:
                slew.append((label, f"{limits.joystick_percent} %", speed_text(limits.recommended_deg_s)))
            else:
                slew.append((label, "DO NOT SLEW", "no safe speed found"))
            limits_text.append((limit_text(limits, drive), limit_outcome(limits, drive)))
        off = lift.unshaped
        if has_shaper and 0 < off.recommended_deg_s and off.joystick_percent < 100:
            cause = "" if off.limited_by is None else f": {off.limited_by.words} above it"
            warnings.append(f"Do not slew unshaped above {off.joystick_percent} %"
                            f" ({speed_text(off.recommended_deg_s)}){cause}")
        elif has_shaper and off.recommended_deg_s <= 0:
            warnings.append("Do not slew with the shaper OFF")
        elif not has_shaper and lift.shaped.recommended_deg_s > off.recommended_deg_s:
            warnings.append(f"This crane's slew drive has no input shaper; with one, up to"
                            f" {lift.shaped.joystick_percent} % ({speed_text(lift.shaped.recommended_deg_s)})")
    wind = lift.wind
    if not lift.permitted:
        warnings = ["Do not make this lift: re-plan it (see the lift plan)"]
    if lift.slope_note is not None:
        warnings.append(lift.slope_note[0].upper() + lift.slope_note[1:])
    warnings.append(f"Stop lifting in gusts above {wind_limit_text(wind.permissible_m_s, units)} at the boom tip"
                    f" (a mean wind at 10 m of {wind_limit_text(wind.permissible_mean_m_s, units)})")
    band = lift.rope_band_m
    if band is not None and has_shaper:
        warnings.append(f"Shaper set for a {fmt_length(crane.rope_length, units)} rope: re-set it if the rope leaves"
                        f" {band_text(band, units)}")
        resets = resets_text(lift, units)
        if resets is not None:
            warnings.append(resets[0].upper() + resets[1:])
    footer = (f"Checked with crane-advisor {__version__} ({r.engine.value});"
              f" stability {reserve_statement(r.reserve)}, no pad lift-off. The maker's load"
              " chart and the lift plan govern.")
    return {"header": header, "permitted": lift.permitted, "slew": slew, "limits": limits_text, "warnings": warnings,
            "reasons": [finding_text(f, units) for f in lift.reasons], "footer": footer}


def render_card(lift: Lift, units: UnitSystem, date: _dt.date) -> bytes:
    """The one-page cab card (A5 landscape), in type readable at arm's length.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.
    date : datetime.date
        Printed on the card.

    Returns
    -------
    bytes
        A PDF.
    """
    lines = card_lines(lift, units)
    buffer = io.BytesIO()
    width, height = landscape(A5)
    c = Canvas(buffer, pagesize=(width, height), invariant=1, pageCompression=1)
    c.setTitle(f"Cab card: {lift.crane.name}")
    c.setAuthor(f"crane-advisor {__version__}")
    c.setCreator(f"crane-advisor {__version__}")
    m = 28
    y = height - m - 4
    c.setFont(BOLD, 16)
    header = lines["header"]
    assert isinstance(header, list)
    c.drawString(m, y, _fit(c, header[0], BOLD, 16, width - 2 * m - 90))
    c.setFont(FONT, 10)
    c.drawRightString(width - m, y, date.isoformat())
    for text in header[1:]:
        y -= 16
        c.setFont(FONT, 12)
        c.drawString(m, y, _fit(c, text, FONT, 12, width - 2 * m))
    y -= 12
    c.setStrokeColor(colors.black)
    c.setLineWidth(1.5)
    c.line(m, y, width - m, y)
    if not lines["permitted"]:
        y -= 44
        c.setFillColor(RED)
        c.setFont(BOLD, 36)
        c.drawString(m, y, "LIFT NOT PERMITTED")
        c.setFillColor(colors.black)
        reasons = lines["reasons"]
        assert isinstance(reasons, list)
        for text in reasons:
            for part in _wrap(c, text, FONT, 12, width - 2 * m):
                y -= 17
                c.setFont(FONT, 12)
                c.drawString(m, y, part)
    else:
        y -= 30
        c.setFont(BOLD, 20)
        c.drawString(m, y, "SLEW MAX (joystick)")
        slew, limits = lines["slew"], lines["limits"]
        assert isinstance(slew, list) and isinstance(limits, list)
        for (label, percent, speed), (limit, outcome) in zip(slew, limits, strict=True):
            y -= 42
            c.setFillColor(colors.black)
            c.setFont(BOLD, 34)
            c.drawString(m, y, label)
            # the limit on the colour of the outcome that set it (red only for tipped)
            face = colors.white if outcome is None else colors.HexColor(outcome_style.colour(outcome))
            ink = colors.black if outcome is None or outcome_style.text_colour(outcome) == "black" else colors.white
            box = c.stringWidth(percent, BOLD, 34)
            c.setFillColor(face)
            c.rect(m + 370 - box - 6, y - 7, box + 12, 36, stroke=0, fill=1)
            c.setFillColor(ink)
            c.drawRightString(m + 370, y, percent)
            c.setFillColor(colors.black)
            c.setFont(FONT, 14)
            c.drawString(m + 385, y + 2, speed)
            y -= 16
            c.setFillColor(face)
            c.rect(m + 12, y - 2, 10, 10, stroke=0, fill=1)
            c.setFillColor(colors.black)
            c.setFont(BOLD, 12)
            c.drawString(m + 28, y, limit)
        y -= 10
    c.setLineWidth(1)
    c.line(m, y - 6, width - m, y - 6)
    y -= 6
    warnings = lines["warnings"]
    assert isinstance(warnings, list)
    for text in warnings:
        size = 16 if text.startswith("Do not") else 14
        font = BOLD if text.startswith("Do not") else FONT
        for part in _wrap(c, text, font, size, width - 2 * m):
            y -= size + 6
            c.setFont(font, size)
            # red for the lift as a whole; a slew limit's warning in black (red is a tip-over's colour)
            c.setFillColor(RED if text.startswith("Do not make") else colors.black)
            c.drawString(m, y, part)
    c.setFillColor(colors.HexColor("#333333"))
    footer = lines["footer"]
    assert isinstance(footer, str)
    fy = m - 6
    for part in reversed(_wrap(c, footer, FONT, 8, width - 2 * m)):
        c.setFont(FONT, 8)
        c.drawString(m, fy, part)
        fy += 10
    c.showPage()
    c.save()
    return buffer.getvalue()


def _fit(c: Canvas, text: str, font: str, size: float, width: float) -> str:
    """``text`` cut with an ellipsis to fit ``width`` pt."""
    if c.stringWidth(text, font, size) <= width:
        return text
    while text and c.stringWidth(text + "...", font, size) > width:
        text = text[:-1]
    return text + "..."


def _wrap(c: Canvas, text: str, font: str, size: float, width: float) -> list[str]:
    """``text`` broken into lines of at most ``width`` pt at word boundaries."""
    lines: list[str] = []
    current = ""
    for word in text.split():
        trial = f"{current} {word}".strip()
        if current and c.stringWidth(trial, font, size) > width:
            lines.append(current)
            current = word
        else:
            current = trial
    return lines + ([current] if current else [])
