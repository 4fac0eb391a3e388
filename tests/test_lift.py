"""The lift check: static pad loads against an independent rigid-plate calculation, the
wind formulas, the wind force in both engines, the advice re-simulated, the verdicts and
exit codes of the CLI, and the cab card."""

from __future__ import annotations

import io
import json
import math
import re
import shutil
import subprocess

import numpy as np
import pytest
from pypdf import PdfReader

from crane_advisor import Crane, load_spec
from crane_advisor.core.formatting import UnitSystem
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.engines import Engine, simulate
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.lift.check import check_lift
from crane_advisor.lift.request import LiftRequest, Reason
from crane_advisor.lift.speeds import keeps_reserve
from crane_advisor.lift.static_checks import sector_pad_loads
from crane_advisor.report.lift_card import card_lines, render_card
from crane_advisor.report.lift_pages import render_plan
from crane_advisor.statics.ground import Mat, Soil, parse_mat, parse_soil
from crane_advisor.statics.stability import pad_reactions
from crane_advisor.statics.wind import permissible_wind_speed, wind_force

from .conftest import FULL, LAB, SPECS

LTM = SPECS / "ltm-1050-3.1.yaml"


@pytest.fixture(scope="module")
def lab() -> Crane:
    return Crane.from_spec(load_spec(LAB))


@pytest.fixture(scope="module")
def at60() -> Crane:
    return Crane.from_spec(load_spec(FULL))


@pytest.fixture(scope="module")
def lab_lift(lab: Crane, session_cache_home):
    """The lab crane at R 0.7 m with 0.45 kg (92 % of the rated 0.488 kg), PyBullet: the README's
    lift, its slews from the session's cache where the documented command ran first."""
    request = LiftRequest(0.9144, 0.7, 0.45, mat=Mat(0.05, 0.05), soil=Soil(50e3), engine=Engine.PYBULLET)
    return check_lift(lab, request, cache_dir=session_cache_home / "crane-advisor")


# ------------------------------------------------------------------------------- statics


def _rectangle_closed_form(pads: np.ndarray, weight: float, cog: np.ndarray) -> np.ndarray:
    """Rigid plate on four equal springs at the corners of a rectangle: about its centroid
    the layout is doubly symmetric, so R_i = W/4 + W e_x x_i / sum x^2 + W e_y y_i / sum y^2
    (Shapiro, Cranes and Derricks; the textbook pad-load formula), all pads in contact."""
    centre = pads.mean(axis=0)
    d = pads - centre
    e = cog - centre
    return weight / 4 + weight * e[0] * d[:, 0] / (d[:, 0] ** 2).sum() + weight * e[1] * d[:, 1] / (d[:, 1] ** 2).sum()


def test_pad_reactions_match_the_rectangle_formula_with_all_pads_down():
    pads = np.array([[3.0, -2.5], [3.0, 2.5], [-4.0, 2.5], [-4.0, -2.5]])
    rng = np.random.default_rng(1)
    for _ in range(50):
        cog = np.array([rng.uniform(-1.5, 1.0), rng.uniform(-0.8, 0.8)])
        expected = _rectangle_closed_form(pads, 400e3, cog)
        assert expected.min() > 0  # inside the core: every pad presses
        # the active-set solver and the closed form solve the same linear problem: float agreement
        np.testing.assert_allclose(pad_reactions(pads, 400e3, cog), expected, rtol=1e-10)


def test_a_lifted_pad_leaves_the_statically_determinate_three():
    """Outside the core one pad of four lifts: the carrier stands on the other three, whose
    reactions are the barycentric weights of the CoG in their triangle (statics alone)."""
    pads = np.array([[3.0, -2.5], [3.0, 2.5], [-4.0, 2.5], [-4.0, -2.5]])
    cog = np.array([2.0, 1.6])
    assert _rectangle_closed_form(pads, 1.0, cog).min() < 0  # the 4-pad formula would pull pad 4
    reactions = pad_reactions(pads, 1000.0, cog)
    assert reactions[3] == 0.0
    tri = pads[:3]
    matrix = np.vstack([np.ones(3), tri.T])
    barycentric = np.linalg.solve(matrix, np.array([1.0, *cog]))
    np.testing.assert_allclose(reactions[:3], 1000.0 * barycentric, rtol=1e-10)


def test_sector_pad_loads_balance_the_crane_computed_from_the_spec(at60: Crane):
    """At every sampled slew angle the reactions carry the whole weight and their moment is
    that of the masses as the spec gives them (carrier, superstructure, counterweight, boom
    at its CoM fraction, load at the radius), plus the wind at the tip height."""
    spec = at60.spec
    boom, radius, gross, wind = 23.0, 18.0, 12_000.0, 4_000.0
    angles, reactions = sector_pad_loads(at60, boom, radius, gross, 0.0, 360.0, wind)
    g = spec.gravity
    pose = at60.pose(boom, radius)
    for k in (0, 45, 137, 270):
        a = math.radians(angles[k])
        u = np.array([math.cos(a), math.sin(a)])
        parts = [(spec.carrier.mass, np.array(spec.carrier.center_of_mass[:2])),
                 (spec.superstructure.mass, spec.superstructure.center_of_mass[0] * u),
                 (spec.counterweight.mass, spec.counterweight.center_of_mass[0] * u),
                 (pose.mass, pose.com_r * u), (gross, radius * u)]
        weight = g * sum(m for m, _ in parts)
        moment = g * sum(m * x for m, x in parts) + wind * pose.tip_z * u
        r = reactions[k]
        assert r.sum() == pytest.approx(weight, rel=1e-12)
        np.testing.assert_allclose(at60.pads.T @ r, moment, rtol=1e-9, atol=1e-6 * weight)
        assert r.min() >= 0


def test_the_lift_reports_each_pads_largest_reaction_and_its_pressure(lab_lift):
    for pad in lab_lift.pads:
        # the mat's own weight too: 160 kg/m^2 (a 0.15 m timber mat) x 0.0025 m^2 = 0.4 kg
        assert pad.pressure_pa == pytest.approx((pad.reaction_n + 0.4 * lab_lift.crane.gravity) / 0.0025)
        assert pad.ok is (pad.pressure_pa <= 50e3)
    static = max(p.reaction_n for p in lab_lift.pads)
    ground = lab_lift.ground  # the mats take the larger of the static and the recommended slews' reaction
    assert ground.static_n == static and ground.reaction_n == max(static, ground.dynamic_n)
    # A = R / (p - 160 kg/m^2 g): the needed mat's own weight on the ground too
    assert lab_lift.needed_mat_area_m2 == pytest.approx(ground.reaction_n / (50e3 - 160.0 * lab_lift.crane.gravity))


# ---------------------------------------------------------------------------------- wind


def test_permissible_wind_formula():
    # v = v_chart sqrt(1.2 m^2/t x m / A_W): 20 t with 48 m^2 -> 9 sqrt(0.5)
    assert permissible_wind_speed(9.0, 20_000.0, 48.0) == pytest.approx(9.0 * math.sqrt(0.5), rel=1e-12)
    # four times the area: half the wind speed (the force goes with v^2 A)
    assert permissible_wind_speed(12.0, 5_000.0, 96.0) == pytest.approx(
        0.5 * permissible_wind_speed(12.0, 5_000.0, 24.0), rel=1e-12)
    # at the chart's own 1.2 m^2/t or less: the chart's speed, never more
    assert permissible_wind_speed(9.0, 10_000.0, 12.0) == pytest.approx(9.0)
    assert permissible_wind_speed(9.0, 10_000.0, 1.0) == 9.0
    # the force at the permissible speed equals the chart's force on 1.2 m^2/t (c_w A = A_W)
    v = permissible_wind_speed(9.0, 20_000.0, 48.0)
    assert wind_force(v, 40.0, 1.2) == pytest.approx(wind_force(9.0, 20.0, 1.2), rel=1e-12)


def test_wind_leans_the_load_to_its_equilibrium_in_both_engines(lab: Crane):
    """At rest in a steady force F the rope leans atan(F / (m g)) outward: the engines start
    there and stay there until the slew starts (the first recorded sample, after PyBullet's
    0.25 s on the pads), to 0.01 deg."""
    force, load = 0.3, 0.45
    lean = math.degrees(math.atan(force / (load * lab.gravity)))
    case = SlewCase(0.9144, 0.7, load, 3.0, wind_force_n=force)
    for engine in (Engine.PENDULUM, Engine.PYBULLET):
        trace = simulate(lab, case, engine, keep_trace=True).trace
        assert math.degrees(trace.swing_radial[0]) == pytest.approx(lean, abs=0.01)


def test_both_engines_agree_on_a_slew_in_the_wind(lab: Crane):
    """The swing with a steady wind force agrees between the engines to 1 % (without wind
    they agree to 0.1 % on this case), and wind lowers the stability margin in both."""
    calm = SlewCase(0.9144, 0.7, 0.4, 15.0)
    windy = calm.with_(wind_force_n=0.15)
    runs = {(e, w): simulate(lab, c, e) for e in (Engine.PENDULUM, Engine.PYBULLET) for w, c in (("calm", calm),
                                                                                               ("wind", windy))}
    a, b = runs[Engine.PENDULUM, "wind"], runs[Engine.PYBULLET, "wind"]
    assert a.peak_swing_deg == pytest.approx(b.peak_swing_deg, rel=0.01)
    for engine in (Engine.PENDULUM, Engine.PYBULLET):
        assert runs[engine, "wind"].min_stability_margin < runs[engine, "calm"].min_stability_margin - 0.05


# ------------------------------------------------------------------------------- dynamics


def test_the_recommended_speeds_keep_the_reserve_when_re_simulated(lab: Crane, lab_lift):
    """The advice re-simulated at a quarter of the time step (PyBullet) keeps the reserve with
    no lift-off; the reduced-order engine, an independent model, agrees to 0.1 in margin
    (the two engines' margins differ by up to 0.08 on the lab crane)."""
    reserve = lab_lift.request.reserve
    assert lab_lift.unshaped.recommended_deg_s < lab.drive.max_speed_deg_s  # the unshaped slew is limited
    for limits in (lab_lift.unshaped, lab_lift.shaped):
        case = SlewCase(0.9144, 0.7, lab_lift.gross_load_kg, limits.recommended_deg_s, command=limits.command)
        fine = simulate(lab, case.with_(time_step_s=lab.simulation.time_step / 4), Engine.PYBULLET)
        assert fine.lift_off_time_s is None and not fine.tipped and fine.reached_target
        assert fine.min_stability_margin >= reserve
        other = simulate(lab, case, Engine.PENDULUM)
        assert other.lift_off_time_s is None and other.min_stability_margin >= reserve - 0.1


def test_every_scanned_speed_up_to_the_max_safe_keeps_the_reserve(lab: Crane):
    """The honesty rule of the advice: every scanned speed up to the reported one keeps the
    reserve (re-simulated one by one), and the next scanned speed does not."""
    request = LiftRequest(0.9144, 0.7, 0.45, engine=Engine.PENDULUM)
    lift = check_lift(lab, request)
    off = lift.unshaped
    step = EnvelopeSettings().scan_step * lab.drive.max_speed_deg_s
    k = 1
    while k * step <= off.max_safe_deg_s + 1e-9:
        result = simulate(lab, SlewCase(0.9144, 0.7, lift.gross_load_kg, k * step), Engine.PENDULUM)
        assert keeps_reserve(result, request.reserve), k * step
        k += 1
    assert off.lift_off_deg_s is not None and off.lift_off_deg_s > off.max_safe_deg_s
    assert off.tip_over_deg_s is not None and off.tip_over_deg_s >= off.lift_off_deg_s
    beyond = simulate(lab, SlewCase(0.9144, 0.7, lift.gross_load_kg, off.lift_off_deg_s), Engine.PENDULUM)
    assert beyond.lift_off_time_s is not None or beyond.tipped


def test_a_higher_reserve_never_recommends_more(lab: Crane):
    low = check_lift(lab, LiftRequest(0.9144, 0.7, 0.45, engine=Engine.PENDULUM, reserve=0.1))
    high = check_lift(lab, LiftRequest(0.9144, 0.7, 0.45, engine=Engine.PENDULUM, reserve=0.5))
    assert high.unshaped.max_safe_deg_s < low.unshaped.max_safe_deg_s
    assert high.unshaped.at_recommended.min_stability_margin >= 0.5


def test_the_shaper_follows_the_actual_rope(lab: Crane):
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, 0.3, rope_m=0.4, engine=Engine.PENDULUM))
    assert lift.crane.rope_length == 0.4
    assert lift.shaper.omega_n == pytest.approx(math.sqrt(lab.gravity / 0.4), rel=1e-12)
    low, high = lift.rope_band_m
    assert low < 0.4 < high
    # the band's ends are where the residual swing reaches 5 % of unshaped
    for end in (low, high):
        assert lift.shaper.residual(math.sqrt(lab.gravity / end)) == pytest.approx(0.05, abs=1e-6)


# ------------------------------------------------------------------------------- the CLI


def _lift(cli, *args):
    code, out, err = cli("lift", *args, "--json")
    return code, (json.loads(out) if out.strip() else None), err


def test_a_permitted_lift_exits_0_with_its_advice(cli):
    code, data, _ = _lift(cli, LAB, "--boom-length", "0.9144", "--radius", "0.7", "--load", "450 g",
                          "--engine", "pendulum")
    assert code == 0 and data["permitted"] and data["reasons"] == []
    rec = data["recommended"]
    assert rec["joystick_percent_off"] == math.floor(100 * rec["shaper_off_deg_s"] / data["drive_max_deg_s"] + 1e-9)
    assert rec["shaper_on_deg_s"] == pytest.approx(data["drive_max_deg_s"])
    assert data["gross_load_kg"] == pytest.approx(0.45)
    assert data["utilisation"] == pytest.approx(0.45 / data["rated_load_kg"])
    for key in ("max_safe_deg_s", "lift_off_deg_s", "tip_over_deg_s", "peak_swing_deg", "completion_time_s"):
        assert key in data["unshaped"] and key in data["shaped"]


def test_a_lift_above_the_chart_exits_3_with_its_reasons(cli):
    """Above the rated load, in too much wind for its area, on too small mats: not permitted,
    every reason listed; the dynamic check is not run for a lift outside the chart."""
    code, data, _ = _lift(cli, FULL, "--uncalibrated", "--boom-length", "23", "--radius", "18", "--load", "14 t",
                          "--wind", "12 m/s",
                          "--sail-area", "40 m^2", "--mat", "0.6 m x 0.6 m", "--soil", "firm-clay")
    assert code == 3 and data["permitted"] is False
    codes = {r["code"] for r in data["reasons"]}
    assert codes == {Reason.ABOVE_CHART.value, Reason.WIND.value, Reason.GROUND.value}
    assert data["gross_load_kg"] > data["rated_load_kg"]
    assert data["unshaped"] is None and data["recommended"]["shaper_on_deg_s"] is None
    # 14.45 t (hook block 450 kg) with 48 m^2 of wind resistance area: 9 x sqrt(1.2 x 14.45 / 48) m/s
    gross_t = data["gross_load_kg"] / 1000
    assert data["wind"]["permissible_m_s"] == pytest.approx(9.0 * math.sqrt(1.2 * gross_t / 48.0), rel=1e-12)
    assert data["wind"]["ok"] is False
    assert data["ground"]["allowable_pa"] == 75e3 and data["ground"]["ok"] is False


def test_the_text_output_lists_the_reasons(cli):
    code, out, _ = cli("lift", FULL, "--uncalibrated", "--boom-length", "23", "--radius", "18", "--load", "14 t")
    assert code == 3
    assert "LIFT NOT PERMITTED" in out and "gross load 14,450 kg is 105 % of the rated" in out  # hook block 450 kg


@pytest.mark.parametrize("spec, args", [
    (FULL, ["--boom-length", "23", "--radius", "18", "--load", "11 t", "--rigging", "300 kg"]),
    (LTM, ["--boom-length", "22", "--radius", "12", "--load", "5 t"]),
])
def test_lift_on_the_full_size_specs(cli, spec, args):
    code, data, _ = _lift(cli, spec, *args, "--uncalibrated", "--engine", "pendulum", "--wind", "6 m/s", "--from", "0",
                          "--to", "90")
    assert code == 0, data["reasons"]
    # the 6 m/s is the gust at the tip: the load, lower, feels the profile's share of it
    at_load = data["wind"]["gust_at_load_m_s"]
    assert at_load < 6.0
    assert data["wind"]["force_n"] == pytest.approx(wind_force(at_load, data["wind"]["projected_area_m2"]))
    assert 0 < data["recommended"]["joystick_percent_on"] <= 100
    assert data["shaped"]["min_stability_margin"] >= data["reserve"]


@pytest.mark.parametrize("args, message", [
    (["--mat", "big"], "--mat:"),
    (["--soil", "mud"], "--soil:"),
    (["--reserve", "1.5"], "--reserve:"),
    (["--wind", "-3 m/s"], "--wind:"),
    (["--sail-area", "3 m"], "--sail-area:"),
    (["--sail-area", "-3 m^2"], "--sail-area: must be a positive area"),
    (["--cw", "9"], "--cw: must lie in [0.1, 3]"),
    (["--rigging", "-1"], "--rigging: must be a mass of at least 0 kg"),
    (["--from", "90", "--to", "90"], "--from/--to: --from and --to must differ"),
])
def test_bad_lift_input_is_one_message_and_exit_2(cli, args, message):
    code, out, err = cli("lift", LAB, "--boom-length", "0.9144", "--radius", "0.7", "--load", "0.4",
                         "--engine", "pendulum", *args)
    assert code == 2 and out == ""
    assert err.startswith("error: ") and message in err and "Traceback" not in err


def test_soil_classes_and_mats_parse():
    assert parse_soil("Stiff clay").allowable_pa == 150e3
    assert parse_soil("4000 lbf/ft^2").allowable_pa == pytest.approx(4000 * 47.880259, rel=1e-6)
    mat = parse_mat("4 ft x 6 ft")
    assert (mat.width_m, mat.length_m) == (pytest.approx(1.2192), pytest.approx(1.8288))


# -------------------------------------------------------------------------------- the PDFs


def test_cab_card_says_the_limits(lab_lift):
    u = UnitSystem("si")
    pdf = render_card(lab_lift, u, __import__("datetime").date(2026, 12, 13))
    assert pdf == render_card(lab_lift, u, __import__("datetime").date(2026, 12, 13))  # byte for byte
    reader = PdfReader(io.BytesIO(pdf))
    assert len(reader.pages) == 1
    text = reader.pages[0].extract_text()
    off, on = lab_lift.unshaped, lab_lift.shaped
    assert f"{on.joystick_percent} %" in text and f"{off.joystick_percent} %" in text
    assert "Shaper ON" in text and "Shaper OFF" in text
    assert f"Do not slew unshaped above {off.joystick_percent} %" in text
    assert "Stop lifting in gusts above 9.0 m/s (32 km/h) at the boom tip" in text
    band = lab_lift.rope_band_m
    assert f"{math.ceil(band[0] * 1000 - 1e-9) / 1000:.3f} - {math.floor(band[1] * 1000 + 1e-9) / 1000:.3f} m" in text
    lines = card_lines(lab_lift, u)
    assert lines["slew"][0][1] == f"{on.joystick_percent} %"


def test_a_refused_lift_card_says_so(lab: Crane):
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, 0.6, engine=Engine.PENDULUM))
    assert not lift.permitted
    text = PdfReader(io.BytesIO(render_card(lift, UnitSystem("si"), __import__("datetime").date(2026, 1, 1)))) \
        .pages[0].extract_text()
    assert "LIFT NOT PERMITTED" in text and "Shaper ON" not in text


def test_lift_plan_has_results_and_sign_off(lab_lift):
    pdf = render_plan(lab_lift, UnitSystem("imperial"), __import__("datetime").date(2026, 12, 13))
    text = "".join(page.extract_text() for page in PdfReader(io.BytesIO(pdf)).pages)
    for needle in ("LIFT PERMITTED", "4. Ground", "5. Wind", "6. Dynamic slew advice", "8. Sign-off", "Lift planner",
                   "Lift supervisor", "Crane operator", "lbf/ft^2"):
        assert needle in text
    given = re.search(r"load as given\s*0\.45 kg = 0\.450 kg = 0\.992 lb", text)  # as given, understood in kg
    assert given, text
    # the inputs appendix is the regenerating command's, in SI with the units named (as --json)
    shown = text[:text.index("B. The inputs of this plan")]
    assert " kg" not in shown.replace(given[0], "") and " kPa" not in shown


@pytest.mark.skipif(shutil.which("pdftoppm") is None, reason="pdftoppm (poppler-utils) is not installed")
def test_cab_card_renders(lab_lift, tmp_path):
    """The card rasterises, and its big type is there: a fair share of the page is ink."""
    from PIL import Image

    path = tmp_path / "card.pdf"
    path.write_bytes(render_card(lab_lift, UnitSystem("si"), __import__("datetime").date(2026, 12, 13)))
    subprocess.run(["pdftoppm", "-r", "40", "-png", str(path), str(tmp_path / "card")], check=True)
    image = np.asarray(Image.open(tmp_path / "card-1.png").convert("L"))
    ink = (image < 128).mean()
    assert 0.03 < ink < 0.5


def test_chart_wind_speed_is_a_checked_spec_field(cli, lab_data, write_spec):
    lab_data["limits"]["chart_wind_speed"] = "-3 m/s"
    code, _, err = cli("validate", write_spec(lab_data))
    assert code == 2 and "limits.chart_wind_speed" in err
    lab_data["limits"]["chart_wind_speed"] = "20 mph"
    assert load_spec(write_spec(lab_data)).limits.chart_wind_speed == pytest.approx(8.9408)


def test_a_wind_force_above_the_loads_weight_is_refused(lab: Crane):
    from crane_advisor.core.errors import InputError

    with pytest.raises(InputError, match="wind"):
        simulate(lab, SlewCase(0.9144, 0.7, 0.4, 10.0, wind_force_n=5.0), Engine.PENDULUM)


def test_a_rigged_payloads_shaper_is_set_on_the_first_mode(lab_data, write_spec):
    """With the payload rigged below a hook block the lift's shaper is designed on the double
    pendulum's mode 1 for this load, and its rope band is the rope (tip to hook) whose mode 1
    is at the band's ends."""
    from crane_advisor.crane_spec.loading import parse_spec
    from crane_advisor.dynamics.swing import double_pendulum_frequencies

    lab_data["hoist"].update(rope_length=0.35, rigging_length=0.2, hook_mass=0.3)
    crane = Crane.from_spec(parse_spec(lab_data))
    lift = check_lift(crane, LiftRequest(0.9144, 0.5, 0.2, engine=Engine.PENDULUM))
    omega_1, _ = double_pendulum_frequencies(0.35, 0.2, 0.3, 0.2, crane.gravity)
    assert lift.shaper.omega_n == pytest.approx(omega_1, rel=1e-12)
    low, high = lift.rope_band_m
    assert low < 0.35 < high
    for rope, end in ((low, lift.band.high), (high, lift.band.low)):
        assert double_pendulum_frequencies(rope, 0.2, 0.3, 0.2, crane.gravity)[0] == pytest.approx(end, rel=1e-9)
