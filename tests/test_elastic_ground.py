"""Elastic ground under the pads (issue 23.5): the subgrade model, each engine's carrier on its
pad springs against the closed form of a rigid plate on springs, the engines' agreement on the
lift-off speed, the convergence to rigid ground, and the CLI.

The independent truth is the closed form of a rigid carrier on linear pad springs with the
P-delta of its weights, solved here with numpy (not the engines' Cramer's rule): settlement
``delta_i = w + s . r_i``, ``sum k delta_i = W`` and ``sum k delta_i r_i = W c + L s`` with ``c``
the centre of gravity on rigid pads and ``L = sum W_j z_j`` (the load at the boom tip's height,
where it hangs below the tilted tip at rest).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from crane_advisor.crane_spec.loading import load_spec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.model import slew_model
from crane_advisor.engines.pendulum import _rigid_parts, _static_moments, _tipping_lines, pad_springs
from crane_advisor.engines.pendulum_single import edge_shift, ground_and_rock, spring_shift
from crane_advisor.engines.springs import settle_s
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.ground import SOIL_CLASSES, Mat
from crane_advisor.statics.subgrade import SUBGRADE_MODULI, parse_ground, size_corrected

LAB = "crane_specs/lab-crane.yaml"
AT60 = "crane_specs/at-60t.yaml"


@pytest.fixture(scope="module")
def lab() -> Crane:
    return Crane.from_spec(load_spec(LAB))


@pytest.fixture(scope="module")
def at60() -> Crane:
    return Crane.from_spec(load_spec(AT60))


def closed_form(pads: np.ndarray, k: float, weight: float, cog: np.ndarray,
                lever: float) -> tuple[np.ndarray, np.ndarray]:
    """Settlements (m) of equal pad springs k (N/m) under ``weight`` (N) at ``cog`` (m) with the
    P-delta ``lever`` (N m/rad), every pad pushing, and the plane's slope s; by numpy's solve."""
    x, y = pads[:, 0], pads[:, 1]
    n = len(pads)
    matrix = k * np.array([[n, x.sum(), y.sum()],
                           [x.sum(), (x * x).sum() - lever / k, (x * y).sum()],
                           [y.sum(), (x * y).sum(), (y * y).sum() - lever / k]])
    w, sx, sy = np.linalg.solve(matrix, [weight, weight * cog[0], weight * cog[1]])
    return w + sx * x + sy * y, np.array([sx, sy])


def at_rest(crane: Crane, boom: float, radius: float, load: float, alpha: float) -> tuple[float, np.ndarray, float]:
    """Weight (N), rigid-pad centre of gravity (m) and P-delta lever (N m/rad) of ``crane`` at
    rest at slew angle ``alpha`` (rad), the load hanging at the boom tip's height."""
    model = slew_model(crane, SlewCase(boom, radius, load, 1.0))
    masses, positions = crane.fixed_masses(model.pose, alpha)
    g = crane.gravity
    weight = (masses.sum() + load) * g
    lever = g * (float(masses @ positions[:, 2]) + load * model.pose.tip_z)
    return weight, model.static_cog(alpha), lever


# -- the subgrade model -------------------------------------------------------------------


def test_size_correction_is_terzaghis() -> None:
    """Terzaghi's correction by hand: sand k_0.3 ((B + 0.3)/(2B))^2, clay k_0.3 0.3/B; the
    0.3 m plate is its own (factor 1) and a wider mat is softer."""
    assert size_corrected(30e6, 2.0, True) == pytest.approx(30e6 * (2.3 / 4.0) ** 2, rel=1e-15)
    assert size_corrected(30e6, 2.0, False) == pytest.approx(30e6 * 0.15, rel=1e-15)
    for granular in (True, False):
        assert size_corrected(30e6, 0.3, granular) == pytest.approx(30e6, rel=1e-15)
        assert size_corrected(30e6, 1.5, granular) < size_corrected(30e6, 1.0, granular)


def test_every_soil_class_of_lift_has_a_modulus_inside_bowles_range() -> None:
    """The subgrade table names the soil classes lift --soil takes, each plate value inside the
    range Bowles's Table 9-1 gives for it (kN/m^3; gravels take 120 q_a, Bowles's approximation)."""
    assert set(SUBGRADE_MODULI) == set(SOIL_CLASSES)
    ranges = {"loose-sand": (4.8e6, 16e6), "compact-sand": (64e6, 128e6), "soft-clay": (12e6, 24e6),
              "firm-clay": (12e6, 24e6), "stiff-clay": (12e6, 24e6), "hard-clay": (24e6, 48e6)}
    for name, (low, high) in ranges.items():
        assert low <= SUBGRADE_MODULI[name][0] <= high, name
    for name in ("loose-gravel", "medium-gravel", "dense-gravel"):
        assert SUBGRADE_MODULI[name][0] == pytest.approx(120.0 * SOIL_CLASSES[name][0], rel=1e-12), name


def test_a_soil_class_on_a_mat_is_its_size_corrected_spring() -> None:
    ground = parse_ground("stiff-clay", Mat(1.5, 2.0))
    assert ground.modulus_n_m3 == pytest.approx(24e6 * 0.3 / 1.5, rel=1e-15)  # the smaller side
    assert ground.stiffness_n_m == pytest.approx(ground.modulus_n_m3 * 3.0, rel=1e-15)
    assert "Terzaghi" in ground.source and "Bowles" in ground.source
    given = parse_ground("20 MN/m^3", Mat(1.0, 1.0))
    assert given.stiffness_n_m == pytest.approx(20e6, rel=1e-12)


@pytest.mark.parametrize("text, words", [("mud", "neither a modulus"), ("-5 MN/m^3", "0.1 to 10000"),
                                          ("3 kg", "--ground")])
def test_bad_ground_names_the_option(text: str, words: str) -> None:
    from crane_advisor.core.errors import InputError

    with pytest.raises(InputError, match="--ground") as error:
        parse_ground(text, Mat(1.0, 1.0))
    assert words in str(error.value)


def test_the_digest_names_elastic_ground_only(lab: Crane) -> None:
    soft = lab.with_ground(parse_ground("30 MN/m^3", Mat(0.05, 0.05)))
    other = lab.with_ground(parse_ground("31 MN/m^3", Mat(0.05, 0.05)))
    assert soft.digest != lab.digest != other.digest != soft.digest
    assert soft.with_ground(None).digest == lab.digest == lab.spec.digest
    assert soft.with_rope(0.4).ground == soft.ground  # rebuilding keeps the ground


# -- (i) static: the carrier on its springs against the closed form ----------------------


def test_spring_shift_is_the_closed_form_on_four_pads(at60: Crane) -> None:
    """The reduced-order engine's standing solve (Cramer's rule) against numpy's, on the AT-60
    on loose sand at its rated load at 29 m / 14 m, the boom over a side: all pads push, the
    centre of pressure moves out by L s / W (tolerance 1e-12 m: two exact solutions of one
    3 x 3 system, round-off only)."""
    k = parse_ground("loose-sand", Mat(1.5, 1.5)).stiffness_n_m
    weight, cog, lever = at_rest(at60, 29.0, 14.0, 5000.0, math.radians(90.0))
    settle, slope = closed_form(at60.pads, k, weight, cog, lever)
    assert (settle > 0).all()
    springs = np.column_stack([at60.pads, np.full(4, k)])
    standing, sx, sy = spring_shift(springs, weight, float(cog[0]), float(cog[1]), lever)
    assert standing
    assert (sx, sy) == pytest.approx(tuple(lever * slope / weight), abs=1e-12)
    # the springs carry the weight and balance its moment about the shifted centre
    forces = k * settle
    assert forces.sum() == pytest.approx(weight, rel=1e-12)
    assert forces @ at60.pads == pytest.approx(weight * (cog + np.array([sx, sy])), rel=1e-12)


def test_a_pad_that_would_pull_is_lifted(at60: Crane) -> None:
    """With the centre of gravity near a corner the far pad would pull: the solve drops it and
    stands on three, as numpy's solve on those three (the dropped pad's plane above ground)."""
    k = 8e6
    weight, lever = 7e5, 3e6
    cog = np.array([3.0, 2.7])  # inside the polygon, outside its kern
    settle4, _ = closed_form(at60.pads, k, weight, cog, lever)
    far = int(np.argmin(settle4))
    assert settle4[far] < 0
    keep = [i for i in range(4) if i != far]
    settle3, slope3 = closed_form(at60.pads[keep], k, weight, cog, lever)
    assert (settle3 > 0).all()
    w = settle3[0] - slope3 @ at60.pads[keep][0]
    assert w + slope3 @ at60.pads[far] < 0  # the lifted pad is clear of the ground
    standing, sx, sy = spring_shift(np.column_stack([at60.pads, np.full(4, k)]), weight, 3.0, 2.7, lever)
    assert standing
    assert (sx, sy) == pytest.approx(tuple(lever * slope3 / weight), abs=1e-12)


def test_edge_shift_is_the_standing_shift_at_lift_off(at60: Crane) -> None:
    """Continuity at lift-off: the standing shift as the centre of gravity nears the front
    tipping line square on (both rear pads unloading together) tends to the lifted side's,
    L / (2 k d), within 1e-6 relative at 1e-7 m from the point where the rear pads unload."""
    k, weight, lever = 8e6, 7e5, 3e6
    springs = np.column_stack([at60.pads, np.full(4, k)])
    edges = _tipping_lines(at60)
    front = int(np.argmax(edges[:, 0]))  # outward normal +x
    limit = edge_shift(springs, edges, front, lever)
    d = 7.2
    assert limit == pytest.approx(lever / (2 * k * d), rel=1e-12)
    # the rear pads unload when the shifted centre reaches the line: c + limit = offset
    offset = edges[front, 2]
    standing, sx, _ = spring_shift(springs, weight, offset - limit - 1e-7, 0.0, lever)
    assert standing
    assert sx == pytest.approx(limit, rel=1e-6)
    lifted, _, _ = spring_shift(springs, weight, offset - limit + 1e-4, 0.0, lever)
    assert not lifted


def test_the_pendulum_engine_at_rest_is_the_closed_form(at60: Crane) -> None:
    """The engine's own ground reaction at rest (no slew, the load hanging plumb) on soft clay:
    its centre of pressure is the closed form's within 1e-9 m, and the weight it carries."""
    crane = at60.with_ground(parse_ground("soft-clay", Mat(1.5, 1.5)))
    case = SlewCase(29.0, 14.0, 5000.0, 1.0)
    model = slew_model(crane, case)
    alpha = math.radians(150.0)
    ca, sa = math.cos(alpha), math.sin(alpha)
    pose, g = model.pose, crane.gravity
    parts = _rigid_parts(model)
    result = ground_and_rock(
        0.0, 0.0, ca, sa, pose.radius * ca, pose.radius * sa, 0.0, 0.0, -model.load * g, pose.tip_z,
        model.load, (0.0, 0.0, -g), _tipping_lines(crane), parts, _static_moments(parts, model),
        0.0, pose.mass * pose.length**2 / 12.0, math.cos(pose.elevation), 0.5 * crane.drive.inertia_kg_m2,
        model.dt, 0.0, 0.0, -1, pad_springs(crane))
    weight, cog, lever = at_rest(crane, 29.0, 14.0, 5000.0, alpha)
    _, slope = closed_form(crane.pads, crane.ground.stiffness_n_m, weight, cog, lever)
    assert result[5] == pytest.approx(weight, rel=1e-12)
    assert (result[6], result[7]) == pytest.approx(tuple(cog + lever * slope / weight), abs=1e-9)
    assert result[0] == 0.0 and result[2] == -1  # standing, not rocking


def _pad_forces(positions: np.ndarray, forces: np.ndarray, pads: np.ndarray) -> np.ndarray:
    """Contact normal forces (N) summed onto the nearest pad."""
    out = np.zeros(len(pads))
    for p, f in zip(positions, forces):
        out[int(np.argmin(np.linalg.norm(pads - p[:2], axis=1)))] += f
    return out


def bullet_at_rest(crane: Crane, case: SlewCase, alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """PyBullet's pad forces (N) and their penetrations (m) after the settling before a slew."""
    from crane_advisor.engines.bullet import BulletWorld, pb

    with BulletWorld() as world:
        world.start(slew_model(crane, case), alpha)
        contacts = pb.getContactPoints(world.body, world.ground, -1, -1, physicsClientId=world.client)
        positions = np.array([c[6] for c in contacts])
        forces = _pad_forces(positions, np.array([c[9] for c in contacts]), crane.pads)
        depths = _pad_forces(positions, np.array([-c[8] for c in contacts]), crane.pads)
    return forces, depths


def mujoco_at_rest(crane: Crane, case: SlewCase, alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo's pad forces (N) and their penetrations (m) after the settling before a slew."""
    from crane_advisor.engines.mujoco import MujocoWorld

    model = slew_model(crane, case)
    with MujocoWorld() as world:
        world.build(model, alpha)
        for _ in range(int(round(settle_s(model) / model.dt))):
            world.step(0.0, model.max_torque, 0.0)
        mj, m, d = world.mj, world.model, world.data
        force = np.zeros(6)
        normal = []
        for i in range(d.ncon):
            mj.mj_contactForce(m, d, i, force)
            normal.append(float(force[0]))
        positions = np.array(d.contact.pos[: d.ncon])
        forces = _pad_forces(positions, np.array(normal), crane.pads)
        depths = _pad_forces(positions, -np.array(d.contact.dist[: d.ncon]), crane.pads)
    return forces, depths


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_the_whole_crane_engines_at_rest_are_the_closed_form(lab: Crane, engine: str) -> None:
    """The lab crane at rest at 45 deg with 0.5 kg at 0.7 m on 75 kN/m pads (30 MN/m^3 on
    0.05 m mats): the pads' forces differ by k times their penetrations' differences (the
    engine's contact is the spring: 0.2 % of the mean pad force) and the pads' forces are the closed form's, F_i =
    k delta_i (1 % of the mean pad force: the engines' carrier also carries the swinging load's
    and the contacts' settling residue, and their contact points sit a pad radius below the
    carrier's frame, tilting with it)."""
    if engine == "mujoco":
        pytest.importorskip("mujoco")
    crane = lab.with_ground(parse_ground("30 MN/m^3", Mat(0.05, 0.05)))
    case = SlewCase(0.9144, 0.7, 0.5, 10.0)
    alpha = math.radians(45.0)
    weight, cog, lever = at_rest(crane, 0.9144, 0.7, 0.5, alpha)
    k = crane.ground.stiffness_n_m
    settle, _ = closed_form(crane.pads, k, weight, cog, lever)
    assert (settle > 0).all()
    forces, depths = (bullet_at_rest if engine == "pybullet" else mujoco_at_rest)(crane, case, alpha)
    mean = weight / 4
    # PyBullet reports contacts 1e-5 m deeper than they push (0.75 N at 75 kN/m on every pad):
    # the spring is in the differences
    assert np.abs((forces - forces.mean()) - k * (depths - depths.mean())).max() < 0.002 * mean
    assert np.abs(forces - k * settle).max() < 0.01 * mean
    assert forces.sum() == pytest.approx(weight, rel=0.002)


# -- (ii), (iii): thresholds ---------------------------------------------------------------


def lift_off_speed(crane: Crane, engine: str, low: float, high: float, tolerance: float,
                   case: tuple[float, float, float] = (41.0, 24.0, 9000.0)) -> float:
    """The lowest unshaped 90 -> 180 deg speed (deg/s) at which a side lifts, by bisection
    between ``low`` (must not lift) and ``high`` (must lift) to ``tolerance`` deg/s."""
    from crane_advisor.engines import simulate

    def lifts(speed: float) -> bool:
        return simulate(crane, SlewCase(*case, speed), engine).lift_off_time_s is not None

    assert not lifts(low) and lifts(high), (low, high)
    while high - low > tolerance:
        mid = 0.5 * (low + high)
        low, high = (low, mid) if lifts(mid) else (mid, high)
    return 0.5 * (low + high)


def test_stiffer_ground_converges_to_rigid(at60: Crane) -> None:
    """The AT-60 at 41 m / 24 m with its rated 9 t, reduced-order engine: the lift-off speed
    rises with the pads' stiffness toward the rigid crane's, and springs 350 times the stiffest
    soil's (10000 MN/m^3 against compact sand's 28.8 on these mats) lift where rigid pads do
    (within the bisection's 0.01 deg/s)."""
    speeds = []
    for modulus in ("1 MN/m^3", "3 MN/m^3", "10 MN/m^3", "30 MN/m^3", "10000 MN/m^3"):
        crane = at60.with_ground(parse_ground(modulus, Mat(1.5, 1.5)))
        speeds.append(lift_off_speed(crane, "pendulum", 5.0, 14.0, 0.01))
    rigid = lift_off_speed(at60, "pendulum", 5.0, 14.0, 0.01)
    assert speeds == sorted(speeds) and speeds[0] < 0.9 * rigid
    assert speeds[-1] == pytest.approx(rigid, abs=0.01)


def test_springs_the_step_cannot_follow_are_refused(lab: Crane) -> None:
    """A whole-crane engine refuses springs that bounce faster than its step resolves (omega dt
    above 1), naming --ground and the step it would need; the reduced-order engine (quasi-static
    springs) takes them."""
    from crane_advisor.core.errors import InputError
    from crane_advisor.engines import simulate

    crane = lab.with_ground(parse_ground("1000 MN/m^3", Mat(0.05, 0.05)))
    case = SlewCase(0.9144, 0.7, 0.5, 10.0)
    for engine in ("pybullet", "mujoco"):
        if engine == "mujoco":
            pytest.importorskip("mujoco")
        with pytest.raises(InputError, match=r"^--ground: .* too fast for the .* step of 4.167 ms; give --dt"):
            simulate(crane, case, engine)
    assert simulate(crane, case, "pendulum").outcome is not None


# -- the CLI -------------------------------------------------------------------------------


def test_simulate_takes_the_ground_and_says_so(cli) -> None:
    args = ("simulate", AT60, "--radius", "24", "--boom-length", "41", "--speed", "4", "--engine", "pendulum")
    code, out, err = cli(*args, "--ground", "soft-clay", "--mat", "1.5 m x 1.5 m", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["ground"]["pad_stiffness_n_m"] == pytest.approx(2.4e6 * 2.25, rel=1e-12)
    assert data["ground"]["mat_m"] == [1.5, 1.5] and "Terzaghi" in data["ground"]["source"]
    code, rigid, err = cli(*args, "--json")
    assert code == 0, err
    assert "ground" not in json.loads(rigid)
    assert json.loads(rigid)["min_stability_margin"] > data["min_stability_margin"]  # the P-delta's loss
    code, out, err = cli(*args, "--ground", "5 ft", "--mat", "1.5")
    assert code == 2 and err.startswith("error: --ground: ") and "Traceback" not in err
    code, out, err = cli(*args, "--ground", "loose-sand", "--mat", "2 m x 2 m")
    assert code == 0, err
    k_s = size_corrected(SUBGRADE_MODULI["loose-sand"][0], 2.0, True)  # Terzaghi's sand correction
    line = f"ground: loose-sand on 2 m x 2 m mats: k_s {k_s / 1e6:.4g} MN/m^3, {4 * k_s / 1e6:.4g} MN/m per pad"
    assert line in " ".join(out.split())


@pytest.mark.parametrize("extra, message", [
    (("--ground", "soft-clay"), "error: --ground: elastic ground needs the mat under each pad (--mat W x L)"),
    (("--mat", "1.5"), "error: --mat: the mat under each pad of elastic ground; give the ground with --ground"),
    (("--ground", "peat", "--mat", "1.5"), "error: --ground: 'peat' is neither a modulus of subgrade reaction"),
    (("--ground", "soft-clay", "--mat", "40 m"), "error: --mat: each side must lie in 0.05 m to 20 m, got 40 m"),
])
def test_simulate_refuses_bad_ground_with_one_message(cli, extra: tuple[str, ...], message: str) -> None:
    code, out, err = cli("simulate", AT60, "--radius", "24", "--engine", "pendulum", *extra)
    assert code == 2 and err.startswith(message) and err.count("\n") == 1, err


def test_elastic_ground_out_of_level_is_refused(cli):
    """The springs' rest pose and a tilted gravity are not combined: one message, exit 2."""
    code, out, err = cli("simulate", LAB, "--radius", "0.7", "--speed", "10", "--engine", "pendulum", "--ground",
                         "soft-clay", "--mat", "0.05 m x 0.05 m", "--slope", "1")
    assert (code, out) == (2, "")
    assert err.startswith("error: --ground: elastic ground out of level is not modelled") and "Traceback" not in err
