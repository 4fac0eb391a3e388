"""Every command of the README's command table prints the right numbers, not only exit 0.

``tests/test_doc_examples.py`` runs the commands the pages show and compares their output
with the lines shown; that proves the pages are current, not that a number is right. Here
each command's numbers are checked against something independent of the code that printed
them: a closed form, the library called directly, or, for the PDFs, the ``--json`` of the
same run. :data:`NUMBER_TESTS` names, for each command of the table, the test that does it
(some live in the command's own test file); :func:`test_every_command_has_a_number_test`
fails for a command added to the table without one.

Where a command simulates, it runs the lab crane with ``--engine pendulum``, to stay fast.
"""

from __future__ import annotations

import importlib
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from pypdf import PdfReader

from crane_advisor import Crane, load_chart, load_spec
from crane_advisor.crane_spec.document import spec_digest
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.engines import Engine, simulate

from .conftest import LAB, ROOT

G = 9.81
FT = 0.3048

#: command of the README's table -> the test that checks its numbers ("module::function").
NUMBER_TESTS = {
    "validate": "test_cli_numbers::test_validate_prints_the_specs_numbers",
    "chart": "test_chart::test_chart_marks_governing_limits",
    "shaper": "test_cli_shaper::test_shaper_json_round_trips_against_the_library",
    "shape": "test_cli_shaper::test_shape_acceleration_matches_pipeline_and_closed_form",
    "simulate": "test_cli_numbers::test_simulate_prints_the_librarys_slews",
    "similarity": "test_cli_numbers::test_similarity_is_the_closed_form",
    "envelope": "test_cli_numbers::test_envelope_prints_the_librarys_envelope",
    "report": "test_report::test_pdf_numbers_match_the_json_outputs",
    "lift": "test_cli_numbers::test_lift_card_and_plan_say_the_numbers_of_the_json",
    "calibrate": "test_calibrate::test_command_writes_the_spec_and_json",
    "trials": "test_cli_numbers::test_trials_summary_is_its_trials",
    "drive": "test_cli_numbers::test_drive_headless_prints_the_sessions_numbers",
}


def test_every_command_has_a_number_test():
    table = (ROOT / "README.md").read_text().split("| command | what it does |")[1].split("\n\n")[0]
    commands = re.findall(r"^\| `([a-z]+)[ `]", table, flags=re.MULTILINE)
    assert len(set(commands)) == 12 and set(commands) == set(NUMBER_TESTS), commands  # lift: a spec, a lift file
    for command, where in NUMBER_TESTS.items():
        module, function = where.split("::")
        assert callable(getattr(importlib.import_module(f"tests.{module}"), function, None)), (command, where)


def _words(text: str) -> str:
    """``text`` without the tables' box drawing, every run of whitespace one space (rich
    wraps and pads its tables)."""
    return " ".join(re.sub("[\u2500-\u257f]", " ", text).split())


def _down(value: float, decimals: int) -> str:
    """``value`` rounded down to ``decimals`` decimals, as a speed limit is printed."""
    scale = 10**decimals
    return f"{math.floor(round(value * scale, 6)) / scale:.{decimals}f}"


# ------------------------------------------------------------------------------- validate


def test_validate_prints_the_specs_numbers(cli):
    spec = load_spec(LAB)
    pads = np.asarray(spec.carrier.outriggers)
    xs, ys = sorted(set(pads[:, 0])), sorted(set(pads[:, 1]))
    assert len(pads) == 4 and len(xs) == len(ys) == 2  # a rectangle about the axes: its lines by hand
    code, out, err = cli("validate", LAB)
    assert code == 0, err
    words = _words(out)
    assert f"4 outrigger pads, spread {xs[1] - xs[0]:.4g} m x {ys[1] - ys[0]:.4g} m" in words  # 0.502 m x 0.5 m
    speed = spec.slew.max_speed
    assert f"max {speed:.1f} deg/s ({speed / 6:.2f} rpm)" in words  # 1 rpm = 6 deg/s
    nearest = min(xs[1], -xs[0], ys[1], -ys[0])  # the slew axis's distance to the nearest pad line
    assert f"nearest tipping line {nearest:.4g} m from the slew axis" in words  # the rear line, 0.052 m
    assert f"rated = {spec.limits.tipping_fraction:g} x T" in words
    assert f"turntable {spec.limits.turntable_moment:.1f} N m" in words
    assert f"chart radii {', '.join(f'{r:g} m' for r in spec.chart.radii)}" in words
    assert spec_digest(spec)[:16] in words
    code, out, _ = cli("validate", LAB, "--json")
    data = json.loads(out)
    assert data["digest"] == spec_digest(spec) and data["spec"] == spec.model_dump(mode="json")


# ----------------------------------------------------------------------------- similarity


def _similar_speed(speed_deg_s: float, from_m: float, to_m: float, g: float = G) -> float:
    """Equal slew rate / omega_n, omega_n = sqrt(g / l): the closed form."""
    return speed_deg_s * math.sqrt(g / to_m) / math.sqrt(g / from_m)


@pytest.mark.parametrize("speed, from_rope, to_rope, deg_s, from_m, to_m, gravity", [
    ("1.1 rpm", "39 ft", "0.5715", 6.6, 39 * FT, 0.5715, G),  # the seed paper's full-size crane to the lab's
    ("10", "1", "4", 10.0, 1.0, 4.0, G),  # four times the rope: half the speed
    ("0.05 rad/s", "20 m", "5 m", math.degrees(0.05), 20.0, 5.0, 1.62),  # g cancels: the Moon's gives the same
])
def test_similarity_is_the_closed_form(cli, speed, from_rope, to_rope, deg_s, from_m, to_m, gravity):
    code, out, err = cli("similarity", "--speed", speed, "--from-rope", from_rope, "--to-rope", to_rope,
                         "--gravity", str(gravity), "--json")
    assert code == 0, err
    data = json.loads(out)
    expected = _similar_speed(deg_s, from_m, to_m, gravity)
    assert data["to"]["speed_deg_s"] == pytest.approx(expected, rel=1e-12)
    assert data["to"]["speed_rpm"] == pytest.approx(expected / 6, rel=1e-12)
    assert data["from"]["speed_deg_s"] == pytest.approx(deg_s, rel=1e-12)
    for end, rope in (("from", from_m), ("to", to_m)):
        assert data[end]["rope_length_m"] == pytest.approx(rope, rel=1e-12)
        assert data[end]["omega_n_rad_s"] == pytest.approx(math.sqrt(gravity / rope), rel=1e-12)
    assert data["slew_rate_over_omega_n"] == pytest.approx(math.radians(deg_s) / math.sqrt(gravity / from_m),
                                                           rel=1e-12)
    code, table, _ = cli("similarity", "--speed", speed, "--from-rope", from_rope, "--to-rope", to_rope,
                         "--gravity", str(gravity))
    assert f"{expected:.1f} deg/s ({expected / 6:.2f} rpm)" in _words(table)


def test_the_seed_papers_similar_speed(cli):
    # 1.1 rpm on 39 ft is 30.1 deg/s on the lab's 0.5715 m rope: the lab crane's drive max
    code, table, _ = cli("similarity", "--speed", "1.1 rpm", "--from-rope", "39 ft", "--to-rope", "0.5715")
    assert code == 0
    assert _similar_speed(6.6, 39 * FT, 0.5715) == pytest.approx(30.1006, abs=1e-4)
    assert "30.1 deg/s (5.02 rpm)" in _words(table) and "6.6 deg/s (1.10 rpm)" in _words(table)


# ------------------------------------------------------------------------------- simulate


def test_simulate_prints_the_librarys_slews(cli):
    """The seed experiment (0.5 kg at 0.7 m on the 0.9144 m boom, 30.1 deg/s): the JSON is the
    library's slews, the table prints them, and unshaped tips while shaped does not."""
    crane = Crane.from_spec(load_spec(LAB))
    args = ("simulate", LAB, "--radius", "0.7", "--load", "0.5", "--engine", "pendulum", "--compare")
    code, out, err = cli(*args, "--json")
    assert code == 0, err
    runs = json.loads(out)["runs"]
    assert [run.pop("load_given") for run in runs] == ["0.5", "0.5"]  # the --load as typed
    # the command keeps the traces (for --trace and --plot): the reduced-order engine's peaks
    # are then those of every step, not of the recorded samples
    # simulate asks for the advice's reserve (--reserve, 0.25): a slew near it is refined
    library = [simulate(crane, SlewCase(0.9144, 0.7, 0.5, 30.1, command=command).with_(thresholds=(0.25,)),
                        Engine.PENDULUM, keep_trace=True).to_dict() for command in ("unshaped", "shaped")]
    assert json.loads(json.dumps(library)) == runs
    unshaped, shaped = runs
    assert unshaped["tipped"] and not shaped["tipped"]
    code, table, _ = cli(*args)
    words = _words(table)
    assert "outcome TIPPED ok" in words
    assert f"tipped at {unshaped['tip_time_s']:.2f} s -" in words
    assert f"peak swing (total) {unshaped['peak_swing_deg']:.2f} deg {shaped['peak_swing_deg']:.2f} deg" in words
    assert f"completion time (at rest at the target) not completed {shaped['completion_time_s']:.2f} s" in words
    assert (f"min stability margin (CoP / static) {unshaped['min_stability_margin']:.3f}"
            f" {shaped['min_stability_margin']:.3f}") in words
    assert f"final slew angle {unshaped['final_slew_angle_deg']:.2f} deg {shaped['final_slew_angle_deg']:.2f}" in words


# ------------------------------------------------------------------------------- envelope


def test_envelope_prints_the_librarys_envelope(cli):
    from crane_advisor.envelope import EnvelopeSettings, compute_envelope

    settings = EnvelopeSettings(engine="pendulum", boom_lengths_m=(0.6096,), scan_step=0.25, resolution=0.05)
    args = ("envelope", LAB, "--engine", "pendulum", "--boom-length", "0.6096", "--scan-step", "0.25",
            "--resolution", "0.05", "--no-cache", "--jobs", "1")
    code, out, err = cli(*args, "--json")
    assert code == 0, err
    data = json.loads(out)
    library = compute_envelope(load_spec(LAB), settings, jobs=1, cache_dir=None)
    assert data == json.loads(json.dumps(library.to_dict()))
    rated = load_chart(load_spec(LAB))
    simulated = [r for r in data["rows"] if r["unshaped"] is not None]
    assert simulated
    for row in simulated:  # at the rated load of the static chart
        assert row["load_kg"] == rated.cell(row["boom_length_m"], row["radius_m"]).rated_load_kg
    code, table, _ = cli(*args)
    words = _words(table)
    for row in simulated:
        off, on = row["unshaped"], row["shaped"]

        def speed(scan):
            mark = ">=" if scan["scan_limited"] else ""
            return f"{mark}{scan['max_safe_speed_deg_s']:.1f} | {scan['max_safe_speed_deg_s'] / 6:.2f}"

        def limited(scan):
            return scan["limited_by"] or ("scan limit" if scan["scan_limited"] else "-")

        change = 100 * (on["completion_time_s"] / off["completion_time_s"] - 1)
        head = f"{row['boom_length_m']:g} m {row['radius_m']:g} m {row['load_kg']:.2f} kg {speed(off)} {speed(on)}"
        tail = (f"{off['peak_swing_deg']:.1f} | {on['peak_swing_deg']:.1f}"
                f" {off['completion_time_s']:.2f} | {on['completion_time_s']:.2f} {change:+.0f} %")
        # the limited-by cell: unshaped on the row's first line, shaped on its second
        assert f"{head} {limited(off)} | {tail} {limited(on)}" in words, row


# ----------------------------------------------------------------------------------- lift


def _pdf_text(path: Path) -> str:
    return _words(" ".join(page.extract_text() for page in PdfReader(path).pages))


def test_lift_card_and_plan_say_the_numbers_of_the_json(cli, tmp_path):
    card, plan = tmp_path / "card.pdf", tmp_path / "plan.pdf"
    code, out, err = cli("lift", LAB, "--boom-length", "0.9144", "--radius", "0.7", "--load", "0.45",
                         "--engine", "pendulum", "--card", card, "-o", plan, "--date", "2026-12-13", "--json")
    assert code == 0, err
    data = json.loads(out)
    rec = data["recommended"]
    off, on = rec["shaper_off_deg_s"], rec["shaper_on_deg_s"]
    gross, rated = data["gross_load_kg"], data["rated_load_kg"]
    assert gross == pytest.approx(0.45) and data["utilisation"] == pytest.approx(gross / rated)
    assert rated == load_chart(load_spec(LAB)).cell(0.9144, 0.7).rated_load_kg

    def limit(deg_s):  # a speed limit is printed rounded down, never above itself (1 rpm = 6 deg/s)
        return f"{_down(deg_s, 1)} deg/s, {_down(deg_s / 6, 2)} rpm"

    text = _pdf_text(card)
    assert f"Shaper ON {rec['joystick_percent_on']} % {limit(on)}" in text  # 100 % 30.1 deg/s, 5.01 rpm
    assert f"Shaper OFF {rec['joystick_percent_off']} % {limit(off)}" in text
    assert f"Do not slew unshaped above {rec['joystick_percent_off']} % ({limit(off)})" in text
    assert f"Gross load {gross:.3f} kg" in text
    assert "2026-12-13" in text
    text = _pdf_text(plan)
    assert f"= {gross:.3f} kg gross" in text
    assert f"rated load here (this rope) model chart, boom 0.9144 m, radius 0.7 m: {rated:.3f} kg" in text
    assert f"utilisation {100 * data['utilisation']:.0f} % of the rated load" in text
    assert (f"recommended max (joystick) {rec['joystick_percent_off']} % = {limit(off)}"
            f" {rec['joystick_percent_on']} % = {limit(on)}") in text
    assert f"slews simulated {data['unshaped']['simulations']} {data['shaped']['simulations']}" in text
    # the JSON's speeds are the advice's rule: the drive max with the shaper, the floor percentage
    assert on == pytest.approx(data["drive_max_deg_s"])
    assert rec["joystick_percent_off"] == math.floor(100 * off / data["drive_max_deg_s"] + 1e-9)


# --------------------------------------------------------------------------------- trials


def test_trials_summary_is_its_trials(cli):
    from scipy.stats import wilcoxon

    code, out, err = cli("trials", LAB, "--radius", "0.7", "--boom-length", "0.9144", "--load", "0.5",
                         "--engine", "pendulum", "--participants", "3", "--trials", "2", "--jobs", "1", "--json")
    assert code == 0, err
    data = json.loads(out)
    trials = data["trials"]
    assert len(trials) == 6
    for mode in ("unshaped", "shaped"):
        mine = [t for t in trials if t["mode"] == mode]
        times = [t["completion_time_s"] for t in mine if t["completion_time_s"] is not None]
        summary = data["summary"][mode]
        assert summary["trials"] == len(mine) == 3
        assert summary["mean_peak_swing_deg"] == pytest.approx(np.mean([t["peak_swing_deg"] for t in mine]))
        assert summary["mean_collisions"] == pytest.approx(np.mean([t["collisions"] for t in mine]))
        assert summary["tip_overs"] == sum(t["tipped"] for t in mine) and summary["completed"] == len(times)
        if times:
            assert summary["mean_completion_time_s"] == pytest.approx(np.mean(times))
    # the paired test of the per-participant peak swings, by scipy: one trial per mode each here
    swing = {(t["participant"], t["mode"]): t["peak_swing_deg"] for t in trials}
    people = sorted({t["participant"] for t in trials})
    unshaped, shaped = ([swing[p, m] for p in people] for m in ("unshaped", "shaped"))
    test = data["tests"]["peak_swing"]
    assert test["p_value"] == pytest.approx(wilcoxon(unshaped, shaped, method="exact").pvalue)
    assert test["n"] == len(people) and test["method"] == "exact"


# ---------------------------------------------------------------------------------- drive


def test_drive_headless_prints_the_sessions_numbers(cli, tmp_path):
    from crane_advisor.dynamics.defaults import resolve_case
    from crane_advisor.trials.course import default_course_path, load_course
    from crane_advisor.trials.drive import DriveSession
    from crane_advisor.trials.joystick import read_joystick_log

    log = tmp_path / "in.csv"
    log.write_text("time_s,stick,toggle_shaper\n0,1,0\n1.0,0,1\n")
    args = ("drive", LAB, "--radius", "0.7", "--boom-length", "0.9144", "--load", "0.5", "--headless",
            "--replay", log, "--duration", "3")
    code, out, err = cli(*args, "--json")
    assert code == 0, err
    data = json.loads(out)
    crane, course = Crane.from_spec(load_spec(LAB)), load_course(default_course_path())
    case = resolve_case(crane, 0.7, boom_length_m=0.9144, load_kg=0.5, start_deg=course.start_deg,
                        end_deg=course.target_deg)
    session = DriveSession(crane, case, course, gui=False)
    try:
        library = session.run(read_joystick_log(str(log)), duration_s=3.0, real_time=False)
    finally:
        session.close()
    assert data == json.loads(json.dumps(library))
    assert data["shaped"] is True and data["time_s"] <= 3.0  # the shaper toggled on at 1 s
    code, line, _ = cli(*args)
    assert (f"drove {data['time_s']:.1f} s: slew angle {data['slew_angle_deg']:.1f} deg, peak swing"
            f" {data['peak_swing_deg']:.1f} deg, min stability margin {data['min_stability_margin']:.2f},"
            f" collisions {data['collisions']}") in _words(line)
