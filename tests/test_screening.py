"""Screen, then verify (crane_advisor.envelope.screening): against the reference-only scan as
the independent truth. On made-up engines whose margins are known in closed form: the screened
scan's answer is the reference-only one, with fewer reference slews, when the screen is within
its tolerance, and falls back (a screen miss, the same answer) when a verified slew contradicts
it; on the lab crane with PyBullet and the reduced-order engine: the rows of a screened envelope
are those of a reference-only one, exactly."""

from __future__ import annotations

import json

import pytest

from crane_advisor import parse_spec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.envelope import EnvelopeRow, EnvelopeSettings, compute_envelope
from crane_advisor.envelope.cache import SimRecord
from crane_advisor.envelope.screening import verified_speeds
from crane_advisor.envelope.work import Task, is_safe, run_scan

from .conftest import LAB, spec_data

MAX_SPEED = 10.0  # deg/s, the made-up drive's
PLAN = EnvelopeRow(boom_length_m=0.9144, radius_m=0.6, load_kg=0.45, rated_load_kg=0.5)
#: The made-up reference engine's margin falls linearly to 0 at 10.2 deg/s, where it tips.
TIPS_AT = 10.2


def margin(speed: float) -> float:
    """The made-up reference engine's least stability margin at ``speed`` deg/s."""
    return 1.0 - speed / TIPS_AT


def record(m: float, bound: float | None = None) -> SimRecord:
    """A slew with least margin ``m``, tipped at or below 0; ended early when its margin is a
    lower ``bound`` (the verdict stays that of ``m``)."""
    return SimRecord(outcome=Outcome.OK if m > 0 else Outcome.TIPPED, tipped=m <= 0, reached_target=True,
                     min_stability_margin=m if bound is None else bound, peak_swing_deg=m, peak_side_load_n=0.0,
                     completion_time_s=9.0 - m, residual_swing_deg=0.1, refined=False, unresolved=False,
                     decided_at_s=None if bound is None else 2.0)


class Engine:
    """A made-up engine: ``margin(speed) + offset(speed)``; it counts the slews asked of it. At the
    speeds of ``overpowered`` its drive is overpowered whatever the margin."""

    def __init__(self, offset=lambda v: 0.0, bound: float = 0.0, overpowered=()) -> None:
        self.offset, self.bound, self.overpowered, self.asked = offset, bound, set(overpowered), []

    def __call__(self, case: SlewCase) -> SimRecord:
        self.asked.append((case.speed_deg_s, case.early_stop))
        m = margin(case.speed_deg_s) + self.offset(case.speed_deg_s)
        if case.speed_deg_s in self.overpowered:
            return record(m).model_copy(update={"outcome": Outcome.DRIVE_OVERPOWERED})
        if case.early_stop and m > 0 and self.bound:  # ended early: its margin a lower bound, ``bound`` below
            return record(m, bound=m - self.bound)
        return record(m)


def scans(command: CommandKind, screen: Engine, reference_kw: dict | None = None, **settings_kw):
    """The reference-only scan and the screened one of the same made-up cell, and the screened one's engines."""
    settings = EnvelopeSettings(**settings_kw)
    task = Task(0, 0, PLAN, command)
    alone = run_scan(task, settings, MAX_SPEED, Engine(**(reference_kw or {})))
    reference = Engine(**(reference_kw or {}))
    screened = run_scan(task, settings, MAX_SPEED, reference, screen)
    return alone, screened, reference


@pytest.mark.parametrize("command", [CommandKind.UNSHAPED, CommandKind.SHAPED])
def test_a_screen_within_its_tolerance_gives_the_reference_answer_with_fewer_reference_slews(command):
    """The screen 0.01 above the reference everywhere (within the tolerance, 0.1): no miss, the
    same scan (and failure map), and the reference engine ran only the verified speeds (screen
    margin below 0.35), the bracket, the failure map's and the bisection's."""
    alone, screened, reference = scans(command, Engine(lambda v: 0.01))
    assert screened["scan"] == alone["scan"] and screened.get("failure_map") == alone.get("failure_map")
    assert not screened["screen_miss"] and screened["screen_sims"] > 0
    assert alone["scan"].limited_by is Outcome.TIPPED and 10.0 < alone["scan"].max_safe_speed_deg_s < TIPS_AT
    assert screened["sims"] < alone["sims"]
    walked = {v for v, _ in reference.asked if v % 0.5 == 0 and v <= 10.5}  # the scan speeds it ran
    near = {round(k * 0.5, 9) for k in range(1, 22) if margin(k * 0.5) + 0.01 < 0.35}  # above 6.6 deg/s
    mapped = {5.0, 7.5, 10.0} if command is CommandKind.UNSHAPED else set()
    assert walked == near | {9.5, 10.0, 10.5} | mapped  # 9.5 and 10: the two below the screen's first failure
    assert all(v > 6.6 or v in mapped for v, _ in reference.asked)


@pytest.mark.parametrize("screen, why", [
    (Engine(lambda v: 0.15 if 8.0 < v < 9.5 else 0.0), "a verified margin 0.15 off"),
    (Engine(lambda v: -0.2 if v >= 9.0 else 0.0), "the screen tips at 9.5 deg/s, the reference does not"),
    (Engine(lambda v: 0.01, overpowered={9.5}), "the screen's drive is overpowered at 9.5 deg/s, the reference's not"),
])
def test_a_verified_slew_that_contradicts_the_screen_is_a_miss_and_the_reference_alone_scans(screen, why):
    alone, screened, _ = scans(CommandKind.UNSHAPED, screen)
    assert screened["screen_miss"], why
    assert screened["scan"] == alone["scan"] and screened["failure_map"] == alone["failure_map"]


def test_verdicts_that_differ_at_the_threshold_within_the_tolerance_are_no_miss():
    """The screen 0.05 above the reference from 9.9 deg/s: safe at 10.5 deg/s where the reference
    tips (margins +0.021 and -0.029, both within 0.1 of the threshold 0): no miss, and the scan on
    the reference's verdicts there is the reference-only scan."""
    alone, screened, reference = scans(CommandKind.UNSHAPED, Engine(lambda v: 0.05 if v >= 9.9 else 0.0))
    assert not screened["screen_miss"]
    assert (10.5, True) in reference.asked or (10.5, False) in reference.asked  # the verified flip
    assert screened["scan"] == alone["scan"] and screened["failure_map"] == alone["failure_map"]


def test_an_early_stop_bound_below_the_screen_is_judged_on_the_whole_slew():
    """A verified slew that ended early with its margin bound 0.3 below the truth is simulated to
    its end, and that slew (within the tolerance) decides: no miss, the same answer."""
    alone, screened, reference = scans(CommandKind.SHAPED, Engine(lambda v: 0.01), {"bound": 0.3})
    assert not screened["screen_miss"] and screened["scan"] == alone["scan"]
    assert any(not early for _, early in reference.asked[:-1])  # a whole slew before the one at the speed found


def test_the_stated_margin_decides_which_speeds_are_verified():
    """A wider margin verifies more speeds; none is trusted at or above the screen's first failure."""
    screened = {round(k * 0.5, 9): record(margin(k * 0.5)) for k in range(1, 22)}
    walk = sorted(screened)

    def safe(r):
        return is_safe(r)

    narrow = verified_speeds(walk, screened, safe, EnvelopeSettings(screen_margin=0.2, screen_tolerance=0.1), None)
    wide = verified_speeds(walk, screened, safe, EnvelopeSettings(screen_margin=0.6, screen_tolerance=0.1), None)
    assert set(narrow) < set(wide) and max(narrow) == max(wide) == 10.5
    assert min(narrow) == 8.5 and min(wide) == 4.5  # the first with margin below 0.2 (0.167) and 0.6 (0.559)


@pytest.mark.parametrize("field, value, message", [
    ("screen_margin", 1.0, "screen margin: must lie in (0, 1)"),
    ("screen_tolerance", 0.35, "screen tolerance: must lie in (0, screen margin = 0.35)"),
])
def test_the_screen_parameters_are_checked(field, value, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        EnvelopeSettings(**{field: value})


def small_spec():
    data = spec_data(LAB)
    data["chart"]["radii"] = [0.4, 0.7]
    return parse_spec(data)


def test_the_lab_crane_screened_has_the_reference_only_rows():
    """Two cells of the lab crane (boom 0.9144 m: one that tips below the drive max, one above
    it), default settings, PyBullet verifying the reduced-order engine: the rows are those of
    PyBullet alone, float for float, with fewer PyBullet slews; none missed."""
    spec = small_spec()
    screened = compute_envelope(spec, EnvelopeSettings(boom_lengths_m=(0.9144,)), jobs=2)
    alone = compute_envelope(spec, EnvelopeSettings(boom_lengths_m=(0.9144,), screen=False), jobs=2)
    rows = [json.dumps(r.model_dump(mode="json")) for r in screened.rows]
    assert rows == [json.dumps(r.model_dump(mode="json")) for r in alone.rows]
    assert sum(r.simulated for r in screened.rows) == 2
    assert screened.screen_misses == 0 and alone.screen_slews == 0 and screened.screen_slews > 0
    assert alone.reference_slews == alone.simulations + alone.repeated
    assert screened.reference_slews < 0.75 * alone.reference_slews
    data = screened.to_dict()
    assert (data["reference_slews"], data["screen_slews"], data["screen_misses"]) == (
        screened.reference_slews, screened.screen_slews, 0)


def test_the_command_screens_by_default_and_no_screen_gives_the_same_rows(cli, write_spec):
    """``envelope --engine pybullet`` screens (its JSON and stderr say how the slews were split);
    ``--no-screen`` runs PyBullet alone: the same rows and CSV, every slew a PyBullet one (the lab
    crane at three radii: 0.4 m tips below the drive max)."""
    data = spec_data(LAB)
    data["chart"]["radii"] = [0.4, 0.6, 0.7]
    args = ["envelope", write_spec(data), "--boom-length", "0.9144", "--scan-step", "0.25", "--resolution", "0.1",
            "--scan-limit", "1.5", "--speed-fractions", "1", "--no-cache"]
    runs = {}
    for name, extra in (("screened", []), ("alone", ["--no-screen"])):
        code, out, err = cli(*args, "--json", *extra)
        assert code == 0, err
        runs[name] = (json.loads(out), " ".join(err.split()))
    (screened, said), (alone, quiet) = runs["screened"], runs["alone"]
    assert screened["rows"] == alone["rows"]
    assert screened["screen_slews"] > 0 and alone["screen_slews"] == 0 and alone["screen_misses"] == 0
    assert 0 < screened["reference_slews"] < alone["reference_slews"]
    assert screened["settings"]["screen"] is True and alone["settings"]["screen"] is False
    assert (f"screened: {screened['screen_slews']} reduced-order slews, {screened['reference_slews']} pybullet slews"
            in said) and "screened:" not in quiet


def test_a_failure_pocket_in_the_fine_band_sets_the_limit_screened_or_not():
    """Both engines tip at 9.75 deg/s alone (a pocket between the walked 9.5 and 10): the walk
    back over the fine band finds it, the limit is bisected below it (at 0.05 deg/s, the default
    0.5 % of the 10 deg/s drive), the screened scan gives the same answer, and without the fine
    band the pocket is missed and the limit is the linear threshold's."""
    def pocket(v):
        return -0.5 if v == 9.75 else 0.0

    alone, screened, _ = scans(CommandKind.SHAPED, Engine(pocket), {"offset": pocket})
    assert alone["scan"].limited_by is Outcome.TIPPED
    assert 9.70 <= alone["scan"].max_safe_speed_deg_s < 9.75
    assert screened["scan"] == alone["scan"] and not screened["screen_miss"]
    coarse, _, _ = scans(CommandKind.SHAPED, Engine(pocket), {"offset": pocket}, fine_band=0)
    assert 10.1 < coarse["scan"].max_safe_speed_deg_s < TIPS_AT


def test_a_verdict_that_differs_away_from_the_threshold_is_a_miss_even_with_equal_margins():
    """The side load decides here (screen 90 N, reference 110 N against a 100 N limit), the
    margins are equal and 0.5 above the threshold: the flip is not the margins' own, a miss;
    with the side loads on the same side of the limit and margins 0.02 apart, none."""
    from crane_advisor.envelope.screening import contradicts

    def slew(margin, side):
        return record(margin).model_copy(update={"peak_side_load_n": side})

    def within(r):
        return r.peak_side_load_n <= 100.0

    settings = EnvelopeSettings()
    assert contradicts(slew(0.5, 90.0), slew(0.5, 110.0), within, settings, 0.0)
    assert not contradicts(slew(0.5, 90.0), slew(0.52, 95.0), within, settings, 0.0)


def test_a_side_load_flip_at_the_margins_threshold_is_a_miss():
    """With a reserve (threshold 0.27) and a 100 N side-load limit: the screen 0.32 and 94 N, the
    reference 0.31 and 101 N. The margins lie within the tolerance of the threshold, but the side
    load decides the flip: a miss. The same margins with both side loads under the limit and a
    margin verdict that flips: none (the margins' own); the screen 60 N against the reference's
    89 N, both safe: a miss all the same, the screen 29 N below where the verification allowed
    10 N (a trusted speed's 60 N might have been the reference's 89 N + 11 N, over the limit)."""
    from crane_advisor.envelope.screening import contradicts

    def slew(margin, side):
        return record(margin).model_copy(update={"peak_side_load_n": side})

    def safe(r):
        return r.min_stability_margin > 0.27 and r.peak_side_load_n <= 100.0

    settings = EnvelopeSettings(reserve=0.25)
    assert contradicts(slew(0.32, 94.0), slew(0.31, 101.0), safe, settings, 0.27, 100.0)
    assert not contradicts(slew(0.28, 94.0), slew(0.26, 96.0), safe, settings, 0.27, 100.0)
    assert contradicts(slew(0.6, 60.0), slew(0.6, 89.0), safe, settings, 0.27, 100.0)
    assert not contradicts(slew(0.6, 60.0), slew(0.6, 69.0), safe, settings, 0.27, 100.0)
    assert not contradicts(slew(0.6, 60.0), slew(0.6, 89.0), safe, settings, 0.27, None)  # no limit kept
