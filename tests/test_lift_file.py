"""``crane-advisor lift LIFT.yaml``: the example lift files of examples/lifts/ (each run, its
figures against hand calculations), field-located errors for bad lift files (one message
naming the field, exit 2, no traceback), the options overriding the file, ``lift --init``
and its template, and the old command line. The dynamic part runs with ``--engine pendulum``."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest
import yaml

from crane_advisor.lift.plan_loading import parse_lift_file
from crane_advisor.lift.plan_template import template

from .conftest import ROOT, SPECS

LIFTS = ROOT / "examples" / "lifts"
G = 9.81


def _run(cli, *args):
    code, out, err = cli("lift", *args, "--engine", "pendulum", "--json")
    assert "Traceback" not in err
    return code, (json.loads(out) if out.strip() else None), err


def _rooftop() -> dict:
    data = yaml.safe_load((LIFTS / "rooftop-unit.yaml").read_text())
    data["crane"]["spec"] = str(SPECS / "ltm-1050-3.1.yaml")
    return data


def _write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_the_rooftop_unit_is_permitted_with_its_figures(cli):
    """Hand calculations for examples/lifts/rooftop-unit.yaml: gross 2,400 + 60 + 500 (hook
    block) = 2,960 kg; the published chart prints 12.5 t at 9 m and 7.8 t at 14 m on the
    27.3 m boom: 23.68 % at the pick, 37.95 % at the set. Four legs at 60 deg on a rigid unit
    hang on two: (2,400 + 60) x 9.81 / (2 sin 60) = 13,932.96 N each, WLL 2 t = 19,620 N.
    Reeving: 2,960 x 9.81 = 29,037.6 N at 50 kN: 1 part, 2 reeved. The unit's bottom at the
    set: 18.5 - 2.1 tan 60 - 1.6 = 13.263 m, 1.263 m over the 12 m roof. The slews' rope: the
    tip at 14 m, 2.8 + 27.3 sin(acos(15.2 / 27.3)) = 25.477 m up (the spec's foot pin at
    (-1.2, 2.8) m), to the hook at the 20 m travel height, 2.1 tan 60 = 3.637 m of slings and
    0.8 m down to the centre of gravity: 9.914 m."""
    code, data, _ = _run(cli, LIFTS / "rooftop-unit.yaml")
    assert code == 0 and data["permitted"] and not data["critical"]
    assert data["gross_load_kg"] == 2960.0
    assert data["pick"]["utilisation"] == pytest.approx(2960 / 12500, rel=1e-12)
    assert data["set"]["utilisation"] == pytest.approx(2960 / 7800, rel=1e-12)
    assert data["utilisation"] == pytest.approx(2960 / 7800, rel=1e-12)  # checked at the governing radius
    assert (data["pick"]["hook_height_m"], data["set"]["hook_height_m"]) == (6.5, 18.5)
    assert [leg["tension_n"] for leg in data["rigging"]["legs"]] == pytest.approx([13932.96] * 4, abs=0.01)
    assert {leg["wll_n"] for leg in data["rigging"]["legs"]} == {19620.0}
    assert data["reeving"] == {"line_pull_n": 50000.0, "parts_needed": 1, "parts_reeved": 2, "ok": True}
    building = next(c for c in data["clearances"] if c["obstacle"] == "building")
    assert building["clearance_m"] == pytest.approx(18.5 - 2.1 * math.tan(math.radians(60)) - 1.6 - 12.0, abs=1e-9)
    assert all(c["ok"] for c in data["clearances"]) and len(data["clearances"]) == 2
    tip = 2.8 + 27.3 * math.sin(math.acos(15.2 / 27.3))
    assert data["rope_length_m"] == pytest.approx(tip - 20.0 + 2.1 * math.tan(math.radians(60)) + 0.8, abs=1e-9)


def test_the_steel_beam_on_a_two_leg_bridle(cli):
    """examples/lifts/steel-beam.yaml on the AT-60 (uncalibrated, said so): the bridle's legs
    at 48.5 and 50.0 deg are warned of (below 60 deg), not refused (above 30 deg); their
    vertical components carry the beam and rigging, (2,600 + 40) x 9.81 = 25,898.4 N, and
    the horizontal ones cancel (the independent check of the solved tensions)."""
    code, data, _ = _run(cli, LIFTS / "steel-beam.yaml")
    assert code == 0 and data["permitted"]
    assert data["provenance"]["calibrated"] is False
    legs = data["rigging"]["legs"]
    assert [round(leg["angle_deg"], 1) for leg in legs] == [48.5, 50.0]
    up = sum(leg["tension_n"] * math.sin(math.radians(leg["angle_deg"])) for leg in legs)
    across = legs[0]["tension_n"] * math.cos(math.radians(legs[0]["angle_deg"])) - \
        legs[1]["tension_n"] * math.cos(math.radians(legs[1]["angle_deg"]))
    assert up == pytest.approx(2640 * G, rel=1e-9) and abs(across) <= 1e-9 * up
    assert sum("below 60 deg" in note for note in data["notes"]) == 2
    assert data["rigging"]["tilt_deg"] == pytest.approx(0.4, abs=0.05)


def test_the_lift_under_the_power_line_is_refused(cli):
    """examples/lifts/power-line.yaml: the path crosses under the 11 kV line, so the rope comes
    within centimetres of it, far inside OSHA's 10 ft (3.048 m); refused (exit 3), and
    critical for the power line."""
    code, data, _ = _run(cli, LIFTS / "power-line.yaml")
    assert code == 3 and not data["permitted"]
    assert [r["code"] for r in data["reasons"]] == ["power_line"]
    line = data["clearances"][0]
    assert line["required_m"] == pytest.approx(3.048) and line["clearance_m"] < 0.5 and not line["ok"]
    assert data["critical"] and data["critical_reasons"] == ["near power lines"]


def _set(data: dict, path: str, value: object) -> None:
    keys = path.split(".")
    node = data
    for key in keys[:-1]:
        node = node[int(key)] if isinstance(node, list) else node[key]
    if value is _DELETE:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value


_DELETE = object()


@pytest.mark.parametrize("path, value, field, message", [
    ("pick.radius", "far", "pick.radius", "far"),  # wrong type
    ("load.weight_source", _DELETE, "load.weight_source", "required field is missing"),
    ("load.weight", "3 ton", "load.weight", "'3 ton' is ambiguous"),
    ("rigging.sling", 2, "rigging", "unknown key 'sling'"),
    ("rigging.legs", [{"wll": "2 t", "angle": 95}], "rigging.legs[0].angle", "95 deg is not a leg angle"),
    ("rigging.legs", [{"wll": "2 t", "attach": -1, "length": 0.5}, {"wll": "2 t", "attach": 1, "length": 0.5}],
     "rigging.legs", "cannot meet at one hook"),
    ("set.slew", -90, "set.slew", "must differ from pick.slew"),
    ("set.hook_height", 40, "set.hook_height", "would be at or above the boom tip"),
    # 3 - 2.1 tan 60 - 1.6 = -2.24 m
    ("pick.hook_height", 3, "pick.hook_height", "the load's bottom would be 2.24 m below ground"),
    ("crane.configuration", "nine tonnes", "crane.configuration", "nine tonnes"),
    ("crane.spec", "nowhere.yaml", "crane.spec", "is not a file"),
    ("rigging.legs", [{"wll": "5 t", "angle": 90}], "rigging.height", "vertical legs"),
    ("rigging.legs", [{"wll": "5 t", "angle": 90}, {"wll": "5 t", "angle": 90}], "rigging.legs", "spreader"),
    ("rigging.legs", [{"wll": "5 t", "angle": 60}], "rigging.legs[0].angle", "a single leg hangs vertical"),
    ("reeving", {"parts": 2}, "reeving.line_pull", "the spec gives no hoist.line_pull"),
    ("reeving", {"parts": 2.5, "line_pull": "50 kN"}, "reeving.parts", "2.5"),
    ("obstacles.power_lines", [{"name": "HV", "start": [0, 30], "end": [10, 30], "height": 30,
                                "voltage": "1200 kV"}], "obstacles.power_lines[0].approach_distance", "utility"),
])
def test_a_bad_lift_file_is_one_message_naming_the_field(cli, tmp_path, path, value, field, message):
    data = _rooftop()
    _set(data, path, value)
    code, out, err = cli("lift", _write(tmp_path, data), "--json")
    assert code == 2 and "Traceback" not in err
    assert err.startswith("error: ") and err.count("error: ") == 1
    assert message in err
    assert json.loads(out)["error"]["field"] == field


def test_the_options_override_the_file(cli, tmp_path):
    """--load, --radius (pick and set), --from (the pick's slew), --wind and --rope (instead of
    the rope from the file's heights) replace the file's values; what no option names stays
    the file's. Hand calculation of the legs: (3,000 + 60)
    x 9.81 = 30,018.6 N, / (2 sin 60) = 17,331.25 N. At 12 m the unit is set over the parapet (10-10.3 m,
    13.1 m high; the unit's plan circle reaches 12 - 2.371 = 9.63 m): its bottom,
    18.5 - 2.1 tan 60 - 1.6 = 13.263 m, clears the parapet by 0.163 m, under the 1 m minimum:
    refused for that alone."""
    code, data, _ = _run(cli, _write(tmp_path, _rooftop()), "--load", "3 t", "--radius", "12", "--from", "-80",
                         "--wind", "4 m/s", "--rope", "7")
    assert code == 3 and [r["code"] for r in data["reasons"]] == ["clearance"]
    parapet = data["reasons"][0]
    assert parapet["obstacle"] == "front parapet" and parapet["part"] == "load"
    assert parapet["clearance_m"] == pytest.approx(18.5 - 2.1 * math.tan(math.radians(60)) - 1.6 - 13.1, abs=1e-9)
    assert data["load_kg"] == 3000.0 and data["load_given"] == "3 t"
    assert (data["pick"]["radius_m"], data["set"]["radius_m"]) == (12.0, 12.0)
    assert (data["pick"]["slew_deg"], data["set"]["slew_deg"]) == (-80.0, 0.0)
    assert data["sector"] == {"start_deg": -80.0, "end_deg": 0.0}
    assert data["wind"]["speed_m_s"] == 4.0 and data["rope_length_m"] == 7.0
    assert data["set"]["hook_height_m"] == 18.5  # the file's
    assert data["rigging"]["legs"][0]["tension_n"] == pytest.approx(17331.25, abs=0.01)


def test_a_bad_option_over_a_lift_file_names_the_option(cli, tmp_path):
    code, _, err = cli("lift", _write(tmp_path, _rooftop()), "--config", "nine tonnes")
    assert code == 2 and err.startswith("error: --config: ")
    code, _, err = cli("lift", _write(tmp_path, _rooftop()), "--load", "3 ton")
    assert code == 2 and err.startswith("error: --load: '3 ton' is ambiguous")


def test_init_writes_a_template_that_loads_and_checks(cli, tmp_path):
    """The template for the LTM 1050-3.1 written next to nothing else: it names the spec by a
    relative path, loads, and its lift is permitted; a second --init refuses to overwrite it."""
    plan = tmp_path / "new" / "plan.yaml"
    plan.parent.mkdir()
    code, _, err = cli("lift", SPECS / "ltm-1050-3.1.yaml", "--init", plan)
    assert code == 0 and "wrote" in err
    text = plan.read_text()
    assert text.startswith("# Lift file for crane-advisor")
    assert not yaml.safe_load(text)["crane"]["spec"].startswith("/")
    code, data, _ = _run(cli, plan)
    assert code == 0 and data["permitted"]
    assert (data["pick"]["radius_m"], data["set"]["radius_m"]) == (9.0, 14.0)
    code, _, err = cli("lift", "--init", plan)
    assert code == 2 and "exists" in err and plan.read_text() == text


def test_the_template_without_a_spec_is_the_rooftop_example():
    """The template names the repository's LTM spec and holds the example's lift."""
    written = parse_lift_file(yaml.safe_load(template()), ROOT / "plan.yaml").plan
    example = parse_lift_file(yaml.safe_load((LIFTS / "rooftop-unit.yaml").read_text()), LIFTS / "x.yaml").plan
    assert written.model_dump(exclude={"crane"}) == example.model_dump(exclude={"crane"})
    assert (ROOT / written.crane.spec).resolve() == (LIFTS / example.crane.spec).resolve()


def test_the_old_command_line_needs_its_three_options(cli):
    code, _, err = cli("lift", SPECS / "ltm-1050-3.1.yaml", "--radius", "10", "--load", "1000")
    assert code == 2 and err.startswith("error: --boom-length: missing")
    code, _, err = cli("lift")
    assert code == 2 and err.startswith("error: SPEC: ")


def test_a_lift_on_the_command_line_says_whether_it_is_critical(cli):
    """The old command line: 12,000 + 500 kg at 10 m on the 22 m boom, rated 13.4 t: 93 %,
    critical; pick and set are the sector's ends at the one radius, no hook heights; the boom
    at acos((10 + 1.2) / 22) = 59.4 deg (the foot pin 1.2 m behind the axis, 2.8 m up)."""
    code, data, _ = _run(cli, SPECS / "ltm-1050-3.1.yaml", "--boom-length", "22", "--radius", "10", "--load",
                         "12000")
    assert code == 0
    assert data["critical"] and data["critical_reasons"] == ["utilisation 93 % (75 % or more)"]
    assert data["pick"] == {"radius_m": 10.0, "slew_deg": 90.0, "hook_height_m": None, "rated_load_kg": 13400.0,
                            "utilisation": 12500 / 13400, "boom_angle_deg": pytest.approx(math.degrees(math.acos(
                                11.2 / 22.0)), abs=1e-12), "tip_height_m": pytest.approx(
                                2.8 + 22 * math.sin(math.acos(11.2 / 22.0)), abs=1e-12)}
    assert data["clearances"] == [] and data["rigging"]["legs"] == [] and data["reeving"] is None



def test_the_centre_of_gravity_defaults_to_the_middle_of_the_load():
    data = _rooftop()
    del data["load"]["cog_offset"]
    plan = parse_lift_file(data, ROOT / "plan.yaml").plan
    assert plan.load.cog_m == (0.0, -0.8)  # half the 1.6 m height below the top


def _copied_specs(tmp_path: Path) -> Path:
    """crane_specs/ copied (the LTM's published chart is a path relative to its spec)."""
    shutil.copytree(SPECS, tmp_path / "specs")
    return tmp_path / "specs" / "ltm-1050-3.1.yaml"


def test_the_reeving_takes_the_specs_line_pull(cli, tmp_path):
    """A spec with hoist.line_pull: a lift file's reeving without one is checked with it.
    Hand calculation: 2,960 kg x 9.81 = 29,037.6 N at 10 kN a line: 3 parts, 2 reeved: refused."""
    spec = _copied_specs(tmp_path)
    spec.write_text(spec.read_text().replace("  hook_mass: 500", "  line_pull: 10 kN\n  hook_mass: 500", 1))
    data = _rooftop()
    data["crane"]["spec"] = "specs/ltm-1050-3.1.yaml"
    data["reeving"] = {"parts": 2}
    code, out, _ = _run(cli, _write(tmp_path, data))
    assert code == 3
    assert [r["code"] for r in out["reasons"]] == ["reeving"]
    assert out["reeving"] == {"line_pull_n": 10000.0, "parts_needed": 3, "parts_reeved": 2, "ok": False}


def test_the_plan_pdf_may_not_overwrite_the_spec_the_lift_file_names(cli, tmp_path):
    spec = _copied_specs(tmp_path)
    before = spec.read_text()
    data = _rooftop()
    data["crane"]["spec"] = "specs/ltm-1050-3.1.yaml"
    code, _, err = cli("lift", _write(tmp_path, data), "-o", spec)
    assert code == 2 and err.startswith("error: -o: ") and spec.read_text() == before


def test_a_rising_column_says_where_the_pads_are_checked():
    """The published chart's 16.7 m boom rates 26.5 t at 4 m and 27.8 t at 5 m (rising): on a
    path from 4 m to 5 m the 4 m cell governs every radius short of 5 m (the trade's rule: the
    smaller bracketing rating), the farthest sampled 4.95 m; a note says the path reaches 5 m."""
    from crane_advisor import Crane, load_spec
    from crane_advisor.lift.plan_check import plan_checks, plan_path

    data = _rooftop()
    data["crane"]["boom_length"] = 16.7
    data["pick"].update(radius=4, hook_height=6.5)
    data["set"].update(radius=5, hook_height=12)
    data["travel_height"] = 12
    data["obstacles"]["boxes"] = []
    plan = parse_lift_file(data, ROOT / "plan.yaml").plan
    crane = Crane.from_spec(load_spec(SPECS / "ltm-1050-3.1.yaml"), plan.crane.configuration)
    path = plan_path(crane, plan)
    assert (path.governing_radius_m, path.governing_rated_kg) == (4.95, 26500.0)
    assert path.set.rated_kg == 27800.0
    notes = [n.values["text"] for n in plan_checks(crane, plan, path).notes]
    assert any("the path reaches 5 m" in n for n in notes)


@pytest.mark.parametrize("angle, refused, warned", [(25.0, True, False), (45.0, False, True), (60.0, False, False)])
def test_a_flat_leg_is_refused_and_a_low_one_warned(angle, refused, warned):
    """Below 30 deg from horizontal a leg is refused, below 60 deg warned of. Hand calculation
    at 25 deg on two of the four legs: (2,400 + 60) x 9.81 / (2 sin 25) = 28,551.3 N, above
    the 2 t WLL (19,620 N): refused for the tension too."""
    from crane_advisor import Crane, load_spec
    from crane_advisor.lift.plan_check import plan_checks, plan_path
    from crane_advisor.lift.request import Reason

    data = _rooftop()
    data["rigging"]["height"] = 3.0  # the clearances are not the point here
    for leg in data["rigging"]["legs"]:
        leg["angle"] = angle
    plan = parse_lift_file(data, ROOT / "plan.yaml").plan
    crane = Crane.from_spec(load_spec(SPECS / "ltm-1050-3.1.yaml"), plan.crane.configuration)
    checks = plan_checks(crane, plan, plan_path(crane, plan))
    codes = {f.code for f in checks.findings}
    assert (Reason.SLING_ANGLE in codes) is refused
    assert any("below 60 deg" in n.values.get("text", "") for n in checks.notes) is warned
    if refused:
        assert Reason.SLING_OVERLOAD in codes
        assert checks.slings.legs[0].tension_n == pytest.approx(28551.3, abs=0.1)


def test_the_plan_pdf_is_dated_by_the_lift_file(cli, tmp_path):
    """job.date dates the plan (no --date given), and the refusal is on it."""
    from pypdf import PdfReader

    pdf = tmp_path / "plan.pdf"
    code, _, _ = cli("lift", LIFTS / "power-line.yaml", "--engine", "pendulum", "-o", pdf)
    assert code == 3
    text = " ".join(page.extract_text() for page in PdfReader(pdf).pages)
    assert "2027-03-10" in text and "within 0.03 m of power line" in " ".join(text.split())


def test_a_lift_file_that_does_not_read_is_said_so(cli, tmp_path):
    """YAML aliases in a lift file: refused as in a spec, the message naming the lift file."""
    path = tmp_path / "plan.yaml"
    path.write_text("job: &j {name: x}\ncrane: *j\n")
    code, _, err = cli("lift", path)
    assert code == 2 and "YAML aliases (*j) are not allowed in a lift file" in err
