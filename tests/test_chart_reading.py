"""Reading a chart by the trade's rule, and decisions that never rate above it.

The rule (Grove, Terex and Tadano chart notes; US Army TM 5-3810-305-10; BC Crane Safety):
between listed radii or boom lengths, the smallest of the bracketing listed ratings. Every
expected value here comes from an implementation written apart from the library's (a
sorted scan for the neighbours), or from the published chart's own numbers.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from crane_advisor import Crane, load_spec
from crane_advisor.crane_spec.published import PublishedChart, read_published_chart
from crane_advisor.statics.chart_reading import Side, read_chart
from crane_advisor.statics.rating import model_grid, rate
from tests.conftest import FULL, SPECS

LTM = SPECS / "ltm-1050-3.1.yaml"
LTM_CHART = SPECS / "published" / "liebherr-ltm1050-3.1-chart.csv"


def smallest_bracketing(lengths, radii, loads, boom, radius):
    """The trade's rule written out: the listed neighbours on each side (or the listed value
    itself), every combination, blank or outside = not rated (None)."""
    def sides(values, x):
        exact = [i for i, v in enumerate(values) if math.isclose(v, x, rel_tol=1e-9, abs_tol=1e-9)]
        if exact:
            return exact
        below = sorted((v, i) for i, v in enumerate(values) if v < x)
        above = sorted((v, i) for i, v in enumerate(values) if v > x)
        return None if not below or not above else [below[-1][1], above[0][1]]

    js, is_ = sides(lengths, boom), sides(radii, radius)
    if js is None or is_ is None:
        return None
    cells = [loads[i][j] for i in is_ for j in js]
    return None if any(c is None for c in cells) else min(cells)


@st.composite
def charts(draw):
    lengths = sorted(draw(st.sets(st.integers(10, 60), min_size=1, max_size=5)))
    radii = sorted(draw(st.sets(st.integers(2, 40), min_size=1, max_size=8)))
    loads = tuple(tuple(draw(st.one_of(st.none(), st.floats(100, 60000))) for _ in lengths) for _ in radii)
    return PublishedChart(tuple(map(float, lengths)), tuple(map(float, radii)), loads)


@settings(max_examples=300, deadline=None)
@given(charts(), st.floats(5, 70), st.floats(1, 45), st.booleans())
def test_reading_is_the_smallest_bracketing_listed_rating(chart, boom, radius, interpolate):
    reading = read_chart(chart, boom, radius, "chart", interpolate)
    expected = smallest_bracketing(chart.boom_lengths_m, chart.radii_m, chart.loads_kg, boom, radius)
    assert reading.rating_kg == expected
    if expected is not None:
        assert reading.governing is not None and reading.governing.rating_kg == expected
        assert len(reading.bracket) in (1, 2, 4)
        if interpolate:  # the interpolated value lies between the bracket's ratings: it never replaces the rule's
            values = [c.rating_kg for c in reading.bracket]
            assert min(values) - 1e-6 <= reading.interpolated_kg <= max(values) + 1e-6
    else:
        assert reading.note


def test_between_radii_on_a_falling_column_the_next_longer_radius_governs():
    # the LTM 1050-3.1's 22 m column: 13.4 t at 10 m, 10.1 t at 12 m (published)
    chart = read_published_chart(LTM_CHART)
    reading = read_chart(chart, 22.0, 10.1, "published chart", interpolate=True)
    assert reading.rating_kg == 10100.0
    assert (reading.governing.radius_m, reading.governing.radius_side) == (12.0, Side.LONGER)
    assert reading.interpolated_kg == pytest.approx(13400 + (10100 - 13400) * 0.1 / 2)  # what linear would allow
    # where a column rises with radius (16.7 m boom: 24.7 t at 3 m, 26.5 t at 4 m) the shorter radius governs
    rising = read_chart(chart, 16.7, 3.5, "published chart")
    assert (rising.rating_kg, rising.governing.radius_side) == (24700.0, Side.SHORTER)
    # a boom between listed lengths: the smallest of the four
    both = read_chart(chart, 24.0, 11.0, "published chart")
    assert both.rating_kg == min(13400.0, 10100.0, 11600.0, 10300.0)
    # beyond the column's last rated radius: not rated
    assert read_chart(chart, 11.4, 8.5, "published chart").rating_kg is None


def _scan(crane, grid):
    """Every boom length (listed, and midway between listed ones) x radii in 0.1 m steps between
    the chart's rows: the decision's rating against the rule applied to ``grid`` apart."""
    lengths = sorted(grid.boom_lengths_m)
    booms = lengths + [(a + b) / 2 for a, b in zip(lengths, lengths[1:])]
    worst, count = 0.0, 0
    for boom in booms:
        for radius in np.arange(grid.radii_m[0], grid.radii_m[-1] + 1e-9, 0.1):
            radius = round(float(radius), 6)
            if not crane.reaches(boom, radius):
                continue
            bound = smallest_bracketing(grid.boom_lengths_m, grid.radii_m, grid.loads_kg, boom, radius)
            rated = rate(crane, boom, radius).rated_kg
            count += 1
            if rated is not None:
                assert bound is not None, (boom, radius, rated)
                worst = max(worst, rated / bound - 1)
    return worst, count


def test_the_ltm_1050_never_rates_above_the_smallest_bracketing_published_rating():
    # before: 951 radii between chart radii rated above it, worst +31 % (22 m, R 10.1 m: 13.24 t vs 10.1 t)
    crane = Crane.from_spec(load_spec(LTM))
    worst, count = _scan(crane, read_published_chart(LTM_CHART))
    assert count > 1500 and worst <= 1e-12


def test_the_at60_never_rates_above_its_own_chart_read_by_the_rule():
    # an uncalibrated spec's chart is its own model chart: 946 radii were rated above it
    crane = Crane.from_spec(load_spec(FULL))
    worst, count = _scan(crane, model_grid(crane))
    assert count > 1500 and worst <= 1e-12


def test_the_model_at_the_radius_also_caps_the_rating():
    crane = Crane.from_spec(load_spec(FULL))
    rating = rate(crane, 23.0, 17.0)
    assert rating.rated_kg <= min(c.rated_load_kg for c in rating.here)
    assert rating.rated_kg == pytest.approx(min(rating.readings[0].rating_kg, *[c.rated_load_kg for c in rating.here]))


def _lift(cli, *args):
    code, out, err = cli("lift", *args, "--engine", "pendulum", "--json")
    return code, (json.loads(out) if out.strip() else None), err


def test_lifts_between_chart_radii_are_refused_above_the_rule(cli):
    # both were LIFT PERMITTED before
    code, data, _ = _lift(cli, LTM, "--boom-length", "22", "--radius", "10.1", "--load", "12735", "--uncalibrated")
    assert code == 3 and data["rated_load_kg"] == 10100.0
    assert [r["code"] for r in data["reasons"]] == ["above_chart"]
    assert "next longer radius 12 m" in data["rating"]["basis"]
    code, data, _ = _lift(cli, LTM, "--boom-length", "22", "--radius", "8.5", "--load", "16t", "--uncalibrated")
    assert code == 3 and data["rated_load_kg"] == 15600.0


def test_a_telescopic_boom_between_listed_lengths_is_rated_and_checked_on_both(cli):
    code, data, _ = _lift(cli, FULL, "--boom-length", "24", "--radius", "18", "--load", "8t", "--uncalibrated")
    assert code == 0 and data["booms_checked_m"] == [23.0, 29.0]
    crane = Crane.from_spec(load_spec(FULL))
    grid = model_grid(crane)
    assert data["rated_load_kg"] == smallest_bracketing(grid.boom_lengths_m, grid.radii_m, grid.loads_kg, 24.0, 18.0)
    code, _, err = _lift(cli, FULL, "--boom-length", "50", "--radius", "18", "--load", "1t", "--uncalibrated")
    assert code == 2 and "outside the listed boom lengths" in err


def test_interpolation_is_labelled_and_never_used(cli):
    code, data, _ = _lift(cli, LTM, "--boom-length", "22", "--radius", "10.1", "--load", "9t", "--uncalibrated",
                          "--interpolate")
    assert code == 0 and data["rated_load_kg"] == 10100.0
    charts = {c["source"]: c for c in data["rating"]["charts"]}
    # the published 22 m column linear between 10 m (13,400 kg) and 12 m (10,100 kg): 13,235 kg at 10.1 m
    assert charts["published chart"]["interpolated_kg"] == pytest.approx(13400 + 0.05 * (10100 - 13400))
    assert charts["published chart"]["rating_kg"] == 10100.0  # the next longer radius: what decides
    assert charts["model chart"]["interpolated_kg"] > charts["model chart"]["rating_kg"]
    assert "LMI" in data["rating"]["interpolation"]


def test_an_uncalibrated_spec_is_refused_unless_asked_for(cli):
    args = (FULL, "--boom-length", "23", "--radius", "18", "--load", "8t")
    code, data, err = _lift(cli, *args)
    assert code == 2 and "not calibrated" in err and "--uncalibrated" in err
    assert data["error"]["code"] == 2 and "not calibrated" in data["error"]["message"]  # --json: the error too
    code, data, _ = _lift(cli, *args, "--uncalibrated")
    assert code == 0 and data["provenance"]["calibrated"] is False
    assert data["notes"][0] == "NOT CALIBRATED: model ratings, not the manufacturer's"
    code, out, _ = cli("lift", *args, "--uncalibrated", "--engine", "pendulum")
    assert "NOT CALIBRATED" in out


def _published_at60(tmp_path: Path, csv_text: str, **ref) -> Path:
    """The AT-60 in a folder of its own, its first configuration keeping ``csv_text`` as its
    published chart."""
    chart = tmp_path / "chart.csv"
    chart.write_text(csv_text)
    import hashlib

    data = yaml.safe_load(FULL.read_text())
    data["configurations"][0]["published_chart"] = {"file": "chart.csv",
                                                    "sha256": hashlib.sha256(chart.read_bytes()).hexdigest(), **ref}
    path = tmp_path / "at60.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_the_worked_deduction_example(tmp_path, cli):
    # BC Crane Safety's load-chart practice: gross 18,300 lb at 45 ft; deductions: block 380 + ball 338
    # + stowed extension 930 + auxiliary head 220 = 1,868 lb; net 16,432 lb
    path = _published_at60(tmp_path, "radius_m,29\n12,20000\n13.716,18300\n16,15000\n", load_unit="lb")
    data = yaml.safe_load(path.read_text())
    data["hoist"]["hook_mass"] = "380 lb"
    data["configurations"][0]["deductions"] = [{"name": "overhaul ball", "mass": "338 lb"},
                                               {"name": "stowed extension", "mass": "930 lb"},
                                               {"name": "auxiliary boom head", "mass": "220 lb"}]
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    lb = 0.45359237
    gram = 1e-3  # the published chart's ratings are kept to the gram
    common = ("--boom-length", "29", "--radius", "45 ft", "--uncalibrated")
    code, ok, _ = _lift(cli, path, *common, "--load", "16432 lb")
    assert code == 0 and ok["rated_load_kg"] == pytest.approx(18300 * lb, abs=gram)
    assert ok["gross_load_kg"] == pytest.approx(18300 * lb, rel=1e-12)
    assert ok["rating"]["governing"] == "published chart"
    code, over, _ = _lift(cli, path, *common, "--load", "16433 lb")
    assert code == 3 and over["reasons"][0]["code"] == "above_chart"
    # the chart's net capacity at a listed cell subtracts them all
    crane = Crane.from_spec(load_spec(path))
    from crane_advisor.statics.chart import chart_cell

    cell = chart_cell(crane, 29.0, 12.0)
    assert cell.published_kg == pytest.approx(20000 * lb, abs=gram)
    assert cell.net_load_kg == pytest.approx((20000 - 1868) * lb, abs=gram)


def test_a_chart_that_includes_the_hook_block_is_rated_gross(tmp_path):
    path = _published_at60(tmp_path, "radius_m,29\n12,9000\n14,8000\n", load_unit="kg", hook_block_included=True)
    crane = Crane.from_spec(load_spec(path))
    assert rate(crane, 29.0, 13.0).rated_kg == pytest.approx(8000 + crane.hook_mass)


def test_the_published_chart_is_the_ceiling_and_its_blanks_are_blank(tmp_path):
    path = _published_at60(tmp_path, "radius_m,23,29\n10,9000,\n12,8000,7000\n14,,6000\n", load_unit="kg")
    crane = Crane.from_spec(load_spec(path))
    from crane_advisor.statics.chart import Limit, Unrated, chart_cell

    capped = chart_cell(crane, 23.0, 10.0)
    assert capped.rated_load_kg == 9000.0 and capped.limit is Limit.PUBLISHED
    assert capped.model_rated_load_kg > 9000.0 and capped.model_limit is not Limit.PUBLISHED
    blank = chart_cell(crane, 29.0, 10.0)
    assert blank.rated_load_kg is None and blank.reason is Unrated.NOT_PUBLISHED
    assert rate(crane, 29.0, 13.0).rated_kg == 6000.0  # between 7 t at 12 m and 6 t at 14 m
    between = rate(crane, 26.0, 13.0)  # the bracket holds the 23 m boom at 14 m, which is blank
    assert between.rated_kg is None and "23 m at 14 m blank" in between.note


def test_a_changed_published_chart_is_refused_when_the_spec_is_loaded(tmp_path, cli):
    path = _published_at60(tmp_path, "radius_m,29\n12,9000\n14,8000\n")
    (tmp_path / "chart.csv").write_text("radius_m,29\n12,9900\n14,8000\n")
    code, _, err = cli("chart", path)
    assert code == 2 and "configurations[0].published_chart" in err and "SHA-256" in err


def test_a_chart_rating_a_boom_the_spec_does_not_list_is_refused(tmp_path, cli):
    path = _published_at60(tmp_path, "radius_m,30\n12,9000\n")
    code, _, err = cli("chart", path)
    assert code == 2 and "boom lengths 30 m" in err


def test_the_chart_shows_the_model_beside_the_published(tmp_path, cli):
    path = _published_at60(tmp_path, "radius_m,23\n10,9000\n12,8000\n", load_unit="kg")
    code, out, _ = cli("chart", path)
    assert code == 0 and "9,000 kg P" in out and "model " in out
    code, out, _ = cli("chart", path, "--json")
    cell = next(c for c in json.loads(out)["cells"] if c["boom_length_m"] == 23.0 and c["radius_m"] == 10.0)
    assert cell["published_kg"] == 9000.0 and cell["rated_load_kg"] == 9000.0 and cell["model_rated_load_kg"] > 9000


def test_moving_a_spec_with_its_chart_keeps_it_readable(tmp_path):
    (tmp_path / "a").mkdir()
    path = _published_at60(tmp_path / "a", "radius_m,29\n12,9000\n14,8000\n")
    moved = tmp_path / "b"
    shutil.copytree(path.parent, moved)
    crane = Crane.from_spec(load_spec(moved / "at60.yaml"))
    assert crane.published_chart is not None and crane.published_chart.path.parent == moved.resolve()


def test_imperial_rows_never_print_a_rating_above_the_one_at_the_printed_radius():
    # before: 19 of the LTM 1050's 70 cells did (up to +0.58 %: "33 ft: 29,500 lb", 29,330 lb at 33 ft)
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.report.chart_text import chart_table, printed_radius
    from crane_advisor.statics.chart import load_chart

    crane = Crane.from_spec(load_spec(LTM))
    chart = load_chart(crane)
    u = UnitSystem("imperial", chart_rounding=True, keep_apart=[chart.radii_m, chart.boom_lengths_m])
    heads, rows = chart_table(crane, chart, u)
    checked = 0
    for radius, row in zip(chart.radii_m, rows):
        text, printed = printed_radius(radius, u)
        if row[0] != text:  # as listed: the chart does not rate a cell of the row at the rounded-down radius
            text, printed = printed_radius(radius, u, "listed")
            assert printed == radius and text.endswith(f" ft ({radius:g} m)")
        assert row[0] == text and " ft" in text
        for length, cell_text in zip(chart.boom_lengths_m, row[1:]):
            if not cell_text:
                continue
            shown_lb = float(cell_text.split(" lb")[0].replace(",", ""))
            there = rate(crane, length, printed).rated_kg
            assert there is not None and shown_lb * 0.45359237 <= there * (1 + 1e-12), (length, radius, cell_text)
            checked += 1
    assert checked >= 70 and all("m)" in h for h in heads)  # the boom's metric length beside its label
    # the first row is printed as listed with its own ratings: rounded up to 9.9 ft it took the 4 m
    # row's by the trade's rule ("9.9 ft: 80,400 lb" for the maker's 42 t at 3 m, 92,594 lb)
    assert rows[0][0] == "9.84 ft (3 m)" and rows[0][1].startswith("92,500 lb")
    assert rows[1][0] == "13.12 ft (4 m)" and rows[1][1].startswith("80,400 lb")


def test_the_imperial_charts_boom_label_is_the_boom_it_labels(cli):
    code, out, _ = cli("lift", LTM, "--boom-length", "72 ft", "--radius", "10 m", "--load", "5t", "--engine",
                       "pendulum", "--uncalibrated", "--json")
    data = json.loads(out)
    assert code == 0 and data["booms_checked_m"] == [22.0] and data["rated_load_kg"] == 13400.0
    assert any("imperial chart's label" in n for n in data["notes"])
    code, out, _ = cli("lift", LTM, "--boom-length", "72.5 ft", "--radius", "10 m", "--load", "5t", "--engine",
                       "pendulum", "--uncalibrated", "--json")
    assert json.loads(out)["booms_checked_m"] == [22.0, 27.3]  # not a label: between listed lengths


@pytest.mark.parametrize("reserve, ok", [(0.0, False), (0.099, False), (0.1, True), (0.9, True), (0.91, False)])
def test_the_advice_keeps_a_reserve_above_the_engines_disagreement(cli, reserve, ok):
    code, out, err = cli("lift", SPECS / "lab-crane.yaml", "--boom-length", "0.9144", "--radius", "0.7", "--load",
                         "0.3", "--engine", "pendulum", "--reserve", str(reserve), "--json")
    assert (code == 0) == ok and (ok or ("--reserve" in err and "[0.1, 0.9]" in err))
    code, _, err = cli("envelope", SPECS / "lab-crane.yaml", "--engine", "pendulum", "--boom-length", "0.9144",
                       "--reserve", str(reserve), "--json", "--no-cache")
    assert (code == 0) == ok
