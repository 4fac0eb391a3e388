"""Every output of ``lift`` says the load as it was given and as it was understood (in kg);
its gross-load sum adds up as printed and is never printed below the true gross; its wind
is in the chosen units. Lifts above the chart (the dynamic check is not run) keep these fast.
"""

from __future__ import annotations

import datetime as dt
import io
import json
import re
from dataclasses import replace

import pytest
from pypdf import PdfReader

from crane_advisor.core.formatting import UnitSystem
from crane_advisor.core.units import LB
from crane_advisor.crane_spec.loading import load_spec
from crane_advisor.engines import Engine
from crane_advisor.lift.check import check_lift
from crane_advisor.lift.request import LiftRequest
from crane_advisor.report.lift_card import card_lines
from crane_advisor.report.lift_pages import render_plan
from crane_advisor.report.render import summed_masses
from crane_advisor.statics.crane import Crane

from .conftest import FULL, spec_data

#: Above the AT-60's chart at 18 m on the 23 m boom (rated under 14 t): refused statically.
ABOVE = ["--uncalibrated", "--boom-length", "23", "--radius", "18"]


def _number(text: str) -> float:
    return float(text.replace(",", ""))


def _gross_row(out: str) -> tuple[list[float], float]:
    """The printed terms and gross of the table's gross-load row."""
    found = re.search(r"((?:[\d,.]+ lb \+ )+[\d,.]+ lb) = ([\d,.]+) lb gross", out)
    assert found, out
    terms = [_number(t.removesuffix(" lb")) for t in found[1].split(" + ")]
    return terms, _number(found[2])


def test_the_load_is_shown_as_given_and_in_kg_in_the_table_and_the_json(cli):
    code, out, err = cli("lift", FULL, *ABOVE, "--load", "16 short_ton")
    assert code == 3, err
    assert "load as given" in out and "16 short_ton = 14,515 kg" in out
    code, out, _ = cli("lift", FULL, *ABOVE, "--load", "16 short_ton", "--json")
    data = json.loads(out)
    assert data["load_given"] == "16 short_ton"
    assert data["load_kg"] == pytest.approx(16 * 2000 * LB, rel=1e-12)
    code, out, _ = cli("lift", FULL, *ABOVE, "--load", " 14500 ", "--json")  # a bare number is kg
    assert json.loads(out)["load_given"] == "14500 kg"


@pytest.fixture(scope="module")
def refused_lift():
    """16 short tons above the AT-60's chart, given as '16 short_ton'."""
    crane = Crane.from_spec(load_spec(FULL))
    lift = check_lift(crane, LiftRequest(23.0, 18.0, 16 * 2000 * LB, engine=Engine.PENDULUM, uncalibrated=True))
    return replace(lift, load_given="16 short_ton")


def test_the_card_and_the_plan_say_the_load_as_given(refused_lift):
    header = card_lines(refused_lift, UnitSystem("imperial"))["header"]
    assert "Load as given: 16 short_ton = 14,515 kg = 32,000 lb" in header
    gross = next(line for line in header if line.startswith("Gross load"))
    assert gross == "Gross load 32,993 lb (load 32,000 lb, rigging 0 lb, hook block 993 lb)"  # 992.08 lb, up
    pdf = render_plan(refused_lift, UnitSystem("si"), dt.date(2026, 12, 13))
    text = " ".join(page.extract_text() for page in PdfReader(io.BytesIO(pdf)).pages)
    assert "16 short_ton = 14,515 kg" in " ".join(text.split())


def test_imperial_terms_add_up_to_the_gross_never_below_the_true_one(cli, write_spec):
    """The issue's lift: 15 t and a 500 kg hook block are 33,069.3 + 1,102.3 = 34,171.7 lb;
    each rounded on its own they were 33,069 + 1,102, printed as 34,172."""
    data = spec_data(FULL)
    data["hoist"]["hook_mass"] = 500
    code, out, err = cli("lift", write_spec(data), *ABOVE, "--load", "15 t", "--units", "imperial")
    assert code == 3, err
    terms, gross = _gross_row(out)
    assert sum(terms) == gross and gross >= 15500 / LB
    assert "33,070 lb + 0 lb + 1,102 lb = 34,172 lb gross" in out
    assert "gross load 34,172 lb is" in out  # the reason says the same gross


@pytest.mark.parametrize("terms_kg", [[15000.0, 0.0, 500.0], [14000.0, 300.0, 450.0], [0.45, 0.0123, 0.0456],
                                      [4535.9237, 0.0, 450.0, 1250.4]])
@pytest.mark.parametrize("units", ["si", "imperial"])
def test_summed_masses_add_up_and_never_print_the_sum_below_the_true_one(terms_kg, units):
    u = UnitSystem(units)
    texts, total = summed_masses(terms_kg, u)
    printed = [_number(t.split()[0]) for t in texts]
    assert sum(printed) == pytest.approx(_number(total.split()[0]), abs=1e-9)
    assert _number(total.split()[0]) >= u.mass(sum(terms_kg)) - 1e-9
    step = 10.0 ** -len(total.split()[0].partition(".")[2])
    for value, kg in zip(printed, terms_kg):  # each term its value, rounded down or up
        assert abs(value - u.mass(kg)) < step


def test_the_wind_is_in_mph_in_imperial_output(cli):
    code, out, _ = cli("lift", FULL, *ABOVE, "--load", "14 t", "--units", "imperial", "--wind", "9 m/s")
    assert code == 3
    row = " ".join(out.split())
    assert "20.1 mph (9 m/s); permitted for this load" in row and "chart 20 mph (9.0 m/s)" in row
    code, out, _ = cli("lift", FULL, *ABOVE, "--load", "14 t", "--wind", "9 m/s")
    assert "9 m/s; permitted for this load" in " ".join(out.split()) and "mph" not in out


def test_the_plan_says_the_wind_in_mph_in_imperial(refused_lift):
    crane = refused_lift.crane
    windy = check_lift(crane, replace(refused_lift.request, wind_m_s=9.0))
    pdf = render_plan(windy, UnitSystem("imperial"), dt.date(2026, 12, 13))
    text = " ".join(" ".join(page.extract_text() for page in PdfReader(io.BytesIO(pdf)).pages).split())
    assert "20.1 mph (9 m/s) 3-s gust at the boom tip" in text
    assert "= chart 20 mph (9.0 m/s) x sqrt" in text
    assert re.search(r"gust at the load \([\d.]+ mph \([\d.]+ m/s\)", text), text


def test_an_imperial_lift_says_its_wind_areas_and_lengths_in_imperial(cli):
    """Every wind speed in an imperial lift's reasons and notes is in mph (m/s beside it),
    every area in ft^2 and every length in ft: 10.2 m/s is 22.8 mph, the 9.0 m/s limit 20 mph
    rounded down (20.13), 1.48 m^2 of mat 15.9 ft^2 (x 10.7639; the mat's own weight counted), the
    24 m boom 78.74 ft."""
    args = ("lift", FULL, "--boom-length", "24", "--radius", "18", "--load", "6t", "--uncalibrated", "--wind",
            "10.2", "--soil", "200 kPa", "--hoist-to", "10", "--engine", "pendulum")
    code, out, err = cli(*args, "--units", "imperial")
    assert code == 3, err
    text = " ".join(out.split())
    assert "the 3-s gust at the boom tip, 22.8 mph (10.2 m/s), is above the 20 mph (9.0 m/s) permitted" in text
    assert "mats of at least 15.9 ft^2 are needed" in text
    assert "the boom extended to 78.74 ft lies between the listed 75.46 ft and 95.14 ft" in text
    assert "the hoist to 32.81 ft is not simulated" in text
    lines = [line for line in out.splitlines() if line.startswith(("note:", "  - "))]
    assert lines and not [line for line in lines if re.search(r"\d m/s", line) and "mph" not in line]
    # no length in m, no area in m^2 (the chart's rule of 1.2 m^2 per tonne is quoted as it is)
    assert not [line for line in lines if re.search(r"\d m(?=[ ,:;)]|$)|\d m\^2(?!/t)", line)]
    code, out, _ = cli(*args, "--units", "si")
    assert "the 3-s gust at the boom tip, 10.2 m/s, is above the 9.0 m/s permitted" in " ".join(out.split())
    assert "mats of at least 1.48 m^2 are needed" in out


def test_a_mean_wind_given_is_not_still_air(cli):
    """--wind-mean alone is a wind given: the still-air note is for a lift with no wind."""
    base = ("lift", FULL, "--boom-length", "23", "--radius", "18", "--load", "6t", "--uncalibrated", "--engine",
            "pendulum", "--json")
    still = "no wind speed given: the check is for still air; the wind limit applies on site"
    _, out, _ = cli(*base)
    assert still in json.loads(out)["notes"]
    _, out, _ = cli(*base, "--wind-mean", "5")
    data = json.loads(out)
    assert still not in data["notes"] and data["wind"]["gust_at_tip_m_s"] > 5 * 1.4
