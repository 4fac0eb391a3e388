"""The lift plan as a document, read back with pypdf: the sections in the order of a BS 7121-1
method statement, "page N of M" and the plan identifier on every page, the identifier a digest
of the inputs (not of the date), the inputs attached and on the last page, a plan regenerated
from them byte for byte, and the critical-lift mark from 75 % utilisation."""

from __future__ import annotations

import datetime
import hashlib
import io
import json
import math
import re
import shlex
from dataclasses import replace

import pytest
from pypdf import PdfReader

from crane_advisor import Crane, load_spec
from crane_advisor.core.formatting import UnitSystem, fmt_length
from crane_advisor.engines import Engine
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.lift.check import check_lift
from crane_advisor.lift.plan_check import CRITICAL_UTILISATION, critical_reasons
from crane_advisor.lift.request import LiftRequest
from crane_advisor.report.lift_pages import render_plan
from crane_advisor.report.lift_scene import scene_of_lift
from crane_advisor.report.plan_document import SECTIONS
from crane_advisor.report.plan_inputs import command_line, inputs_json, plan_id, plan_inputs, read_plan_inputs
from crane_advisor.statics.ground import Mat, Soil

from .conftest import LAB, SPECS

LTM = SPECS / "ltm-1050-3.1.yaml"
COARSE = EnvelopeSettings(scan_step=0.25, resolution=0.25, scan_limit=1.0)
DAY = datetime.date(2026, 12, 22)
SI = UnitSystem("si")


@pytest.fixture(scope="module")
def ltm() -> Crane:
    return Crane.from_spec(load_spec(LTM))


@pytest.fixture(scope="module")
def lift(ltm: Crane):
    request = LiftRequest(22.0, 10.0, 5_000.0, mat=Mat(1.2, 1.2), soil=Soil(150e3), engine=Engine.PENDULUM)
    return check_lift(ltm, request, settings=COARSE)


@pytest.fixture(scope="module")
def pdf(lift) -> bytes:
    return render_plan(lift, SI, DAY)


def _texts(pdf: bytes) -> list[str]:
    return [page.extract_text() for page in PdfReader(io.BytesIO(pdf)).pages]


def test_sections_in_method_statement_order_and_numbered_pages(pdf: bytes, lift):
    texts = _texts(pdf)
    whole = "\n".join(texts)
    assert SECTIONS == ("Job", "Crane and configuration", "Load and rigging", "Ground", "Wind",
                        "Dynamic slew advice", "Contingency", "Sign-off")
    at = [whole.find(f"\n{i}. {title}\n") for i, title in enumerate(SECTIONS, 1)]
    assert all(a >= 0 for a in at), dict(zip(SECTIONS, at))
    assert at == sorted(at)  # in that order
    appendices = [whole.find(h) for h in ("A.1 Plan view", "A.2 Elevation at the pick",
                                          "A.3 Outrigger pad forces", "B. The inputs of this plan")]
    assert min(appendices) > at[-1] and appendices == sorted(appendices)
    plan = plan_id(plan_inputs(lift, SI))
    for n, text in enumerate(texts, 1):
        assert f"page {n} of {len(texts)}" in text and f"Lift plan {plan}" in text
    # each section carries its content
    sections = dict(zip(SECTIONS, [whole[a:b] for a, b in zip(at, at[1:] + [len(whole)])]))
    assert plan in sections["Job"] and "appointed person" in sections["Job"]
    assert "9 t, full outriggers, 360 deg" in sections["Crane and configuration"]
    assert f"{100 * lift.utilisation:.0f} % of the rated load" in sections["Load and rigging"]
    assert "front-left" in sections["Ground"] and "kPa" in sections["Ground"]
    assert "permissible wind for this load" in sections["Wind"]
    dynamic = sections["Dynamic slew advice"]
    assert "recommended max (joystick)" in dynamic and "MUMZV" in dynamic
    exclusion = fmt_length(scene_of_lift(lift).exclusion_radius_m, SI)
    assert f"Exclusion zone: keep everyone out of {exclusion} round the slew axis" in sections["Contingency"]
    assert "Lift planner" in sections["Sign-off"] and "Crane operator" in sections["Sign-off"]


def test_plan_identifier_is_a_digest_of_the_inputs_not_of_the_date(lift, pdf: bytes):
    inputs = plan_inputs(lift, SI)
    digest = hashlib.sha256(json.dumps(inputs, sort_keys=True, indent=2).encode()).hexdigest()
    assert plan_id(inputs) == f"LP-{digest[:4]}-{digest[4:8]}-{digest[8:12]}"
    assert plan_id(plan_inputs(lift, UnitSystem("imperial"))) != plan_id(inputs)
    heavier = replace(lift, request=replace(lift.request, load_kg=5_001.0))
    assert plan_id(plan_inputs(heavier, SI)) != plan_id(inputs)
    later = render_plan(lift, SI, DAY + datetime.timedelta(days=1))
    assert f"Lift plan {plan_id(inputs)}" in _texts(later)[0] and later != pdf
    assert render_plan(lift, SI, DAY) == pdf  # same input, same bytes


def test_inputs_are_attached_and_printed_on_the_last_page(lift, pdf: bytes):
    inputs = plan_inputs(lift, SI)
    assert read_plan_inputs(pdf) == json.loads(inputs_json(inputs))
    last = _texts(pdf)[-1]
    body = last[last.index("{"):last.rindex("}") + 1]
    assert json.loads(body) == read_plan_inputs(pdf)
    assert read_plan_inputs(pdf)["spec_digest"] == lift.crane.spec.digest
    assert "crane-advisor lift SPEC.yaml" in last


def test_a_plan_is_regenerated_from_its_inputs(cli, tmp_path):
    """The command printed on the last page, with the spec of the recorded digest, makes the
    same plan byte for byte."""
    first = tmp_path / "first.pdf"
    args = ["lift", LTM, "--boom-length", "22", "--radius", "10", "--load", "5t", "--engine", "pendulum",
            "--mat", "1.2 m x 1.5 m", "--soil", "stiff-clay", "--from", "30", "--to", "120", "--date", "2026-12-22",
            "-o", first]
    code, _, err = cli(*args)
    assert code == 0, err
    inputs = read_plan_inputs(first.read_bytes())
    assert inputs["spec_digest"] == load_spec(LTM).digest
    again = tmp_path / "again.pdf"
    command = shlex.split(command_line(inputs))
    assert command[:3] == ["crane-advisor", "lift", "SPEC.yaml"]
    code, _, err = cli("lift", LTM, *command[3:], "--date", "2026-12-22", "-o", again)
    assert code == 0, err
    assert again.read_bytes() == first.read_bytes()


@pytest.fixture(scope="module")
def lab_lifts():
    lab = Crane.from_spec(load_spec(LAB))
    high = check_lift(lab, LiftRequest(0.9144, 0.7, 0.45, engine=Engine.PENDULUM), settings=COARSE)
    low = check_lift(lab, LiftRequest(0.9144, 0.7, 0.2, engine=Engine.PENDULUM), settings=COARSE)
    return high, low


def test_critical_lift_mark_from_75_percent(lab_lifts):
    high, low = lab_lifts
    assert high.rated_kg is not None and high.utilisation == pytest.approx(high.gross_load_kg / high.rated_kg)
    assert high.utilisation >= CRITICAL_UTILISATION > low.utilisation
    assert critical_reasons(low.utilisation, False, False, False) == []
    assert critical_reasons(high.utilisation, False, False, False) == [
        f"utilisation {math.floor(100 * high.utilisation)} % (75 % or more)"]
    texts = _texts(render_plan(high, SI, DAY))
    assert all("CRITICAL LIFT" in t for t in texts)  # every page
    assert re.search(r"category CRITICAL LIFT: utilisation \d+ % \(75 % or more\)", "\n".join(texts))
    assert not any("CRITICAL LIFT" in t for t in _texts(render_plan(low, SI, DAY)))
    assert critical_reasons(None, False, False, False) == ["the load is not rated here: its utilisation is unknown"]


ROOFTOP = SPECS.parent / "examples" / "lifts" / "rooftop-unit.yaml"


def test_a_plan_from_a_lift_file_carries_it_and_regenerates_from_it(cli, tmp_path):
    """The rooftop unit's lift file (LTM 1050-3.1 over a parapet): the plan's job section is
    the file's job, the load section its weight source, slings, reeving and clearances, the
    drawings its pick, set and obstacles; the inputs embed the lift file (its fields in SI), and
    the lift file written back from them, beside the spec, regenerates the plan byte for byte."""
    import yaml

    first = tmp_path / "plan.pdf"
    drawings = tmp_path / "drawings"
    code, _, err = cli("lift", ROOFTOP, "--engine", "pendulum", "-o", first, "--drawings", drawings)
    assert code == 0, err
    text = "\n".join(_texts(first.read_bytes()))
    for expected in ("Rooftop unit RTU-2 onto the east roof", "14 Example Street, unit B", "A. Planner",
                     "B. Appointed", "maker's submittal, 2,400 kg operating weight", "4.2 m x 2.2 m x 1.6 m",
                     "clearance to front parapet", "sling leg 4", "single-line pull",
                     "crane-advisor lift LIFT.yaml --engine pendulum"):
        assert expected in text, expected
    inputs = read_plan_inputs(first.read_bytes())
    lift_file = inputs["lift_file"]
    assert lift_file["job"]["planner"] == "A. Planner" and lift_file["load"]["weight"] == "2400 kg"  # as written
    assert [b["name"] for b in lift_file["obstacles"]["boxes"]] == ["building", "front parapet"]
    assert lift_file["crane"]["spec"] == "SPEC.yaml"  # the spec is the one of the recorded digest, wherever it is
    # written back as a lift file beside a copy of the spec, it makes the same plan
    import shutil

    (tmp_path / "SPEC.yaml").write_bytes(LTM.read_bytes())
    shutil.copytree(LTM.parent / "published", tmp_path / "published")  # the maker's chart the spec reads
    again_file = tmp_path / "LIFT.yaml"
    again_file.write_text(yaml.safe_dump(lift_file, sort_keys=False))
    command = shlex.split(command_line(inputs))
    assert command[:3] == ["crane-advisor", "lift", "LIFT.yaml"]
    again = tmp_path / "again.pdf"
    code, _, err = cli("lift", again_file, *command[3:], "-o", again)
    assert code == 0, err
    assert again.read_bytes() == first.read_bytes()
    # the drawings show the file's pick, set and obstacles
    svg = (drawings / "plan.svg").read_text()
    assert "front parapet" in svg and "building" in svg
