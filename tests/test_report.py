"""Operator advisory PDF (`crane-advisor report`): the numbers in the PDF are the JSON
outputs' numbers rounded by the shared formatting functions; the recommendation table is
the Advisory's; one colour language; imperial numbers are imperial and rounded as load
charts print them; the shaper card's amplification numbers are the shaper analysis's;
every page is portrait and well filled; the PDF is reproducible, written atomically, with
vector figures; a bad spec writes nothing.

Most tests share one report of the lab crane, pendulum engine, 0.9144 m boom, built
once per module with a fresh cache (about 5 s).
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess

import numpy as np
import pytest
from pypdf import PdfReader
from pypdf.generic import ContentStream

from crane_advisor.cli import main
from crane_advisor.envelope import EnvelopeRow, EnvelopeSettings, FailurePoint, ScanResult
from crane_advisor.report import envelope_plots, plots
from crane_advisor.report.advisory import ComparisonRule, RowStatus, advise_row, recommended_speed, representative_row

from .conftest import FULL, LAB

DATE = "2026-01-15"
LB = 0.45359237  # kg


# The PDF's rounding, written out here rather than taken from crane_advisor.core.formatting,
# so that a change of the tool's formatting shows up as a failing test.
def _sig3(value: float) -> str:
    """3 significant digits (never fewer than the integer part), thousands separated."""
    digits = max(0, 2 - math.floor(math.log10(abs(value))))
    return f"{value:,.{digits}f}"


def kg(value: float) -> str:
    return f"{_sig3(value)} kg"


def lb(value_kg: float) -> str:
    """A rating in lb as an imperial chart prints it: down to 3 significant digits, in
    steps of at most 100 lb."""
    value = value_kg / LB
    step = min(10.0 ** (math.floor(math.log10(value)) - 2), 100.0)
    down = math.floor(round(value / step, 6)) * step
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    return f"{down:,.{decimals}f} lb"


def deg(value: float) -> str:
    return f"{value:.1f} deg"


def seconds(value: float) -> str:
    return f"{value:.2f} s"


def speed(value: float) -> str:
    return f"{value:.1f} deg/s"


def speed_rpm(value: float, at_least: bool = False) -> str:
    mark = ">=" if at_least else ""
    return f"{mark}{value:.1f} deg/s ({mark}{value / 6:.2f} rpm)"

BOOM = "0.9144"

#: What the advisory prints for a slew of each outcome (written out here, not imported).
WORDS = {"ok": "ok", "reserve_lost": "reserve lost", "lifted": "lifts", "tipped": "TIPS",
         "drive_overpowered": "drive overpowered", "target_not_reached": "target not reached",
         "not_finished": "not finished"}
#: The colour of each outcome (the issue's), written out here.
COLOURS = {"ok": "#2e7d32", "reserve_lost": "#f9a825", "lifted": "#ef6c00", "tipped": "#c62828",
           "drive_overpowered": "#00838f", "target_not_reached": "#546e7a", "not_finished": "#6d4c41"}


def _report_args(out, cache, *extra):
    return ["report", str(LAB), "-o", str(out), "--engine", "pendulum", "--boom-length", BOOM,
            "--cache-dir", str(cache), "--date", DATE, *extra]


@pytest.fixture(scope="module")
def lab_report(tmp_path_factory):
    """(pdf path, cache dir) of the shared lab report; built with 2 workers from a cold cache."""
    folder = tmp_path_factory.mktemp("report")
    out, cache = folder / "lab.pdf", folder / "cache"
    assert main(_report_args(out, cache, "--jobs", "2")) == 0
    return out, cache


def _text(path) -> str:
    """All page text, whitespace collapsed."""
    reader = PdfReader(str(path))
    return " ".join(" ".join(page.extract_text().split()) for page in reader.pages)


def _page_texts(path) -> list[str]:
    return [" ".join(page.extract_text().split()) for page in PdfReader(str(path)).pages]


def _json(cli, *args):
    code, out, err = cli(*args)
    assert code == 0, err
    return json.loads(out)


# ------------------------------------------------------------------ content


def test_pdf_numbers_match_the_json_outputs(cli, lab_report):
    pdf, cache = lab_report
    text = _text(pdf)
    chart = _json(cli, "chart", LAB, "--json")
    code, out, err = cli("envelope", LAB, "--json", "--engine", "pendulum", "--boom-length", BOOM, "--cache-dir", cache,
                         "--reserve", "0.25")  # the advisory's criterion
    assert code == 0, err
    assert "0 simulations run" in err  # the report filled the envelope's cache: same settings, same keys
    env = json.loads(out)
    assert chart["crane"] in text
    assert "advisory - manufacturer's chart governs" in text
    # every rated load of the static chart (all boom lengths), same rounding as the tables
    rated = [c for c in chart["cells"] if c["rated_load_kg"] is not None]
    assert len(rated) >= 15
    for cell in rated:
        assert f"{kg(cell['rated_load_kg'])} " in text, cell
    # specific cells of the seed's 0.9144 m boom: the rating and the boom angle next to it
    for radius in (0.4, 0.7, 0.8):
        cell = next(c for c in rated if c["boom_length_m"] == 0.9144 and c["radius_m"] == radius)
        assert kg(cell["rated_load_kg"]) in text
        assert deg(cell["boom_angle_deg"]) in text
    # the details: safe speeds (deg/s and rpm), swing and 90 deg times of every simulated row
    rows = [r for r in env["rows"] if r["unshaped"] is not None]
    assert len(rows) == 7
    drive = env["max_speed_deg_s"]
    for row in rows:
        for kind in ("unshaped", "shaped"):
            scan = row[kind]
            assert speed_rpm(scan["max_safe_speed_deg_s"], scan["scan_limited"]) in text, (row["radius_m"], kind)
            assert deg(scan["peak_swing_deg"]) in text
            assert seconds(scan["completion_time_s"]) in text
        # the failure map's margins, 3 decimals, after the word of their outcome (the JSON's)
        for point in row["failure_map"].values():
            word = WORDS[point["outcome"]]
            if point["outcome"] not in ("tipped", "not_finished"):
                assert f"{word} {point['min_stability_margin']:.3f}" in text
            else:
                assert word in text
    # statically safe but failing at full speed: said in the result column by outcome, once per
    # such row; "TIPS" only where the full-speed slew tipped
    for outcome, word in WORDS.items():
        failing = [r for r in rows if r["failure_map"]["1"]["outcome"] == outcome]
        if outcome != "ok":
            assert text.count(f"{word} at full speed") == len(failing), outcome
    tipping = [r for r in rows if r["failure_map"]["1"]["outcome"] == "tipped"]
    assert tipping, "the lab crane tips at full speed somewhere on the 0.9144 m boom"
    assert all(r["failure_map"]["1"]["tipped"] for r in tipping)
    lowest = min(rows, key=lambda r: r["unshaped"]["max_safe_speed_deg_s"])
    assert f"{speed(lowest['unshaped']['max_safe_speed_deg_s'])} (" in text
    assert ">=" + speed(2 * drive) in text


def _advisory(cache, units_boom=BOOM):
    from crane_advisor.report.advisory import build_advisory

    return build_advisory(LAB, engine="pendulum", boom_lengths=[float(units_boom)], date=DATE, cache_dir=cache)


def test_recommendation_table_is_the_advisorys(lab_report):
    """Recommendation first, portrait, in readable type: per row boom, radius, rated load,
    the recommended speed shaper OFF and ON in deg/s and % of the drive max and what limited
    it, and the result by outcome, in the Advisory's order, with the Advisory's numbers."""
    pdf, cache = lab_report
    advisory = _advisory(cache)
    drive = advisory.drive_max_deg_s
    pages = _page_texts(pdf)
    index = next(i for i, t in enumerate(pages) if "Recommended max slew speed =" in t)
    page = pages[index]
    assert index <= 2, "the recommendation comes before the details"
    assert page.index("shaper OFF") < page.index("shaper ON")
    checked = 0
    for advice in advisory.rows:
        row = advice.row
        head = f"{row.boom_length_m:.4g} m {row.radius_m:.4g} m "
        if advice.status.value == "not_simulated":
            assert head + "- not simulated" in page
            continue
        off, on = advice.recommended_off_deg_s, advice.recommended_on_deg_s
        limits = [("drive max" if v >= drive else by.words) for v, by in ((off, row.unshaped.limited_by),
                                                                         (on, row.shaped.limited_by))]
        line = (head + f"{kg(row.rated_load_kg)} {speed(off)} {100 * off / drive:.0f} % {limits[0]} {speed(on)}"
                f" {100 * on / drive:.0f} % {limits[1]} ")
        assert line in page, line
        result = page[page.index(line) + len(line):]
        full = row.failure_map["1"].outcome.value
        expected = {"fails_at_full_speed": f"{WORDS[full]} at full speed", "reduced_speed": "reduced speed",
                    "ok": tuple(f"{w} at" for w in WORDS.values()) + ("ok",)}[advice.status.value]
        assert result.startswith(expected), (line, result[:30])
        checked += 1
    assert checked == 7
    # the lab crane's tipping rows: a reduced speed without the shaper, the drive max with it
    tipping = [a for a in advisory.with_status(RowStatus.FAILS_AT_FULL_SPEED) if a.full_speed.value == "tipped"]
    assert tipping and all(a.recommended_off_deg_s < drive == a.recommended_on_deg_s for a in tipping)
    # portrait, and no text on the page smaller than 7.5 pt
    reader = PdfReader(str(pdf))
    sizes = _font_sizes(reader, index)
    assert min(sizes) >= 7.5, sorted(sizes)[:5]
    for p in reader.pages:
        assert float(p.mediabox.width) < float(p.mediabox.height)


def _font_sizes(reader, index) -> list[float]:
    page = reader.pages[index]
    operations = ContentStream(page.get_contents(), reader).operations
    return [float(args[1]) for args, op in operations if op == b"Tf"]


def test_title_block_identifies_inputs(lab_report):
    import hashlib

    from crane_advisor import __version__, load_spec

    pdf, _ = lab_report
    text = _text(pdf)
    assert hashlib.sha256(LAB.read_bytes()).hexdigest() in text
    assert load_spec(LAB).digest in text
    assert LAB.name in text
    assert DATE in text
    assert f"crane-advisor {__version__}" in text
    assert "0.5715 m" in text and "pendulum" in text
    assert "page 1 of" in text


def test_sections_and_shaper_card(lab_report):
    pages = _page_texts(lab_report[0])
    text = " ".join(pages)
    headings = ("1. Static load chart", "2. Slew-speed advisory", "Fig. 3a", "2.2 Details", "2.3 Details", "Fig. 4",
                "Fig. 7", "3. Input shaper card", "4. Automated 90 deg comparison", "5. Assumptions and limits")
    body = " ".join(pages[1:])  # after the title page's contents
    positions = [body.index(h) for h in headings]
    assert positions == sorted(positions), "sections out of order"
    # the card in plain words, the engineer's data after it: omega_n in rad/s and Hz with the seed-paper note
    assert "What the shaper does" in text and "When to re-set it" in text
    assert "4.143 rad/s = 0.659 Hz" in text
    assert "values are rad/s" in text
    assert re.search(r"rope lengths from 0\.5\d+ m to 0\.6\d+ m", text)
    for omitted in ("wind", "ground bearing", "flexibility", "double pendulum", "operator variability"):
        assert omitted in text
    assert "0.25 deg" in text
    # every page carries the footer and its number
    for i, page in enumerate(pages, start=1):
        assert f"page {i} of {len(pages)}" in page
        assert "manufacturer's chart governs" in page


def test_shaper_card_amplification_is_the_analysis(lab_report):
    """The card says plainly that the shaper AMPLIFIES swing on a much shorter rope, with
    the factors and the break-even rope length of the shaper analysis."""
    from crane_advisor.shapers.response import residual_vibration

    pdf, cache = lab_report
    shaper = _advisory(cache).shaper
    rope = 0.5715
    text = _text(pdf)
    assert "AMPLIFIES the swing" in text

    def residual(rope_m):  # the analysis's residual vibration at the pendulum frequency of a rope
        return residual_vibration(shaper.amplitudes, shaper.times, math.sqrt(9.81 / rope_m))

    quarter, sixth = residual(rope / 4), residual(rope / 6)
    assert 2.0 < quarter < sixth < 3.5  # "up to about 3 x", from the analysis, not a constant
    assert f"a quarter of the set length ({rope / 4:.4g} m) it leaves {quarter:.1f} times the swing" in text
    assert f"a sixth of the set length ({rope / 6:.4g} m) it leaves {sixth:.1f} times the swing" in text
    assert f"{100 * quarter:.0f} % = {quarter:.1f} times" in text
    # below this rope the shaper leaves more swing than none: residual = 100 %, by bisection here
    low, high = rope / 4, rope
    for _ in range(80):
        mid = 0.5 * (low + high)
        low, high = (low, mid) if residual(mid) <= 1.0 else (mid, high)
    assert residual(0.99 * low) > 1.0 > residual(1.01 * low)
    assert f"Below a rope of {low:.4g} m it does more harm than good" in text
    # longer ropes never make it worse, and the card says how much is left at twice the length
    assert f"twice the set length: {100 * residual(2 * rope):.0f} % of the swing left" in text


def test_imperial_units(tmp_path, lab_report, cli):
    """Imperial everywhere: lb and ft rounded as load charts print them, moments in lbf ft,
    gravity in ft/s^2, no SI unit on any page (figures' text included)."""
    _, cache = lab_report
    out = tmp_path / "imperial.pdf"
    code, stdout, _ = cli(*_report_args(out, cache, "--units", "imperial"))
    assert code == 0
    pages = _page_texts(out)
    text = " ".join(pages)
    chart = _json(cli, "chart", LAB, "--json")
    for cell in chart["cells"]:
        if cell["rated_load_kg"] is not None and cell["boom_length_m"] == 0.9144:
            assert lb(cell["rated_load_kg"]) in text
    assert "Rope length 1.9 ft" in text  # 0.5715 m = 1.875 ft, to 0.1 ft
    assert "rope lengths from 1.8 ft to 1.9 ft" in text  # the band's ends rounded inward
    for radius_ft in ("0.65 ft", "1 ft", "1.3 ft", "1.6 ft", "2 ft", "2.3 ft", "2.6 ft"):  # 0.2 ... 0.8 m
        assert f"3 ft {radius_ft}" in text, radius_ft
    assert f"torque {2.0 / (LB * 9.80665 * 0.3048):.2f} lbf ft" in text  # the slew drive, 2 N m
    assert re.search(r"peak drive torque \d\.\d\d lbf ft \d\.\d+ lbf ft", text)  # the comparison's
    assert "32.2 ft/s^2" in text
    assert "deg/s" in text and "rpm" in text
    for i, page in enumerate(pages, start=1):
        assert " N m" not in page and "kN" not in page, i
        # the chart's boom headers name the maker's listed boom beside it, "boom 3 ft (0.9144 m)", and
        # so does a row whose rounded-down radius the chart does not rate: "0.66 ft (0.2 m)"
        page = re.sub(r"boom [\d.,]+ ft \([\d.]+ m\)", "boom", page)
        page = re.sub(r"\d\.\d\d ft \([\d.]+ m\)", "row", page)
        assert not re.search(r"\bkg\b|\d m\b|\(m\)|m/s\^2|\d mm\b", page), (i, re.search(
            r".{40}(\bkg\b|\d m\b|\(m\)|m/s\^2|\d mm\b).{10}", page))
        assert not re.search(r"\d\.\d{3,} ft", page), (i, re.search(r".{30}\d\.\d{3,} ft", page))


def test_load_chart_rounding_of_imperial_numbers():
    from crane_advisor.core.display import fmt_moment
    from crane_advisor.core.formatting import UnitSystem, fmt_length, fmt_mass

    u = UnitSystem("imperial", chart_rounding=True)
    assert fmt_length(3.0, u) == "10 ft"  # not 9.843 ft
    assert [fmt_length(x, u) for x in (11.0, 17.0, 41.0)] == ["36 ft", "56 ft", "135 ft"]
    assert fmt_mass(17000.0, u) == "37,400 lb"  # 37,479 lb down to 100 lb: a rating is never rounded up
    assert fmt_mass(2000.0, u) == "4,400 lb"  # 4,409 lb down to 10 lb
    assert fmt_moment(250e3, u) == "184,400 lbf ft"
    assert fmt_length(0.6041, u, "down") == "1.9 ft" and fmt_length(0.5419, u, "up") == "1.8 ft"
    # close radii stay apart: the steps get finer until every label differs
    apart = UnitSystem("imperial", chart_rounding=True, keep_apart=[[3.0, 3.1, 3.2]])
    assert len({fmt_length(x, apart) for x in (3.0, 3.1, 3.2)}) == 3
    # SI is not changed by it
    assert fmt_length(0.9144, UnitSystem("si", chart_rounding=True)) == "0.9144 m"


def test_full_size_chart_is_all_in_the_pdf(tmp_path, cli):
    """The AT-60's 6 boom lengths x 22 radii chart: every rating is in the PDF (70 cells are
    rated; the rest are out of reach, beyond the boom-strength tables, or too low for the rope)."""
    out = tmp_path / "at60.pdf"
    code, _, err = cli("report", FULL, "--uncalibrated", "-o", out, "--engine", "pendulum", "--boom-length", "11",
                       "--cache-dir", tmp_path / "cache", "--date", DATE)
    assert code == 0, err
    text = _text(out)
    chart = _json(cli, "chart", FULL, "--json")
    ratings = [c for c in chart["cells"] if c["rated_load_kg"] is not None]
    assert len(ratings) >= 70
    for cell in ratings:
        assert kg(cell["rated_load_kg"]) in text


# ------------------------------------------------------------------ rendering and vectors


def _render(pdf, tmp_path):
    """Each page as an RGB array (pdftoppm, 40 dpi)."""
    if shutil.which("pdftoppm") is None:
        pytest.skip("pdftoppm (poppler-utils) is not installed: cannot render a PDF page to check it")
    from matplotlib.image import imread

    prefix = tmp_path / "page"
    subprocess.run(["pdftoppm", "-r", "40", "-png", str(pdf), str(prefix)], check=True)
    return [imread(str(path))[..., :3] for path in sorted(tmp_path.glob("page-*.png"))]


def test_pages_are_filled(lab_report, tmp_path):
    """7 portrait pages, none mostly blank: on every page but the last the content (header
    and footer left out) reaches down over at least 60 % of the frame (the last: 40 %),
    and every page carries text."""
    pdf, _ = lab_report
    pages = _page_texts(pdf)
    assert len(pages) == 7
    for i, text in enumerate(pages, start=1):
        assert len(text) > 600, (i, len(text))
    images = _render(pdf, tmp_path)
    assert len(images) == len(pages)
    for i, image in enumerate(images, start=1):
        h = image.shape[0]
        top, bottom = int(h * 46 / 842) + 2, h - int(h * 50 / 842) - 2  # the frame between header and footer
        rows = np.nonzero((image[top:bottom] < 0.85).any(axis=-1).any(axis=-1))[0]
        filled = (rows.max() + 1) / (bottom - top) if rows.size else 0.0
        least = 0.4 if i == len(images) else 0.6
        assert filled >= least, f"page {i} is mostly blank: content over {100 * filled:.0f} % of the frame"


def _near(image, hex_colour, tol=0.03):
    rgb = np.array([int(hex_colour[k:k + 2], 16) / 255 for k in (1, 3, 5)])
    return int((np.abs(image - rgb) < tol).all(axis=-1).sum())


def test_one_colour_per_outcome(lab_report, tmp_path):
    """The table's and the figure's colours are the outcomes' (one each, red only for
    tipped): a row's result cell has the colour of its outcome, the same as its failure-map
    cell's; the colour key names each outcome; the old three-way palette is gone."""
    from crane_advisor.report import outcome_style
    from crane_advisor.report.plots import COLORS

    pdf, cache = lab_report
    advisory = _advisory(cache)
    drive = advisory.drive_max_deg_s
    for advice in advisory.rows:  # red (tipped) only where the full-speed slew tipped
        outcome = advice.result(drive)
        assert outcome is None or outcome_style.colour(outcome) == COLOURS[outcome.value]
        if advice.status is RowStatus.FAILS_AT_FULL_SPEED:
            assert outcome is advice.full_speed
            assert (outcome.value == "tipped") == advice.row.failure_map["1"].tipped
    pages = _page_texts(pdf)
    text = " ".join(pages)
    for value in COLOURS:  # page 1 names every outcome with its colour
        s = outcome_style.style(value)
        assert pages[0].count(f"{s.name} = {s.words}") == 1, value
    assert not ({c.lower() for c in COLORS.values()} & {c.lower() for c in COLOURS.values()})
    assert "SAFE at that speed" not in text and "safe at that speed" not in text
    images = _render(pdf, tmp_path)
    table = next(i for i, t in enumerate(pages) if "Recommended max slew speed =" in t)
    figure = next(i for i, t in enumerate(pages) if "Fig. 3a - failure map" in t)
    shown = {p.outcome.value for a in advisory.rows for p in (a.row.failure_map or {}).values()}
    assert {"ok", "tipped", "lifted"} <= shown
    for index in (table, figure):
        image = images[index]
        for value in shown:
            assert _near(image, COLOURS[value]) > 150, (index, value)
        for old in ("#f3a6a0", "#fdd38c", "#b9e0a5", "#fee08b", "#fdae61", "#f46d43"):
            assert _near(image, old, 0.01) < 20, (index, old)


def test_fig7_says_longer_or_shorter(lab_report):
    """Fig. 7 prints the change of the completion time in words, with no bare sign."""
    pdf, cache = lab_report
    advisory = _advisory(cache)
    fig = envelope_plots.shaping_comparison_figure(advisory.envelope, 0.9144)
    labels = [" ".join(t.get_text().split()) for t in fig.axes[0].texts]
    rows = advisory.envelope.column(0.9144)
    assert len(labels) == len(rows)
    for label, row in zip(labels, rows):
        ratio = row.shaped.completion_time_s / row.unshaped.completion_time_s
        word = "longer" if ratio > 1 else "shorter"
        assert label == f"{abs(100 * (ratio - 1)):.0f} % {word}", label
    assert "longer" in labels[0]  # at 0.2 m the shaped slew takes longer (at their own max safe speeds)
    text = _text(pdf)
    assert f"{labels[0]}" in text
    assert not re.search(r"[+-]\d+ %", text.replace("+2.7 %", "").replace("-2.7 %", ""))


def _images(resources) -> list:
    """/Image XObjects in a resource dictionary, looking inside form XObjects too."""
    found = []
    if resources is None:
        return found
    xobjects = resources.get_object().get("/XObject")
    if xobjects is None:
        return found
    for name, ref in xobjects.get_object().items():
        obj = ref.get_object()
        if obj.get("/Subtype") == "/Image":
            found.append(name)
        elif obj.get("/Subtype") == "/Form":
            found += _images(obj.get("/Resources"))
    return found


def test_figures_are_vector(lab_report):
    pdf, _ = lab_report
    reader = PdfReader(str(pdf))
    figure_pages = 0
    for page in reader.pages:
        assert _images(page.get("/Resources")) == []
        text = page.extract_text()
        if any(key in text for key in ("Fig. 3a", "Fig. 4", "Fig. 7", "Sensitivity curve", "Fig. 9")):
            figure_pages += 1
            operators = [op for _, op in ContentStream(page.get_contents(), reader).operations]
            paths = sum(op in (b"m", b"l", b"c", b"re") for op in operators)
            assert paths > 30, "a figure page without vector paths"
            fonts = page["/Resources"].get_object()["/Font"].get_object()
            names = {str(f.get_object().get("/BaseFont")) for f in fonts.values()}
            assert any("DejaVu" in n for n in names), names  # matplotlib's text, as text
    assert figure_pages >= 4


# ------------------------------------------------------------------ reproducible, atomic, errors


def test_byte_identical_for_same_inputs(lab_report, tmp_path):
    pdf, cache = lab_report
    again = tmp_path / "again.pdf"
    assert main(_report_args(again, cache, "--jobs", "1")) == 0
    assert again.read_bytes() == pdf.read_bytes()
    # recomputed in one process without the cache: the same bytes as the 2-worker sweep
    fresh = tmp_path / "fresh.pdf"
    args = ["report", str(LAB), "-o", str(fresh), "--engine", "pendulum", "--boom-length", BOOM,
            "--no-cache", "--jobs", "1", "--date", DATE]
    assert main(args) == 0
    assert fresh.read_bytes() == pdf.read_bytes()
    other = tmp_path / "other.pdf"
    assert main(_report_args(other, cache, "--date", "2026-02-01")) == 0
    assert other.read_bytes() != pdf.read_bytes()


def test_invalid_spec_writes_nothing(cli, write_spec, lab_data, tmp_path):
    lab_data["limits"]["tipping_fraction"] = 1.5
    spec = write_spec(lab_data)
    out = tmp_path / "bad.pdf"
    code, _, err = cli("report", spec, "-o", out, "--engine", "pendulum", "--cache-dir", tmp_path / "c")
    assert code == 2
    assert "tipping_fraction" in err
    assert not out.exists()


@pytest.mark.parametrize("args, message", [
    (["--boom-length", "1.0"], "not in the spec"),
    (["--date", "15/01/2026"], "--date"),
    (["--engine", "ode"], "--engine"),
    (["--units", "cubits"], "units"),
])
def test_bad_options_exit_2_without_a_file(cli, tmp_path, args, message):
    out = tmp_path / "x.pdf"
    code, _, err = cli("report", LAB, "-o", out, "--cache-dir", tmp_path / "c", *args)
    assert code == 2
    assert message in err
    assert not out.exists()


def test_failure_halfway_leaves_no_file(monkeypatch, lab_report, tmp_path):
    _, cache = lab_report

    def broken(*args, **kwargs):
        raise RuntimeError("figure failed")

    monkeypatch.setattr(plots, "slew_comparison_figure", broken)  # the last figure drawn
    out = tmp_path / "new.pdf"
    with pytest.raises(RuntimeError, match="figure failed"):
        main(_report_args(out, cache))
    assert not out.exists()
    previous = tmp_path / "previous.pdf"
    previous.write_bytes(b"%PDF-1.4 previous advisory")
    with pytest.raises(RuntimeError, match="figure failed"):
        main(_report_args(previous, cache))
    assert previous.read_bytes() == b"%PDF-1.4 previous advisory"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["previous.pdf"]  # no temporary left


# ------------------------------------------------------------------ advisory rules


def _row(boom, radius, unshaped, shaped, tipped, limited=False, full="tipped", by="tipped"):
    """A constructed envelope row: ``tipped`` says whether the full-speed slew failed, ``full``
    with which outcome; ``by`` limited each scan below the drive max (30 deg/s)."""
    def scan(v):
        return ScanResult(max_safe_speed_deg_s=v, scan_limited=limited, peak_swing_deg=1.0, completion_time_s=3.0,
                          residual_swing_deg=0.5, min_stability_margin=0.5, limited_by=None if v >= 30.0 else by)

    def point(fraction, failed):
        outcome = full if failed else "ok"
        return FailurePoint(speed_deg_s=30.0 * fraction, tipped=outcome == "tipped", min_stability_margin=0.5,
                            outcome=outcome)

    return EnvelopeRow(boom_length_m=boom, radius_m=radius, load_kg=1.0, rated_load_kg=1.0,
                       failure_map={"0.5": point(0.5, False), "0.75": point(0.75, False), "1": point(1.0, tipped)},
                       unshaped=scan(unshaped), shaped=scan(shaped))


def _advice(rows):
    settings = EnvelopeSettings(engine="pendulum")
    return [advise_row(row, settings, 30.0) for row in rows]


def test_representative_row_prefers_the_largest_shaped_gain_among_tipping_cells():
    rows = [_row(0.9, 0.4, 20.0, 60.0, True), _row(0.9, 0.5, 28.0, 60.0, True), _row(0.9, 0.8, 10.0, 60.0, False),
            _row(0.6, 0.4, 20.0, 60.0, True)]
    row, rule = representative_row(_advice(rows))
    assert rule is ComparisonRule.FAILS_UNSHAPED
    assert (row.boom_length_m, row.radius_m) == (0.9, 0.4)  # gain 40 deg/s; the tie goes to the longer boom


def test_representative_row_falls_back_to_the_longest_boom_at_its_largest_radius():
    rows = [_row(0.6, 0.5, 60.0, 60.0, False), _row(0.9, 0.3, 60.0, 60.0, False), _row(0.9, 0.8, 60.0, 60.0, False)]
    row, rule = representative_row(_advice(rows))
    assert rule is ComparisonRule.LONGEST_BOOM
    assert (row.boom_length_m, row.radius_m) == (0.9, 0.8)


def test_row_status_full_speed_reduced_speed_and_ok():
    advice = _advice([_row(0.9, 0.4, 20.0, 60.0, True), _row(0.9, 0.5, 20.0, 60.0, False),
                      _row(0.9, 0.6, 45.0, 25.0, False)])
    assert [a.status for a in advice] == [RowStatus.FAILS_AT_FULL_SPEED, RowStatus.REDUCED_SPEED, RowStatus.OK]
    assert [a.full_speed.value for a in advice] == ["tipped", "ok", "ok"]
    assert [(a.recommended_off_deg_s, a.recommended_on_deg_s) for a in advice] == [
        (20.0, 30.0), (20.0, 30.0), (30.0, 25.0)]


def test_recommended_speed_is_the_lesser_of_safe_and_drive_max():
    assert recommended_speed(20.7, 30.1) == 20.7
    assert recommended_speed(60.2, 30.1) == 30.1
    assert recommended_speed(0.0, 30.1) == 0.0
    assert recommended_speed(None, 30.1) is None
