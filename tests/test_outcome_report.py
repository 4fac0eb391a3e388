"""Every table, plot, PDF, card and JSON names a slew by its outcome, in one colour per
outcome (issue 23, item 2): only ``tipped`` is worded ("TIPS") or drawn (red) as a tip-over,
none of the failures is called safe, and each limit says which outcome set it.

The colours and words are written out here, not imported, so that a change of the tool's
shows up as a failing test. Constructed failure points and scans stand in for simulations
where one would be slow; one real lab envelope (pendulum engine, 0.9144 m boom) runs end to
end through ``report``.
"""

from __future__ import annotations

import csv
import io
import json

import pytest
from matplotlib.colors import to_rgba
from pypdf import PdfReader
from rich.console import Console

from crane_advisor.cli import main
from crane_advisor.cli.envelope import _failure_grid
from crane_advisor.core.formatting import UnitSystem
from crane_advisor.crane_spec.loading import load_spec
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.envelope import Envelope, EnvelopeRow, EnvelopeSettings, FailurePoint, ScanResult
from crane_advisor.lift.outcome import SpeedLimits
from crane_advisor.report import outcome_style
from crane_advisor.report.advice_pages import limit_text, status_text
from crane_advisor.report.advisory import RowStatus, advise_row, build_advisory
from crane_advisor.report.envelope_plots import failure_map_figure
from crane_advisor.report.lift_text import limit_outcome
from crane_advisor.report.lift_text import limit_text as lift_limit_text
from crane_advisor.report.pdf import render_report
from crane_advisor.statics.chart import load_chart
from crane_advisor.statics.crane import Crane

from .conftest import LAB

SI = UnitSystem("si")
DRIVE = 30.1  # the lab crane's drive max, deg/s
BOOM = 0.9144
RADII = (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)  # the lab chart's cells on the 0.9144 m boom

COLOURS = {"ok": "#2e7d32", "reserve_lost": "#f9a825", "lifted": "#ef6c00", "tipped": "#c62828",
           "drive_overpowered": "#00838f", "target_not_reached": "#546e7a", "not_finished": "#6d4c41"}
#: The word printed for a slew of each outcome at a speed.
AT_SPEED = {"ok": "ok", "reserve_lost": "reserve lost", "lifted": "lifts", "tipped": "TIPS",
            "drive_overpowered": "drive overpowered", "target_not_reached": "target not reached",
            "not_finished": "not finished"}
WORDS = {"ok": "ok", "reserve_lost": "reserve lost", "lifted": "a side lifted", "tipped": "TIPPED",
         "drive_overpowered": "drive overpowered", "target_not_reached": "target not reached",
         "not_finished": "not finished"}


def _point(fraction: float, outcome: str) -> FailurePoint:
    return FailurePoint(speed_deg_s=round(fraction * DRIVE, 6), tipped=outcome == "tipped",
                        min_stability_margin=0.0 if outcome in ("lifted", "tipped") else 0.4, outcome=outcome)


def _scan(speed: float, by: str | None) -> ScanResult:
    return ScanResult(max_safe_speed_deg_s=speed, scan_limited=by is None, limited_by=by, peak_swing_deg=2.0,
                      completion_time_s=4.0, residual_swing_deg=1.0, min_stability_margin=0.3)


def _row(radius: float, full: str, limit: float | None = None) -> EnvelopeRow:
    """A cell whose unshaped slews were ok at 50 % and 75 % and ended ``full`` at full speed;
    the unshaped scan limited by the same outcome below the drive max (``limit``)."""
    by = None if full == "ok" else full
    speed = 2 * DRIVE if by is None else (limit if limit is not None else 0.8 * DRIVE)
    return EnvelopeRow(boom_length_m=BOOM, radius_m=radius, load_kg=0.3, rated_load_kg=0.3,
                       failure_map={"0.5": _point(0.5, "ok"), "0.75": _point(0.75, "ok"), "1": _point(1.0, full)},
                       unshaped=_scan(speed, by), shaped=_scan(2 * DRIVE, None))


def _envelope(rows: list[EnvelopeRow]) -> Envelope:
    return Envelope(crane="test crane", spec_digest="0" * 64, max_speed_deg_s=DRIVE,
                    settings=EnvelopeSettings(engine="pendulum", reserve=0.25), rows=rows)


#: The side-load limit beside the outcomes (crane_advisor.dynamics.side_load): its own colour and words.
SIDE_LOAD = ("side_load", "#6a1b9a", "boom side load over its limit", "side load over")


def test_one_colour_and_word_per_outcome():
    assert {o.value for o in outcome_style.STYLES} == set(COLOURS) | {SIDE_LOAD[0]}
    name, colour, words, at_speed = SIDE_LOAD
    side = outcome_style.style(name)
    assert (side.colour, side.words, side.at_speed) == (colour, words, at_speed)
    assert colour not in COLOURS.values() and "TIP" not in words + at_speed
    assert outcome_style.rich_style(name) == colour  # never bold: not a tip-over
    for outcome in Outcome:
        s = outcome_style.style(outcome)
        assert s.colour == COLOURS[outcome.value] == outcome_style.colour(outcome.value)
        assert s.words == WORDS[outcome.value] == outcome.words
        assert outcome_style.at_speed_word(outcome) == AT_SPEED[outcome.value]
        assert COLOURS[outcome.value] in outcome_style.rich_style(outcome)
    assert len(set(COLOURS.values())) == len(COLOURS)  # one colour each
    tip_words = [o for o in Outcome if "TIP" in outcome_style.at_speed_word(o) + o.words]
    assert tip_words == [Outcome.TIPPED]


def test_failure_map_point_of_each_outcome_has_its_colour_and_word():
    """One cell per outcome (its full-speed slew): the cell and its full-speed square in the
    outcome's colour, its word in the cell, and the legend lists exactly the outcomes drawn."""
    chart = load_chart(Crane.from_spec(load_spec(LAB))).restricted([BOOM])
    outcomes = [o.value for o in Outcome]
    env = _envelope([_row(r, o) for r, o in zip(RADII, outcomes, strict=True)])
    fig = failure_map_figure(chart, env)
    ax = fig.axes[0]
    patches = {p.get_gid(): p for p in ax.patches if p.get_gid()}
    texts = [" ".join(t.get_text().split()) for t in ax.texts]  # one per cell, left to right
    assert len(texts) == len(RADII)
    for radius, outcome, text in zip(RADII, outcomes, texts, strict=True):
        cell = patches[f"cell {BOOM:g} {radius:g}"]
        assert cell.get_facecolor() == to_rgba(COLOURS[outcome]), outcome
        assert patches[f"point {BOOM:g} {radius:g} 1"].get_facecolor() == to_rgba(COLOURS[outcome])
        assert patches[f"point {BOOM:g} {radius:g} 0.5"].get_facecolor() == to_rgba(COLOURS["ok"])
        assert text.endswith("ok" if outcome == "ok" else f"{AT_SPEED[outcome]} 100 %"), (outcome, text)
    assert sum("TIPS" in t for t in texts) == 1  # only the tipped cell
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == [f"{name} = {WORDS[o]}" for o, name in zip(
        COLOURS, ("green", "amber", "orange", "red", "teal", "slate", "brown"), strict=True)]


def test_a_drive_overpowered_row_is_not_worded_a_tip_over():
    """A row whose full-speed slew was drive_overpowered fails at full speed, says so by
    outcome, and its limit says which outcome set it; nothing calls it a tip-over."""
    settings = EnvelopeSettings(engine="pendulum", reserve=0.25)
    advice = advise_row(_row(0.5, "drive_overpowered", limit=6.6), settings, DRIVE)
    assert advice.status is RowStatus.FAILS_AT_FULL_SPEED
    assert advice.full_speed is Outcome.DRIVE_OVERPOWERED is advice.off_limited_by
    assert advice.result(DRIVE) is Outcome.DRIVE_OVERPOWERED
    assert status_text(advice) == "drive overpowered at full speed"
    assert limit_text(advice.recommended_off_deg_s, advice.off_limited_by, DRIVE) == "drive overpowered"
    assert limit_text(advice.recommended_on_deg_s, advice.on_limited_by, DRIVE) == "drive max"
    tipped = advise_row(_row(0.5, "tipped"), settings, DRIVE)
    assert status_text(tipped) == "TIPS at full speed"
    lifted = advise_row(_row(0.5, "lifted"), settings, DRIVE)
    assert status_text(lifted) == "lifts at full speed"


def _limits(recommended: float, by: Outcome | None) -> SpeedLimits:
    return SpeedLimits(command=CommandKind.UNSHAPED, max_safe_deg_s=recommended, limited=by is None, limited_by=by,
                       lift_off_deg_s=None, tip_over_deg_s=None, scan_limit_deg_s=60.2,
                       recommended_deg_s=min(recommended, DRIVE), joystick_percent=int(100 * recommended / DRIVE),
                       at_recommended=None, simulations=10)


def test_lift_limits_say_which_outcome_set_them():
    limits = _limits(6.66, Outcome.DRIVE_OVERPOWERED)
    assert lift_limit_text(limits, DRIVE) == "limited by: drive overpowered above 6.6 deg/s"
    assert limit_outcome(limits, DRIVE) is Outcome.DRIVE_OVERPOWERED
    assert lift_limit_text(_limits(45.0, None), DRIVE) == "limited by: the drive max"
    assert limit_outcome(_limits(45.0, None), DRIVE) is Outcome.OK
    assert lift_limit_text(_limits(0.0, Outcome.TIPPED), DRIVE) == "limited by: TIPPED at the slowest speed scanned"


def test_csv_and_json_carry_the_outcome_names():
    outcomes = [o.value for o in Outcome]
    env = _envelope([_row(r, o) for r, o in zip(RADII, outcomes, strict=True)])
    lines = list(csv.DictReader(io.StringIO(env.to_csv())))
    assert [line["outcome_at_1"] for line in lines] == outcomes
    assert all(line["outcome_at_0.5"] == "ok" for line in lines)
    assert [line["tipped_at_1"] for line in lines] == [str(o == "tipped") for o in outcomes]
    assert [line["unshaped_limited_by"] for line in lines] == ["" if o == "ok" else o for o in outcomes]
    data = json.loads(json.dumps(env.to_dict()))
    assert [row["failure_map"]["1"]["outcome"] for row in data["rows"]] == outcomes
    assert [row["unshaped"]["limited_by"] for row in data["rows"]] == [None if o == "ok" else o for o in outcomes]


def test_cli_failure_grid_prints_outcome_names():
    outcomes = [o.value for o in Outcome]
    env = _envelope([_row(r, o) for r, o in zip(RADII, outcomes, strict=True)])
    console = Console(width=200, record=True, color_system="truecolor", file=io.StringIO())
    console.print(_failure_grid(env, SI, "Failure map"))
    text = console.export_text(clear=False)
    for outcome in outcomes:
        assert f"100%:{outcome}" in text
    assert "TIP " not in text and ":TIP" not in text
    styled = console.export_html(inline_styles=True)
    assert "#00838f" in styled and "#c62828" in styled  # drive_overpowered teal, tipped red


def _pdf_text(data: bytes) -> str:
    return " ".join(" ".join(page.extract_text().split()) for page in PdfReader(io.BytesIO(data)).pages)


@pytest.fixture(scope="module")
def lab_envelope(tmp_path_factory):
    """The lab crane's 0.9144 m boom through `report` (pendulum): the PDF's text and the advisory."""
    folder = tmp_path_factory.mktemp("outcomes")
    out, cache = folder / "lab.pdf", folder / "cache"
    assert main(["report", str(LAB), "-o", str(out), "--engine", "pendulum", "--boom-length", str(BOOM),
                 "--cache-dir", str(cache), "--date", "2026-01-15"]) == 0
    advisory = build_advisory(LAB, engine="pendulum", boom_lengths=[BOOM], date="2026-01-15", cache_dir=cache)
    return _pdf_text(out.read_bytes()), advisory, cache


def test_report_end_to_end_names_outcomes(lab_envelope):
    """The real lab report: every outcome its failure map shows is worded in the PDF; "TIPS"
    appears exactly where a full-speed slew tipped, and no failure is called safe."""
    text, advisory, _ = lab_envelope
    shown = {p.outcome.value for a in advisory.rows for p in (a.row.failure_map or {}).values()}
    for outcome in shown:
        assert AT_SPEED[outcome] in text, outcome
        assert f"= {WORDS[outcome]}" in text, outcome  # the colour key under the table
    tipped = [a for a in advisory.rows if a.full_speed is Outcome.TIPPED]
    assert text.count("TIPS at full speed") == len(tipped)
    assert ("TIPS" in text) == any(p.outcome is Outcome.TIPPED for a in advisory.rows
                                   for p in (a.row.failure_map or {}).values())
    assert "SAFE at that speed" not in text
    assert "limited by" in text


def test_report_without_a_tip_over_never_says_tips(lab_envelope):
    """The same report with every tipped slew of the envelope turned into drive_overpowered:
    the advisory says 'drive overpowered', and 'TIPS' nowhere."""
    _, advisory, cache = lab_envelope

    def untip(point: FailurePoint) -> FailurePoint:
        if point.outcome is not Outcome.TIPPED:
            return point
        return point.model_copy(update={"outcome": Outcome.DRIVE_OVERPOWERED, "tipped": False})

    def scan(s: ScanResult | None) -> ScanResult | None:
        if s is None or s.limited_by is not Outcome.TIPPED:
            return s
        return s.model_copy(update={"limited_by": Outcome.DRIVE_OVERPOWERED})

    rows = [r.model_copy(update={"failure_map": None if r.failure_map is None else
                                 {k: untip(p) for k, p in r.failure_map.items()},
                                 "unshaped": scan(r.unshaped), "shaped": scan(r.shaped)})
            for r in advisory.envelope.rows]
    changed = advisory.envelope.model_copy(update={"rows": rows})
    again = build_advisory(LAB, engine="pendulum", boom_lengths=[BOOM], date="2026-01-15", envelope=changed,
                           cache_dir=cache)
    overpowered = [a for a in again.rows if a.full_speed is Outcome.DRIVE_OVERPOWERED]
    assert overpowered, "the lab crane tips at full speed on the 0.9144 m boom: those rows are now overpowered"
    text = _pdf_text(render_report(again))
    assert "TIPS" not in text
    assert text.count("drive overpowered at full speed") == len(overpowered)
    assert "ended 'drive overpowered': not a tip-over" in text


def test_cab_card_limit_says_which_outcome_set_it():
    """The lab lift at R 0.7 m, 0.45 kg: the unshaped limit (below the drive max) names its
    outcome on the card, in words and in its colour's swatch; the shaped one the drive max."""
    import datetime as dt

    from crane_advisor.engines import Engine
    from crane_advisor.lift.check import check_lift
    from crane_advisor.lift.request import LiftRequest
    from crane_advisor.report.lift_card import card_lines, render_card

    lift = check_lift(Crane.from_spec(load_spec(LAB)), LiftRequest(BOOM, 0.7, 0.45, engine=Engine.PENDULUM))
    off = lift.unshaped
    assert off is not None and off.recommended_deg_s < DRIVE and off.limited_by is not None
    lines = card_lines(lift, SI)
    assert [label for label, _, _ in lines["slew"]] == ["Shaper ON", "Shaper OFF"]
    (on_text, on_outcome), (off_text, off_outcome) = lines["limits"]
    assert (on_text, on_outcome) == ("limited by: the drive max", Outcome.OK)
    down = int(10 * off.recommended_deg_s) / 10  # rounded down
    assert off_text == f"limited by: {WORDS[off.limited_by.value]} above {down:.1f} deg/s"
    assert off_outcome is off.limited_by
    text = _pdf_text(render_card(lift, SI, dt.date(2026, 1, 15)))
    assert off_text in text and on_text in text
    assert ("TIPS" in text or "TIPPED" in text) == (off.limited_by is Outcome.TIPPED)
