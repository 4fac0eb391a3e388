"""Every decision of the lift check, pinned on both sides of its boundary.

A lift the tool permits is lifted, so each comparison that can refuse a lift is tested 1 %
above and 1 % below its threshold, and each refusal code is produced by a lift built to
cause it: the gross load (load, rigging and hook block) against the rating, a load that
tips the crane at rest inside the slew sector, the pads' pressure against the soil, the
clearance over the ground, a reserve no slew can keep, and a hook block heavier than the
rating (the chart's ``no_capacity``). The advice criterion (``keeps_reserve``, the
envelope's ``is_safe``) and the recommended speed's re-check at the drive max are tested on
made-up slews whose verdicts are known. Every expected number is computed here apart from
the code under test: the tipping load from the stability module's moment balance, the pad
reactions from ``sector_pad_loads`` (tested against a force balance in ``test_lift.py``).
Each decision also has a row in ``tests/mutants.py``.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from crane_advisor import Crane, load_spec
from crane_advisor.core.errors import InputError
from crane_advisor.crane_spec.loading import parse_spec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.outcome import Outcome, classify
from crane_advisor.dynamics.side_load import SideLoadLimit
from crane_advisor.engines import Engine, simulate
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.envelope.cache import SimRecord
from crane_advisor.envelope.scan import round_speed
from crane_advisor.envelope.settings import ENGINE_ALLOWANCE, MAX_RESERVE, MIN_RESERVE
from crane_advisor.envelope.work import is_safe
from crane_advisor.lift.check import RATING_TOL_KG, check_lift
from crane_advisor.lift.request import LiftRequest, Reason
from crane_advisor.lift.speeds import SlewCounter, joystick_percent, keeps_reserve, speed_limits
from crane_advisor.lift.static_checks import sector_angles, sector_pad_loads
from crane_advisor.statics.chart import Unrated, chart_cell
from crane_advisor.statics.ground import Mat, Soil
from crane_advisor.statics.rating import rate
from crane_advisor.statics.stability import tipping_load

from .conftest import FULL, LAB

#: The dynamic check at a coarse scan, where a test decides a static question and only
#: needs the lift to be checked to its end.
COARSE = EnvelopeSettings(scan_step=0.25, resolution=0.25, scan_limit=1.0)
PENDULUM = Engine.PENDULUM


@pytest.fixture(scope="module")
def lab() -> Crane:
    return Crane.from_spec(load_spec(LAB))


@pytest.fixture(scope="module")
def at60() -> Crane:
    return Crane.from_spec(load_spec(FULL))


def codes(lift) -> list[str]:
    return [f.code.value for f in lift.reasons]


def _lift(cli, *args):
    code, out, err = cli("lift", *args, "--engine", "pendulum", "--json")
    return code, (json.loads(out) if out.strip() else None), err


# ------------------------------------------------------------------ the gross load


@pytest.mark.parametrize("fraction, above", [(0.99, False), (1.01, True)])
def test_the_gross_load_is_load_rigging_and_hook_block_against_the_rating(at60, fraction, above):
    """The AT-60 at 23 m x 18 m: the gross load 1 % below its rating is permitted, 1 % above
    it is refused as above the chart, and the gross load counts the rigging (300 kg) and the
    hook block (450 kg) with the load."""
    rated = rate(at60, 23.0, 18.0).rated_kg
    rigging, hook = 300.0, at60.hook_mass
    assert hook == 450.0
    load = fraction * rated - rigging - hook
    lift = check_lift(at60, LiftRequest(23.0, 18.0, load, rigging_kg=rigging, engine=PENDULUM, uncalibrated=True),
                      settings=COARSE)
    assert lift.hanging_kg == pytest.approx(load + rigging + hook, rel=1e-12)
    assert lift.gross_load_kg == pytest.approx(fraction * rated, rel=1e-12)
    assert lift.utilisation == pytest.approx(fraction, rel=1e-12)
    if above:
        assert codes(lift) == [Reason.ABOVE_CHART.value]
        assert lift.reasons[0].values["rated_kg"] == rated
        assert lift.unshaped is None and lift.shaped is None  # not within the chart: no dynamic check
    else:
        assert lift.permitted, codes(lift)


@pytest.mark.parametrize("over_kg, above", [(0.5 * RATING_TOL_KG, False), (2 * RATING_TOL_KG, True)])
def test_the_rating_is_kept_to_the_gram(at60, over_kg, above):
    """A gross load within the published chart's gram of its rating is at the rating; two
    grams above it is above the chart."""
    assert RATING_TOL_KG == 1e-3
    rated = rate(at60, 23.0, 18.0).rated_kg
    load = rated + over_kg - at60.hook_mass
    lift = check_lift(at60, LiftRequest(23.0, 18.0, load, engine=PENDULUM, uncalibrated=True), settings=COARSE)
    assert (Reason.ABOVE_CHART.value in codes(lift)) is above


# ------------------------------------------------------------------ tipping at rest


def _first_tipping_angle(crane, boom, radius, gross, start, end):
    """The first sampled slew angle of the sector at which ``gross`` is above the tipping
    load of the moment balance (None: it tips nowhere)."""
    pose = crane.pose(boom, radius)
    for angle in sector_angles(start, end):
        if gross > float(tipping_load(crane, pose, math.radians(angle))[0]):
            return float(angle)
    return None


@pytest.mark.parametrize("fraction", [0.99, 1.01])
def test_a_load_that_tips_the_crane_at_rest_in_the_sector_is_refused(lab, fraction):
    """The lab crane at 0.7 m is least stable over the rear (180 deg): 1 % above its tipping
    load there the crane tips at rest near the sector's end, and the lift is refused for it,
    the dynamic check not run; 1 % below it stands (refused only as above the chart)."""
    pose = lab.pose(0.9144, 0.7)
    rear = float(tipping_load(lab, pose, math.pi)[0])
    assert rear < float(tipping_load(lab, pose, math.radians(170.0))[0])  # the rear is the least stable
    gross = fraction * rear
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, gross, engine=PENDULUM))
    expected = _first_tipping_angle(lab, 0.9144, 0.7, gross, 90.0, 180.0)
    assert Reason.ABOVE_CHART.value in codes(lift)
    assert lift.unshaped is None and lift.shaped is None
    if fraction < 1:
        assert expected is None and Reason.TIPS_AT_REST.value not in codes(lift) and len(lift.pads) == 4
    else:
        assert expected is not None and 170.0 < expected <= 180.0
        tips = next(f for f in lift.reasons if f.code is Reason.TIPS_AT_REST)
        assert tips.values["slew_angle_deg"] == expected and tips.values["gross_kg"] == pytest.approx(gross)
        assert lift.pads == []


def test_the_tipping_angle_named_is_the_first_the_slew_reaches(cli):
    """600 g at 0.7 m tips the lab crane from about 166 deg to 194 deg: a sector that stops
    short of it is not refused for tipping, one that enters it is, at the first angle it
    reaches, from either side."""
    common = (LAB, "--boom-length", "0.9144", "--radius", "0.7", "--load", "600 g")
    code, short, _ = _lift(cli, *common, "--from", "90", "--to", "150")
    assert code == 3 and [r["code"] for r in short["reasons"]] == ["above_chart"]
    lab = Crane.from_spec(load_spec(LAB))
    for start, end in ((90.0, 180.0), (180.0, 90.0), (270.0, 135.0)):
        code, data, _ = _lift(cli, *common, "--from", f"{start:g}", "--to", f"{end:g}")
        assert code == 3
        tips = [r for r in data["reasons"] if r["code"] == "tips_at_rest"]
        assert len(tips) == 1 and tips[0]["slew_angle_deg"] == _first_tipping_angle(lab, 0.9144, 0.7, 0.6, start, end)
    assert _first_tipping_angle(lab, 0.9144, 0.7, 0.6, 90.0, 180.0) < 180.0
    assert _first_tipping_angle(lab, 0.9144, 0.7, 0.6, 270.0, 135.0) > 180.0


def test_a_tipping_band_narrower_than_the_sectors_degree_steps_of_ten_is_found(lab):
    """Just above the tipping load at 178.5 deg the lab crane tips at rest between about
    178.5 and 181.5 deg: a sector from 95 to 185 deg, sampled every degree, finds it."""
    gross = 1.0001 * float(tipping_load(lab, lab.pose(0.9144, 0.7), math.radians(178.5))[0])
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, gross, start_deg=95.0, end_deg=185.0, engine=PENDULUM))
    tips = [f for f in lift.reasons if f.code is Reason.TIPS_AT_REST]
    assert len(tips) == 1 and 178.5 <= tips[0].values["slew_angle_deg"] <= 180.0
    assert np.abs(np.diff(sector_angles(95.0, 185.0))).max() <= 1.0


# --------------------------------------------------------------------- the ground


def _sector_reactions(crane, booms, radius, gross, start, end):
    """Each boom's (angles, reactions) over the sector."""
    return [sector_pad_loads(crane, boom, radius, gross, start, end) for boom in booms]


def test_each_pad_reports_its_largest_and_smallest_reaction_over_the_sector(lab):
    """The lab crane slewing 450 g from 90 to 180 deg: each pad's largest reaction and the
    angle where it occurs are the sector's (the rear pads peak late in the sector, not at
    its first angle), and its smallest too."""
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, 0.45, engine=PENDULUM), settings=COARSE)
    [(angles, reactions)] = _sector_reactions(lab, (0.9144,), 0.7, 0.45, 90.0, 180.0)
    late = 0
    for i, pad in enumerate(lift.pads):
        k, m = int(np.argmax(reactions[:, i])), int(np.argmin(reactions[:, i]))
        assert pad.reaction_n == reactions[k, i] and pad.slew_angle_deg == angles[k]
        assert pad.min_reaction_n == reactions[m, i] and pad.min_slew_angle_deg == angles[m]
        late += pad.slew_angle_deg > 100.0
        assert pad.reaction_n > reactions[0, i] or k == 0
    assert late >= 2


def test_a_telescopic_boom_loads_the_pads_as_the_worse_of_its_two_listed_booms(lab):
    """A boom extended to 0.85 m is checked on the listed 0.762 m and 0.9144 m: each pad
    carries the larger of the two booms' reactions, and the two differ."""
    lift = check_lift(lab, LiftRequest(0.85, 0.7, 0.45, rope_m=0.45, engine=PENDULUM), settings=COARSE)
    assert lift.booms_m == (0.762, 0.9144)
    per_boom = _sector_reactions(lift.crane, lift.booms_m, 0.7, 0.45, 90.0, 180.0)
    both = np.stack([r for _, r in per_boom])
    assert not np.allclose(both[0].max(axis=0), both[1].max(axis=0), rtol=1e-3)
    for i, pad in enumerate(lift.pads):
        assert pad.reaction_n == both[:, :, i].max()
        assert pad.min_reaction_n == both[:, :, i].min()


@pytest.fixture(scope="module")
def lab_ground(lab):
    """The lab lift's static sector reactions and its governing (dynamic) pad reaction."""
    [(_, reactions)] = _sector_reactions(lab, (0.9144,), 0.7, 0.45, 90.0, 180.0)
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, 0.45, mat=Mat(0.05, 0.05), engine=PENDULUM), settings=COARSE)
    return reactions, lift.ground


def test_the_mats_are_checked_with_the_larger_of_the_static_and_dynamic_reaction(lab_ground):
    """The recommended slews load a pad beyond its static reaction (their start and stop move the
    centre of pressure): 0.9 % on the lab lift at this coarse scan, and that governs, said with
    its speed."""
    reactions, ground = lab_ground
    assert ground.static_n == pytest.approx(float(reactions.max()), rel=1e-12)
    assert ground.dynamic_n > 1.005 * ground.static_n and ground.dynamic_governs
    assert ground.reaction_n == ground.dynamic_n and ground.governed_by.startswith("dynamic at ")
    # with the mat's own weight: 160 kg/m^2 x 0.0025 m^2 = 0.4 kg
    assert ground.pressure_pa == pytest.approx((ground.dynamic_n + 0.4 * 9.81) / 0.05**2, rel=1e-12)  # the spec's g
    for dynamic, governs in ((1.01 * ground.static_n, True), (0.99 * ground.static_n, False)):
        other = replace(ground, dynamic_n=dynamic)
        assert other.dynamic_governs is governs and other.reaction_n == max(dynamic, ground.static_n)
        assert other.governed_by == (ground.governed_by if governs else "static")


@pytest.mark.parametrize("basis, fraction, refused", [("static", 0.99, "pads"), ("between", 1.0, "dynamic"),
                                                      ("dynamic", 0.999, "dynamic"), ("dynamic", 1.01, None)])
def test_the_mats_pressure_is_refused_above_the_soils_allowable(lab, lab_ground, basis, fraction, refused):
    """The soil's allowable 1 % below the worst static pad's pressure refuses the lift for the
    ground, naming that pad; between the static and the recommended slew's dynamic pad
    reaction's pressure (0.9 % apart), or just below the dynamic one, refuses it for that
    reaction, named 'dynamic at ... deg/s'; 1 % above the dynamic one, the ground is not a
    reason. The mat area needed is the governing reaction's."""
    reactions, ground = lab_ground
    mat = Mat(0.05, 0.05)
    static = float(reactions.max())
    mat_n = 0.4 * lab.gravity  # the mat's own weight: 160 kg/m^2 x 0.0025 m^2
    worst = ({"static": static, "between": (static + ground.dynamic_n) / 2, "dynamic": ground.dynamic_n}[basis]
             + mat_n) / 0.05**2
    soil = Soil(fraction * worst)
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, 0.45, mat=mat, soil=soil, engine=PENDULUM), settings=COARSE)
    # A = R / (p - 160 kg/m^2 g): the needed mat's own weight on the ground too
    assert lift.needed_mat_area_m2 == pytest.approx(ground.dynamic_n / (soil.allowable_pa - 160.0 * lab.gravity),
                                                    rel=1e-12)
    worst_pad = int(np.argmax(reactions.max(axis=0))) + 1
    if refused is None:
        assert lift.permitted, codes(lift)
        return
    assert codes(lift) == [Reason.GROUND.value]
    values = lift.reasons[0].values
    assert values["needed_m2"] > 0.05 * 0.05
    if refused == "pads":
        assert worst_pad in values["pads"] and values["pressure_pa"] == pytest.approx(worst, rel=1e-12)
    else:
        assert values["pads"] == [] and values["governed_by"].startswith("dynamic at ")
        assert values["pressure_pa"] == pytest.approx((ground.dynamic_n + mat_n) / 0.05**2, rel=1e-12)


def _clear_rope(crane, boom, radius):
    """The longest rope on which the load hangs 2 % of the rope clear of the ground."""
    return crane.tip_height(boom, radius) / 1.02


@pytest.mark.parametrize("fraction, clear", [(0.99, True), (1.01, False)])
def test_the_load_must_hang_clear_of_the_ground_on_the_lifts_rope_and_at_the_end_of_a_hoist(lab, fraction, clear):
    """The lab crane at 0.7 m: a rope 1 % shorter than the one that leaves the load 2 % of
    its length clear of the ground is rated, 1 % longer is not; the same at the end of a
    hoist."""
    rope = fraction * _clear_rope(lab, 0.9144, 0.7)
    on_rope = check_lift(lab, LiftRequest(0.9144, 0.7, 0.3, rope_m=rope, engine=PENDULUM), settings=COARSE)
    hoisted = check_lift(lab, LiftRequest(0.9144, 0.7, 0.3, hoist_to_m=rope, engine=PENDULUM), settings=COARSE)
    for lift in (on_rope, hoisted):
        assert (Reason.NOT_RATED.value not in codes(lift)) is clear
    if not clear:
        assert "rest on the ground" in on_rope.reasons[0].values["note"]
        assert "end of the hoist" in hoisted.reasons[0].values["note"]
        assert on_rope.rated_kg is None and on_rope.unshaped is None


@pytest.mark.parametrize("ratio, allowed", [(0.099, False), (0.101, True), (9.9, True), (10.1, False)])
def test_a_hoist_is_planned_within_ten_times_the_rope(lab, ratio, allowed):
    request = LiftRequest(0.9144, 0.7, 0.3, hoist_to_m=ratio * lab.rope_length, engine=PENDULUM)
    if allowed:
        check_lift(lab, request, settings=COARSE)
    else:
        with pytest.raises(InputError, match="--hoist-to"):
            check_lift(lab, request, settings=COARSE)


# ---------------------------------------------------------- what a lift may ask


@pytest.mark.parametrize("field, value, ok", [
    ("reserve", MIN_RESERVE, True), ("reserve", 0.99 * MIN_RESERVE, False), ("reserve", MAX_RESERVE, True),
    ("reserve", 1.01 * MAX_RESERVE, False), ("reserve", 0.0, False),
    ("drag_coefficient", 0.1, True), ("drag_coefficient", 0.099, False), ("drag_coefficient", 3.0, True),
    ("drag_coefficient", 3.03, False), ("rigging_kg", 0.0, True), ("rigging_kg", -0.01, False),
    ("load_kg", 0.01, True), ("load_kg", 0.0, False), ("sail_area_m2", 0.01, True), ("sail_area_m2", 0.0, False),
    ("hoist_to_m", 0.01, True), ("hoist_to_m", 0.0, False), ("end_deg", 90.0, False), ("end_deg", 90.01, True),
])
def test_a_lift_request_is_checked_at_each_bound(field, value, ok):
    """Each bound of a request, 1 % (or the least step) inside and outside it: the reserve
    in [0.1, 0.9] of the static margin (at 0 the advice would be the seed's tip-over
    criterion), c_w in [0.1, 3], masses, areas and the hoist positive, a sector not empty."""
    assert (MIN_RESERVE, MAX_RESERVE) == (0.1, 0.9)
    args = {"boom_length_m": 0.9144, "radius_m": 0.7, "load_kg": 0.4, field: value}
    if ok:
        assert getattr(LiftRequest(**args), field) == value
    else:
        with pytest.raises(InputError):
            LiftRequest(**args)


# ------------------------------------------------------------- the advice criterion


@pytest.fixture(scope="module")
def slew(lab):
    """One simulated slew, whose verdicts the tests below set by hand."""
    result = simulate(lab, SlewCase(0.9144, 0.7, 0.45, 10.0), PENDULUM)
    return replace(result, tipped=False, reached_target=True, unresolved=False, lift_off_time_s=None,
                   min_stability_margin=0.8, dragged_s=0.0, not_finished_reason=None, reserve=None)


@pytest.mark.parametrize("margin, keeps", [(0.505, True), (0.5, True), (0.495, False)])
def test_the_advice_keeps_the_reserve_at_or_above_it(slew, margin, keeps):
    assert keeps_reserve(replace(slew, min_stability_margin=margin), 0.5) is keeps


FAILED = [({"lift_off_time_s": 2.0}, Outcome.LIFTED), ({"tipped": True}, Outcome.TIPPED),
          ({"unresolved": True}, Outcome.NOT_FINISHED), ({"not_finished_reason": "diverged"}, Outcome.NOT_FINISHED),
          ({"reached_target": False}, Outcome.TARGET_NOT_REACHED), ({"dragged_s": 1.0}, Outcome.DRIVE_OVERPOWERED)]


@pytest.mark.parametrize("change, outcome", FAILED, ids=[o.value + "-" + next(iter(c)) for c, o in FAILED])
def test_the_advice_refuses_every_failed_outcome(slew, change, outcome):
    """Each with a margin well above the reserve: a side lifted, a tip, no verdict, the
    target missed or the drive overpowered each fails the criterion."""
    assert slew.outcome is Outcome.OK and keeps_reserve(slew, 0.25)
    failed = replace(slew, **change)
    assert failed.outcome is outcome and not keeps_reserve(failed, 0.25)


def _facts(**change):
    facts = dict(finished=True, tipped=False, lifted=False, overpowered=False, reached=True, min_margin=0.5,
                 reserve=0.25)
    return {**facts, **change}


@pytest.mark.parametrize("change, outcome", [
    ({}, Outcome.OK), ({"min_margin": 1.01 * 0.25}, Outcome.OK), ({"min_margin": 0.25}, Outcome.OK),
    ({"min_margin": 0.99 * 0.25}, Outcome.RESERVE_LOST), ({"min_margin": -1.0, "reserve": None}, Outcome.OK),
    ({"reached": False}, Outcome.TARGET_NOT_REACHED), ({"overpowered": True, "reached": False},
                                                       Outcome.DRIVE_OVERPOWERED),
    ({"lifted": True, "overpowered": True}, Outcome.LIFTED), ({"tipped": True, "lifted": True}, Outcome.TIPPED),
    ({"finished": False, "tipped": True}, Outcome.NOT_FINISHED),
])
def test_the_outcome_of_a_slew_is_the_first_that_applies(change, outcome):
    """No verdict before a tip, a tip before a lifted side, a lifted side before the drive,
    the drive before the target, the target before the reserve; the reserve kept at or
    above it (1 % below: lost), and never lost when none is asked for."""
    assert classify(**_facts(**change)) is outcome


def _record(outcome: Outcome) -> SimRecord:
    return SimRecord(outcome=outcome, tipped=outcome is Outcome.TIPPED, reached_target=outcome is Outcome.OK,
                     min_stability_margin=0.8, peak_swing_deg=1.0, peak_side_load_n=0.0, completion_time_s=9.0,
                     residual_swing_deg=0.5, refined=False, unresolved=False)


@pytest.mark.parametrize("outcome", list(Outcome))
def test_the_envelopes_verdict_refuses_every_failed_outcome(outcome):
    """With a reserve (the advice's criterion: the case asked for it, so the outcome says
    whether it was kept) only ``ok`` is safe; without one, the seed's criterion, ``ok`` or
    a lifted side."""
    assert is_safe(_record(outcome), 0.25) is (outcome is Outcome.OK)
    assert is_safe(_record(outcome)) is (outcome in (Outcome.OK, Outcome.LIFTED))


class Scripted:
    """An engine whose slews all keep the reserve (margin ``good``, 0.8) except at the
    speeds for which ``fails(speed)`` (margin 0.1, a pad lifted)."""

    def __init__(self, template, fails, good=0.8):
        self.template, self.fails, self.good, self.speeds = template, fails, good, []

    def run(self, crane, case, keep_trace=False):
        self.speeds.append(case.speed_deg_s)
        bad = self.fails(case.speed_deg_s)
        return replace(self.template, min_stability_margin=0.1 if bad else self.good,
                       lift_off_time_s=1.0 if bad else None, time_step_s=case.time_step_s or self.template.time_step_s)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def _limits(lab, slew, fails, settings):
    engine = Scripted(slew, fails)
    case = SlewCase(0.9144, 0.7, 0.45, lab.drive.max_speed_deg_s)
    no_limit = SideLoadLimit(math.inf, False)  # the side load is tested in tests/test_side_load.py
    return speed_limits(lab, case, engine, 0.25, settings, SlewCounter(None, 1000), no_limit), engine


def test_the_recommended_speed_is_re_checked_at_the_drive_max(lab, slew):
    """Scanned in steps of 0.3 x the drive max, every scanned speed keeps the reserve, but
    the drive max itself (between scanned speeds) does not: the recommended speed is the
    highest scanned speed below it, 0.9 x, not the drive max."""
    drive = lab.drive.max_speed_deg_s

    def resonance(speed):
        return abs(speed - drive) < 0.01 * drive

    settings = EnvelopeSettings(scan_step=0.3, resolution=0.1)
    limits, engine = _limits(lab, slew, resonance, settings)
    assert limits.max_safe_deg_s >= drive and limits.limited  # the scan alone says the drive max is safe
    assert any(resonance(s) for s in engine.speeds)  # the drive max was simulated
    assert limits.recommended_deg_s == round_speed(0.9 * drive)
    assert limits.joystick_percent == 90
    assert keeps_reserve(limits.at_recommended, 0.25)
    everywhere, _ = _limits(lab, slew, lambda speed: False, settings)
    assert everywhere.recommended_deg_s == drive and everywhere.joystick_percent == 100


def test_below_the_drive_max_the_recommended_speed_is_the_max_safe(lab, slew):
    drive = lab.drive.max_speed_deg_s
    limits, _ = _limits(lab, slew, lambda speed: speed >= 0.5 * drive, EnvelopeSettings(scan_step=0.1,
                                                                                         resolution=0.05))
    assert limits.recommended_deg_s == limits.max_safe_deg_s == round_speed(0.45 * drive)
    assert limits.lift_off_deg_s == round_speed(0.5 * drive) and not limits.limited


@pytest.mark.parametrize("fraction, percent", [(1.0, 100), (0.999, 99), (0.99, 99), (0.5, 50), (0.4999, 49)])
def test_the_joystick_percentage_is_rounded_down(fraction, percent):
    assert joystick_percent(fraction * 30.1, 30.1) == percent


def test_the_wind_is_permitted_for_the_hanging_load_not_the_charts_deductions(lab_data):
    """The chart's deductions (here 100 g of a stowed part) count against the rating, but
    the wind's permissible speed is that of what hangs in the wind: load and hook block."""
    lab_data["configurations"] = [{"name": "stowed", "deductions": [{"name": "stowed part", "mass": 0.1}]}]
    crane = Crane.from_spec(parse_spec(lab_data), "stowed")
    lift = check_lift(crane, LiftRequest(0.9144, 0.6, 0.2, wind_m_s=1.0, sail_area_m2=0.01, engine=PENDULUM),
                      settings=COARSE)
    assert lift.hanging_kg == pytest.approx(0.2) and lift.gross_load_kg == pytest.approx(0.3)
    chart = crane.limits.chart_wind_speed
    assert lift.wind.permissible_m_s == pytest.approx(chart * math.sqrt(1.2 * 0.2e-3 / (1.2 * 0.01)), rel=1e-12)


def test_a_lift_whose_slews_cannot_be_simulated_is_refused(lab):
    """A boom extended to 0.85 m is checked on the listed 0.762 m, whose tip at 0.7 m is too
    low for the lab crane's rope: the slews cannot be simulated there, and the lift is
    refused for it (not permitted unchecked)."""
    lift = check_lift(lab, LiftRequest(0.85, 0.7, 0.45, engine=PENDULUM))
    assert lift.booms_m == (0.762, 0.9144) and lift.clearance_note is None
    assert codes(lift) == [Reason.NOT_SIMULATED.value] and not lift.permitted
    assert "would rest on the ground" in lift.reasons[0].values["error"]
    assert lift.unshaped is None and lift.shaped is None


# ------------------------------------------------------------- the refusal codes


@pytest.mark.parametrize("fraction, refused", [(0.99, True), (1.01, False)])
def test_a_reserve_no_slew_can_keep_is_refused(lab, slew, monkeypatch, fraction, refused):
    """An engine whose every slew, at any speed, keeps 1 % less than the 0.5 reserve with its
    allowance for the engines (0.52): no speed is safe, and the lift is refused for it alone
    (``no_safe_speed``), both commands at 0 deg/s; 1 % more: permitted at the drive max."""
    engine = Scripted(slew, lambda speed: False, good=fraction * (0.5 + ENGINE_ALLOWANCE))
    monkeypatch.setattr("crane_advisor.lift.check.open_simulator", lambda *args, **kwargs: engine)
    lift = check_lift(lab, LiftRequest(0.9144, 0.7, 0.45, reserve=0.5, engine=PENDULUM), settings=COARSE)
    assert engine.speeds  # the scripted engine ran the slews
    if refused:
        assert codes(lift) == [Reason.NO_SAFE_SPEED.value] and lift.reasons[0].values == {"reserve": 0.5}
        assert lift.unshaped.recommended_deg_s == 0 and lift.shaped.recommended_deg_s == 0
    else:
        assert lift.permitted, codes(lift)
        drive = lab.drive.max_speed_deg_s
        assert lift.unshaped.recommended_deg_s == drive and lift.shaped.recommended_deg_s == drive


def test_the_slower_listed_boom_governs_a_telescopic_boom(lab):
    """On a 0.45 m rope, 450 g at 0.7 m may slew unshaped at the drive max on the 0.762 m
    boom but not on the 0.9144 m: a boom extended between them gets the slower."""
    def lift(boom):
        return check_lift(lab, LiftRequest(boom, 0.7, 0.45, rope_m=0.45, engine=PENDULUM))

    short, long_, between = lift(0.762), lift(0.9144), lift(0.85)
    assert short.unshaped.recommended_deg_s > long_.unshaped.recommended_deg_s
    assert between.permitted and between.booms_m == (0.762, 0.9144)
    assert between.unshaped.recommended_deg_s == long_.unshaped.recommended_deg_s
    assert between.shaped.recommended_deg_s == min(short.shaped.recommended_deg_s, long_.shaped.recommended_deg_s)


@pytest.mark.parametrize("fraction", [0.99, 1.01])
def test_a_hook_block_heavier_than_the_rating_leaves_no_capacity(lab_data, write_spec, cli, fraction):
    """The lab crane's cell 0.9144 m x 0.7 m rated 0.488 kg (gross): a hook block 1 % lighter
    leaves a net capacity of 1 % of it; 1 % heavier leaves none, and the chart says so
    (``no_capacity``); a lift there is refused."""
    rated = chart_cell(Crane.from_spec(load_spec(LAB)), 0.9144, 0.7).rated_load_kg
    lab_data["hoist"]["hook_mass"] = fraction * rated
    crane = Crane.from_spec(parse_spec(lab_data))
    cell = chart_cell(crane, 0.9144, 0.7)
    code, out, _ = cli("chart", write_spec(lab_data), "--json")
    assert code == 0
    shown = next(c for c in json.loads(out)["cells"] if c["boom_length_m"] == 0.9144 and c["radius_m"] == 0.7)
    if fraction < 1:
        assert cell.rated_load_kg == rated and cell.net_load_kg == pytest.approx(0.01 * rated, rel=1e-9)
        assert shown["reason"] is None
    else:
        assert cell.rated_load_kg is None and cell.reason is Unrated.NO_CAPACITY
        assert cell.note == "no capacity beyond the hook block"
        assert shown["reason"] == "no_capacity" and shown["rated_load_kg"] is None
        lift = check_lift(crane, LiftRequest(0.9144, 0.7, 0.001, engine=PENDULUM))
        assert not lift.permitted and Reason.ABOVE_CHART.value in codes(lift)


def test_the_rigging_deduction_counts_in_no_capacity(lab_data):
    """A hook block of 60 % of the rating and a rigging deduction of 41 % leave nothing."""
    rated = chart_cell(Crane.from_spec(load_spec(LAB)), 0.9144, 0.7).rated_load_kg
    lab_data["hoist"]["hook_mass"] = 0.6 * rated
    lab_data["configurations"] = [{"name": "rigged", "rigging_deduction": 0.41 * rated}]
    cell = chart_cell(Crane.from_spec(parse_spec(lab_data), "rigged"), 0.9144, 0.7)
    assert cell.reason is Unrated.NO_CAPACITY and cell.note == "no capacity beyond the hook block and rigging"
    lab_data["configurations"] = [{"name": "rigged", "rigging_deduction": 0.39 * rated}]
    cell = chart_cell(Crane.from_spec(parse_spec(lab_data), "rigged"), 0.9144, 0.7)
    assert cell.net_load_kg == pytest.approx(0.01 * rated, rel=1e-9)
