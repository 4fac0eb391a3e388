"""The rest-of-slew bound (crane_advisor/rest_bound.py) and the early stop it allows.

Independent truths: the crane at rest (the floor must come to the static margin's ratio,
1, as the swing goes to nothing), an explicit force-and-moment balance of the crane under
every rope pull the energy allows (the floor must lie below all of them), and PyBullet
itself, each slew simulated to its end (benchmarks/early_stop.py: same verdicts, and the
early results bounds of the whole run's)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from crane_advisor import Crane, load_spec
from crane_advisor.dynamics import rest_bound
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.model import simulated_steps, slew_model
from crane_advisor.dynamics.outcome import TARGET_TOL_DEG
from crane_advisor.dynamics.reference import build_command
from crane_advisor.dynamics.rest_bound import ALLOWANCE, HOLD_RATE_VARIATION, EarlyStop, RestBound, Swing
from crane_advisor.statics.chart import chart_cell

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from early_stop import compare, random_cranes, shipped  # noqa: E402

from .conftest import ENGINES  # noqa: E402


@pytest.fixture(scope="module")
def at60():
    crane = Crane.from_spec(load_spec(ROOT / "crane_specs" / "at-60t.yaml"))
    case = SlewCase(41.0, 24.0, chart_cell(crane, 41.0, 24.0).rated_load_kg, 6.6)
    return crane, case, slew_model(crane, case)


def test_swing_limit_is_the_energy_level_with_the_hold_allowance(at60):
    """m g l (1 - cos theta_max) = (sqrt(E) + sqrt(m/2) R (|omega| + hold))^2, exactly."""
    _, case, model = at60
    bound = RestBound.of(model, case)
    m, g, rope, radius = model.load, model.crane.gravity, model.rope_length, model.pose.tip_r
    for theta, rate in ((0.0, 0.0), (math.radians(5.0), 0.0), (math.radians(20.0), 1e-3)):
        energy = m * g * rope * (1 - math.cos(theta))
        root = math.sqrt(energy) + math.sqrt(m / 2) * radius * (rate + HOLD_RATE_VARIATION)
        expected = math.acos(1 - root**2 / (m * g * rope))
        assert bound.swing_limit(energy, rate) == pytest.approx(expected, rel=1e-12)
    assert bound.swing_limit(2.0 * m * g * rope, 0.0) is None  # could pass 90 deg: no bound


def test_floor_at_rest_is_the_static_margin(at60, monkeypatch):
    """With no swing and no hold allowance the floor is the static stability margin, 1, less
    the allowance (to 1e-3: the slew-angle grid's +-0.5 deg)."""
    _, case, model = at60
    bound = RestBound.of(model, case)
    monkeypatch.setattr(rest_bound, "HOLD_RATE_VARIATION", 0.0)
    alpha = math.radians(180.0)
    floor = bound.floor(alpha, Swing(0.0, (0.0, 0.0), (0.0, 0.0)), 0.0, 20.0)
    assert floor + ALLOWANCE == pytest.approx(1.0, abs=1e-3)
    assert floor + ALLOWANCE <= 1.0 + 1e-12


def _balance_margin(model, alpha: float, rope_vector: np.ndarray, tension: float) -> float:
    """Stability margin of the crane at slew angle ``alpha`` with the rope along
    ``rope_vector`` (tip to load) pulling with ``tension`` N: the centre of pressure from
    the vertical force and moment balance of the crane's point masses and the rope's force
    at the tip, written out without the bound's code."""
    crane, pose = model.crane, model.pose
    masses, positions = crane.fixed_masses(pose, alpha)
    g = crane.gravity
    tip = np.array([pose.tip_r * math.cos(alpha), pose.tip_r * math.sin(alpha), pose.tip_z])
    pull = tension * rope_vector / np.linalg.norm(rope_vector)
    forces = [(p, np.array([0.0, 0.0, -mass * g])) for mass, p in zip(masses, positions)] + [(tip, pull)]
    fz = -sum(f[2] for _, f in forces)  # the ground pushes up this much
    moment = sum(np.cross(p, f) for p, f in forces)  # about the origin on the ground
    # ground reaction at the CoP (x, y, 0): its moment (y fz, -x fz, .) cancels the rest
    cop = np.array([moment[1] / fz, -moment[0] / fz])
    return float(crane.polygon.margin(cop) / model.static_margin(alpha))


def _free_swing(model, offset, velocity, seconds):
    """The nonlinear spherical pendulum below a fixed tip, integrated independently
    (Cartesian, the rope as a constraint: r'' = g - lambda r, lambda = (|v|^2 - g r_z) / l^2):
    rope vectors (n, 3) m and tensions (n,) N at 4,000 instants over ``seconds``."""
    from scipy.integrate import solve_ivp

    g, rope, m = model.crane.gravity, model.rope_length, model.load
    x, y = offset
    r0 = np.array([x, y, -math.sqrt(rope**2 - x * x - y * y)])
    v0 = np.array([velocity[0], velocity[1], 0.0])
    v0[2] = -(r0[:2] @ v0[:2]) / r0[2]  # tangent to the sphere

    def rates(_, state):
        r, v = state[:3], state[3:]
        lam = (v @ v - g * r[2]) / rope**2
        return np.concatenate([v, [0.0, 0.0, -g] - lam * r])

    times = np.linspace(0.0, seconds, 4000)
    sol = solve_ivp(rates, (0.0, seconds), np.concatenate([r0, v0]), t_eval=times, rtol=1e-10, atol=1e-12)
    r, v = sol.y[:3].T, sol.y[3:].T
    tension = m * (np.einsum("ij,ij->i", v, v) - g * r[:, 2]) / rope
    return r, tension


@pytest.mark.parametrize("amplitude, across, turning", [(3.0, 0.0, 0.0), (12.0, 0.0, 0.0), (10.0, 0.2, 0.0),
                                                        (5.0, 1.0, 0.0), (12.0, 0.1, 0.4), (5.0, 0.5, 2.5)])
def test_floor_lies_below_the_free_swing_integrated_apart(at60, amplitude, across, turning):
    """Free swings below the AT-60's tip at rest (41 m boom, 24 m, rated load), planar,
    elliptical and conical, in several directions relative to the boom: the nonlinear
    spherical pendulum integrated with scipy over three periods, its tension and rope
    direction put through the explicit balance at each instant, is never below the floor
    before the allowance, and the floor is not vacuous (within 0.5 of the true minimum)."""
    _, case, model = at60
    bound = RestBound.of(model, case)
    g, rope, m = model.crane.gravity, model.rope_length, model.load
    alpha = math.radians(160.0)
    radial = np.array([math.cos(alpha + turning), math.sin(alpha + turning)])
    side = np.array([-radial[1], radial[0]])
    a = rope * math.sin(math.radians(amplitude))
    offset = a * radial  # at the turning point of the swing, moving across it
    velocity = across * a * model.omega_n * side
    seconds = 3 * 2 * math.pi / model.omega_n
    r, tension = _free_swing(model, offset, velocity, seconds)
    rest = 0.5 * m * float(velocity @ velocity) + m * g * (rope - math.sqrt(rope**2 - a * a))
    swing = Swing(rest, tuple(offset), tuple(velocity))
    floor = bound.floor(alpha, swing, 0.0, seconds) + ALLOWANCE
    assert floor > -math.inf
    truth = min(_balance_margin(model, alpha, r[i], tension[i]) for i in range(0, len(r), 4))
    assert floor <= truth + 1e-9, (floor, truth)
    assert truth - floor < 0.5


def test_reach_covers_the_precessing_ellipse(at60):
    """An elliptical swing of 15 x 7 deg below the tip at rest, integrated apart over ten
    periods: the nonlinear pendulum's ellipse turns (Airy), so across its minor axis the
    load reaches farther than the small-swing ellipse says (checked: the linear reach alone
    falls short), and the bound's reach, with twice Airy's turn, covers it in every
    direction."""
    _, case, model = at60
    bound = RestBound.of(model, case)
    rope = model.rope_length
    a, b = rope * math.sin(math.radians(15.0)), rope * math.sin(math.radians(7.0))
    offset, velocity = (a, 0.0), (0.0, b * model.omega_n)
    seconds = 10 * 2 * math.pi / model.omega_n
    r, _ = _free_swing(model, offset, velocity, seconds)
    angles = np.linspace(0.0, math.pi, 13)
    normals = np.column_stack([np.cos(angles), np.sin(angles)])
    truth = (r[:, :2] @ normals.T).max(axis=0)
    swing = Swing(0.0, offset, velocity)  # the energy does not enter the reach
    assert (bound.reach(swing, 0.0, normals, seconds) >= truth).all()
    across = normals[6:7]  # the minor axis
    linear = bound.reach(swing, 0.0, across, 0.0)[0]  # no time left: no turn
    assert linear < truth[6]


def test_the_drive_that_cannot_hold_the_boom_gives_no_floor(at60):
    """A 15 deg swing across the boom: the rope's pull along the slew direction at the tip,
    9 t x g x sin(15 deg) x 24 m = 548 kN m, could turn the boom against the drive's
    250 kN m: no bound. Along the boom the same swing pulls no torque: a floor."""
    _, case, model = at60
    bound = RestBound.of(model, case)
    m, g, rope = model.load, model.crane.gravity, model.rope_length
    alpha, a = math.radians(150.0), rope * math.sin(math.radians(15.0))
    energy = m * g * rope * (1 - math.cos(math.radians(15.0)))
    across = Swing(energy, (-a * math.sin(alpha), a * math.cos(alpha)), (0.0, 0.0))
    assert bound.floor(alpha, across, 0.0, 20.0) == -math.inf
    along = Swing(energy, (a * math.cos(alpha), a * math.sin(alpha)), (0.0, 0.0))
    assert bound.floor(alpha, along, 0.0, 20.0) > 0


def test_an_early_stop_waits_for_the_command_the_target_and_the_stopped_boom(at60):
    """The rule around the floor: no stop while the command runs, short of the target (by
    more than TARGET_TOL_DEG), with the boom still turning, or with the carrier off its
    pads; then one, for a load at rest below the tip."""
    crane, plain, model = at60
    case = plain.with_(early_stop=True)
    command = build_command(case, model)
    early = EarlyStop(model, case, command, 0.15, simulated_steps(command, model))
    weight = model.total_mass * crane.gravity

    def reaction(alpha):  # the crane at rest: its weight at the static CoG
        x, y = model.static_cog(np.asarray(alpha))
        return weight, weight * float(x), weight * float(y)

    def rest():
        return Swing(0.0, (0.0, 0.0), (0.0, 0.0))

    n, end = len(command.rate), math.radians(180.0)
    short = end - math.radians(TARGET_TOL_DEG + 0.5)
    assert not early.decided(n, short, 0.0, reaction(short), rest)
    assert not early.decided(n - 1, end, 0.0, reaction(end), rest)
    assert not early.decided(n, end, math.radians(0.5), reaction(end), rest)
    assert not early.decided(n, end, 0.0, (0.0, 0.0, 0.0), rest)  # no ground contact
    assert early.decided(n, end, 0.0, reaction(end), rest)
    assert RestBound.of(model, plain) is not None and EarlyStop(model, plain, command, 0.15, 1).bound is None


def test_the_bound_does_not_apply_with_rigging_hoisting_or_wind(at60):
    crane, case, model = at60
    assert RestBound.of(model, case.with_(wind_force_n=100.0)) is None
    hoisted = case.with_(hoist_rate_m_s=0.1)
    assert RestBound.of(slew_model(crane, hoisted), hoisted) is None
    rigged, fine = crane.with_hoist(rigging_length=2.0), case.with_(time_step_s=0.005)
    assert RestBound.of(slew_model(rigged, fine), fine) is None


def test_early_stops_keep_every_verdict_and_bound_every_result():
    """PyBullet, each slew to its end and stopped early (the lab crane at four radii, the
    AT-60 41 m boom at two, 25-200 % of the drive max, both commands; 6 random cranes):
    the same verdicts (tipped, reached target, refined, unresolved) everywhere; the early
    minimum margin never above the whole run's, its swings never below; the floor before
    the allowance never more than the allowance above the true minimum after the stop
    (measured on 20 random cranes too: see ALLOWANCE); and at least half the slews decided
    early, saving at least a quarter of the simulated time."""
    cranes = [shipped("lab-crane.yaml", 0.9144, (0.5, 0.6, 0.7, 0.8)), shipped("at-60t.yaml", 41.0, (24.0, 36.0))]
    out = compare(cranes + random_cranes(range(6)))
    assert out["slews"] >= 80
    assert out["differ"] == []
    assert out["not_bounds"] == []
    assert max(out["shortfall"]) <= ALLOWANCE
    assert out["decided"] >= 0.5 * out["slews"]
    assert out["early_s"] <= 0.75 * out["full_s"]


def test_an_envelope_with_early_stops_equals_one_without():
    """The lab crane's 0.9144 m boom, every chart radius (scan step 20 %, resolution 5 %, to
    2 x the drive max): the rows with early stops are those of every slew simulated to
    its end, float for float; the scans are the same, plus at most the speed found of
    each simulated again to its end."""
    from crane_advisor.envelope import EnvelopeSettings, compute_envelope

    spec = load_spec(ROOT / "crane_specs" / "lab-crane.yaml")
    common = dict(boom_lengths_m=(0.9144,), scan_step=0.2, resolution=0.05)
    early = compute_envelope(spec, EnvelopeSettings(**common), jobs=2, cache_dir=None)
    whole = compute_envelope(spec, EnvelopeSettings(early_stop=False, **common), jobs=2, cache_dir=None)
    assert [r.model_dump() for r in early.rows] == [r.model_dump() for r in whole.rows]
    assert sum(r.unshaped is not None for r in early.rows) >= 5
    # each scan's speed found was simulated again to its end: one more simulation per scan at most
    scans = 2 * sum(r.unshaped is not None for r in early.rows)
    assert whole.simulations <= early.simulations <= whole.simulations + scans
    assert whole.ended_early == 0 < early.ended_early < early.simulations


@pytest.mark.parametrize("engine", [e for e in ENGINES if e.values[0].value == "mujoco"])
def test_mujoco_stops_early_with_the_same_verdicts(engine):
    """MuJoCo, the other whole-crane engine, on the lab crane at two radii and the AT-60
    41 m boom at one (25-200 % of the drive max, both commands): the same verdicts, early
    results bounds of the whole run's, and some slews decided early."""
    cranes = [shipped("lab-crane.yaml", 0.9144, (0.6, 0.8)), shipped("at-60t.yaml", 41.0, (24.0,))]
    out = compare(cranes, "mujoco")
    assert out["slews"] == 30
    assert out["differ"] == []
    assert out["not_bounds"] == []
    assert max(out["shortfall"]) <= ALLOWANCE
    assert out["decided"] >= 0.5 * out["slews"]


def test_the_envelope_command_says_how_many_slews_ended_early(cli, write_spec):
    """`envelope` says how many scanned slews ended early; `--no-early-stop` runs them all
    to their end and prints the same rows (the lab crane at three radii)."""
    import json
    import re

    from .conftest import LAB, spec_data

    data = spec_data(LAB)
    data["chart"]["radii"] = [0.4, 0.6, 0.7]
    args = ["envelope", str(write_spec(data)), "--boom-length", "0.9144", "--no-cache",
            "--scan-step", "0.2", "--resolution", "0.1", "--json"]
    code, out, err = cli(*args)
    whole_code, whole_out, whole_err = cli(*args, "--no-early-stop")
    assert code == whole_code == 0, err + whole_err
    ended = re.search(r"(\d+) scanned slews ended once their verdict was decided", " ".join(err.split()))
    assert ended and int(ended.group(1)) > 0
    assert "ended once" not in whole_err
    early, whole = json.loads(out), json.loads(whole_out)
    assert early["rows"] == whole["rows"]
    assert early["settings"]["early_stop"] is True and whole["settings"]["early_stop"] is False


def test_a_scan_whose_early_stops_were_wrong_is_run_again_to_the_end():
    """The envelope's safety net, with made-up records: early-stopped slews all say safe, but
    simulated to their end every slew above 0.5 x the drive max tips. The slew at the speed
    the early scan found is run to its end, is not safe, and the scan is run again with
    every slew to its end: it reports what those say (0.5 x max), and the task is reported."""
    from crane_advisor.dynamics.commands import CommandKind
    from crane_advisor.dynamics.outcome import Outcome
    from crane_advisor.envelope.cache import SimRecord
    from crane_advisor.envelope.settings import EnvelopeRow, EnvelopeSettings
    from crane_advisor.envelope.work import Counter, Task, run_scan

    max_speed = 10.0

    def simulate(case):
        tipped = not case.early_stop and case.speed_deg_s > 0.5 * max_speed + 1e-9
        return SimRecord(outcome=Outcome.TIPPED if tipped else Outcome.OK, tipped=tipped, reached_target=not tipped,
                         min_stability_margin=-1.0 if tipped else 0.8, peak_swing_deg=1.0, peak_side_load_n=0.0,
                         completion_time_s=None if tipped else 9.0, residual_swing_deg=0.5,
                         refined=False, unresolved=False, decided_at_s=5.0 if case.early_stop else None)

    settings = EnvelopeSettings(scan_step=0.1, resolution=0.05)
    task = Task(0, 0, EnvelopeRow(boom_length_m=0.9144, radius_m=0.6, load_kg=0.4, rated_load_kg=0.4),
                CommandKind.SHAPED)
    out = run_scan(task, settings, max_speed, simulate)
    assert out["bound_failed"] is True
    assert out["scan"].max_safe_speed_deg_s == pytest.approx(0.5 * max_speed)
    assert out["scan"].min_stability_margin == 0.8 and out["scan"].completion_time_s == 9.0  # a whole run's
    warnings = []
    Counter(1, 1, None, warnings.append).task_done(task, out, settings)
    assert len(warnings) == 1 and "run again with every slew to its end" in warnings[0]


def test_the_allowance_is_five_hundredths_of_the_static_margin(at60, monkeypatch):
    """The floor an engine stops on is the bound less 0.05: ten times the bound's worst
    overshoot measured on PyBullet (0.0060, ``benchmarks/early_stop.py``). At rest, with no
    hold allowance, the bound is the static margin, 1, so the floor is 0.95."""
    _, case, model = at60
    monkeypatch.setattr(rest_bound, "HOLD_RATE_VARIATION", 0.0)
    floor = RestBound.of(model, case).floor(math.radians(180.0), Swing(0.0, (0.0, 0.0), (0.0, 0.0)), 0.0, 20.0)
    assert floor == pytest.approx(0.95, abs=1e-3)


def _stopped(at60, needed):
    """An early stop with ``needed`` on the AT-60's slew, at the step after its command, the
    boom at its target and still; and the crane's reaction with its centre of pressure moved
    from the static CoG towards the nearest tipping line so that the margin is ``k``."""
    crane, plain, model = at60
    case = plain.with_(early_stop=True)
    command = build_command(case, model)
    steps = simulated_steps(command, model)
    early = EarlyStop(model, case, command, needed, steps)
    end, weight = math.radians(180.0), model.total_mass * crane.gravity
    cog = np.asarray(model.static_cog(np.asarray(end)), dtype=float)
    static = float(model.static_margin(np.asarray(end)))
    edge = int(np.argmin(crane.polygon.distances(cog)))

    def reaction(k):
        cop = cog + (1.0 - k) * static * crane.polygon.normals[edge]
        assert float(crane.polygon.margin(cop)) / static == pytest.approx(k, rel=1e-9)
        return weight, weight * float(cop[0]), weight * float(cop[1])

    return early, len(command.rate), end, reaction, steps


def _rest():
    return Swing(0.0, (0.0, 0.0), (0.0, 0.0))


@pytest.mark.parametrize("fraction, decided", [(0.99, False), (1.01, True)])
def test_an_early_stop_needs_the_margin_now_above_the_needed(at60, fraction, decided):
    """The load at rest below the tip (a floor near 0.95), but the carrier's margin at this
    sample 1 % below the needed 0.15: no stop; 1 % above it: a stop."""
    early, n, end, reaction, _ = _stopped(at60, 0.15)
    assert early.decided(n, end, 0.0, reaction(fraction * 0.15), _rest) is decided


@pytest.mark.parametrize("fraction, decided", [(1.01, False), (0.99, True)])
def test_an_early_stop_needs_the_floor_at_or_above_the_needed(at60, fraction, decided):
    """A swing of 6 deg along the boom: its floor computed apart; an early stop needing 1 %
    more than it does not stop, one needing 1 % less does."""
    _, case, model = at60
    rope = model.rope_length
    a = rope * math.sin(math.radians(6.0))
    swing = Swing(model.load * model.crane.gravity * rope * (1 - math.cos(math.radians(6.0))), (-a, 0.0), (0.0, 0.0))
    probe, n, end, reaction, steps = _stopped(at60, 0.15)
    floor = RestBound.of(model, case.with_(early_stop=True)).floor(end, swing, 0.0, (steps - n) * model.dt)
    assert 0.2 < floor < 0.9
    early, n, end, reaction, _ = _stopped(at60, fraction * floor)
    assert early.decided(n, end, 0.0, reaction(1.0), lambda: swing) is decided
    assert early.floor == pytest.approx(floor, rel=1e-12)
