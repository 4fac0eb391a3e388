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

import importlib.util
import json
import math

import numpy as np
import pytest

from crane_advisor.crane_spec.loading import load_spec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.model import slew_model
from crane_advisor.engines.pendulum import _rigid_parts, _static_moments, _tipping_lines, pad_springs
from crane_advisor.engines.pendulum_single import ground_and_rock
from crane_advisor.engines.pendulum_springs import BODY_SIZE, carrier_body, mass_matrix, spring_step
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


# -- (0) each engine's pad spring on its own against the damped oscillator ----------------


def _oscillation(t: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """The damped period (s, the mean spacing of the first four maxima of ``y`` about its last
    value) and the damping ratio from the log decrement of the first two, each maximum
    placed by the parabola through its sample and its neighbours (evenly spaced ``t``)."""
    y = y - y[-1]
    times, heights = [], []
    for i in range(1, len(y) - 1):
        if y[i - 1] < y[i] >= y[i + 1] and y[i] > 0:
            curve = y[i - 1] - 2 * y[i] + y[i + 1]
            shift = 0.5 * (y[i - 1] - y[i + 1]) / curve
            times.append(t[i] + shift * (t[1] - t[0]))
            heights.append(y[i] - 0.25 * (y[i - 1] - y[i + 1]) * shift)
    decrement = math.log(heights[0] / heights[1])
    return float(np.diff(times[:4]).mean()), decrement / math.hypot(2 * math.pi, decrement)


def bullet_box(k: float, c: float, dt: float, mass: float, inertia: tuple[float, float, float],
               pads: np.ndarray, sink: float, start: tuple[float, float], steps: int) -> np.ndarray:
    """A rigid box on PyBullet's soft contacts at ``pads`` (its CoM at ground level, so that
    rocking is free of gravity's P-delta), the engine's contact parameters (k, c at ``dt``),
    started at rest sunk by ``sink`` (m) and tilted by ``start`` (about x, y, rad): rows of
    time, sinking (m, down), tilt about x and about y (rad)."""
    import pybullet as pb

    from crane_advisor.engines.springs import bullet_damping

    client = pb.connect(pb.DIRECT)
    try:
        pb.setGravity(0, 0, -9.81, physicsClientId=client)
        pb.setTimeStep(dt, physicsClientId=client)
        pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client),
                           physicsClientId=client)
        radius = 0.01
        shape = pb.createCollisionShapeArray([pb.GEOM_SPHERE] * len(pads), radii=[radius] * len(pads),
                                             collisionFramePositions=[[x, y, radius] for x, y in pads],
                                             physicsClientId=client)
        body = pb.createMultiBody(mass, shape, basePosition=[0, 0, -sink],
                                  baseOrientation=pb.getQuaternionFromEuler([*start, 0.0]), physicsClientId=client)
        pb.changeDynamics(body, -1, localInertiaDiagonal=list(inertia), linearDamping=0, angularDamping=0,
                          restitution=0, contactStiffness=k, contactDamping=bullet_damping(k, c, dt),
                          physicsClientId=client)
        rows = []
        for i in range(steps):
            pb.stepSimulation(physicsClientId=client)
            position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=client)
            roll, pitch, _ = pb.getEulerFromQuaternion(orientation)
            rows.append(((i + 1) * dt, -position[2], roll, pitch))
    finally:
        pb.disconnect(client)
    return np.array(rows)


def test_bullet_contact_is_the_damped_spring() -> None:
    """PyBullet's soft contact as the engine sets it (:func:`bullet_damping`): a 10 kg body on
    one 10 kN/m contact at 0.1 of critical, at the 1/240 s step. Closed form of a mass on a
    damped spring: settlement m g / k (0.5 %: measured 1.0010, PyBullet reports contacts 1e-5 m
    deep), damped period 2 pi sqrt(m/k) / sqrt(1 - zeta^2) (1 %: measured 1.0045) and the log
    decrement's damping ratio 0.1 +- 0.005 (measured 0.0993; given c itself, PyBullet's implicit
    spring damped at 0.164)."""
    m, k, zeta, dt = 10.0, 1e4, 0.1, 1.0 / 240.0
    rows = bullet_box(k, 2 * zeta * math.sqrt(k * m), dt, m, (0.1, 0.1, 0.1), np.array([[0.0, 0.0]]), 0.0,
                      (0.0, 0.0), int(3.0 / dt))
    t, sink = rows[:, 0], rows[:, 1]  # dropped from the surface onto its spring
    assert sink[-int(0.5 / dt):].mean() == pytest.approx(m * 9.81 / k, rel=0.005)
    period, ratio = _oscillation(t, sink)
    assert period == pytest.approx(2 * math.pi * math.sqrt(m / k) / math.sqrt(1 - zeta**2), rel=0.01)
    assert ratio == pytest.approx(zeta, abs=0.005)


BOX_MASS, BOX_INERTIA, BOX_K = 100.0, (5.0, 10.0, 12.0), 1e4
BOX_PADS = np.array([[1.0, 0.5], [1.0, -0.5], [-1.0, 0.5], [-1.0, -0.5]])


def _box_closed_form(axis: int, lever: float = 0.0) -> tuple[float, float]:
    """The box's rocking about x (``axis`` 0) or y (1) on its four pads: damped period (s) of
    ``I phi'' + c sum r^2 phi' + (k sum r^2 - L) phi = 0`` and damping ratio, ``r`` the pads'
    arms (their y about x, their x about y), c at 0.1 of critical for the box's bounce."""
    c = 2 * 0.1 * math.sqrt(BOX_K * BOX_MASS / 4)
    arms = (BOX_PADS[:, 1 - axis] ** 2).sum()
    inertia = BOX_INERTIA[axis]
    stiffness = BOX_K * arms - lever
    ratio = c * arms / (2 * math.sqrt(stiffness * inertia))
    return 2 * math.pi / (math.sqrt(stiffness / inertia) * math.sqrt(1 - ratio**2)), ratio


def test_bullet_box_rocks_as_the_closed_form() -> None:
    """A rigid box (100 kg, I 5 and 10 kg m^2 about x and y) on four PyBullet contacts at
    (+-1, +-0.5) m as the engine sets them (10 kN/m, 100 N s/m), CoM at ground level, at 1 ms:
    its roll and pitch against ``sqrt(k sum r^2 / I)`` and ``c sum r^2 / (2 sqrt(k sum r^2 I))``:
    periods within 1.5 % (measured +0.4 %, +0.9 %), damping ratios within 3 % (measured -0.4 %,
    -0.9 %; the implicit spring's own damping, uncorrected, adds 10 %)."""
    c = 2 * 0.1 * math.sqrt(BOX_K * BOX_MASS / 4)
    dt = 1e-3
    rows = bullet_box(BOX_K, c, dt, BOX_MASS, BOX_INERTIA, BOX_PADS, BOX_MASS * 9.81 / (4 * BOX_K), (0.002, 0.001),
                      int(1.0 / dt))
    for axis in (0, 1):
        period, ratio = _oscillation(rows[:, 0], rows[:, 2 + axis])
        closed_period, closed_ratio = _box_closed_form(axis)
        assert period == pytest.approx(closed_period, rel=0.015)
        assert ratio == pytest.approx(closed_ratio, rel=0.03)


def _box_body(n_sub: int) -> np.ndarray:
    """The reduced-order engine's carrier state for the box alone (no slewing body, no load)."""
    body = np.zeros(BODY_SIZE)
    body[9], body[10], body[36] = n_sub, BOX_MASS, 1.0  # no slewing body: the slew's inertia is immaterial
    body[16:25] = np.diag(BOX_INERTIA).ravel()
    return body


def _box_run(body: np.ndarray, lever: float, dt: float, steps: int) -> np.ndarray:
    """The box's carrier on its springs under its weight at the origin: rows of time, w, s_x, s_y."""
    c = 2 * 0.1 * math.sqrt(BOX_K * BOX_MASS / 4)
    ground = np.column_stack([BOX_PADS, np.full(4, BOX_K), np.full(4, c)])
    rows = []
    for i in range(steps):
        spring_step(body, ground, BOX_MASS * 9.81, 0.0, 0.0, lever, 1.0, 0.0, 0.0, 0.0, 0.0, dt)
        rows.append(((i + 1) * dt, body[0], body[1], body[2]))
    return np.array(rows)


@pytest.mark.parametrize("lever", [0.0, 4000.0])
def test_the_reduced_order_carrier_rocks_as_the_closed_form(lever: float) -> None:
    """The reduced-order engine's carrier on springs (:func:`spring_step`) for the box of
    :func:`test_bullet_box_rocks_as_the_closed_form` at its 1/240 s step in substeps, with and
    without a P-delta lever L (4 kN m/rad: 40 % of the roll stiffness): roll and pitch periods
    within 0.5 % and damping ratios within 2 % of the closed form (``k sum r^2 - L``), and its
    rest settlement m g / (4 k) to 1e-9 m."""
    dt = 1.0 / 240.0
    body = _box_body(8)
    body[0], body[1], body[2] = BOX_MASS * 9.81 / (4 * BOX_K), 0.001, -0.002  # s_y = -theta_x
    rows = _box_run(body, lever, dt, int(2.0 / dt))
    for axis, column, sign in ((0, 3, -1.0), (1, 2, 1.0)):
        period, ratio = _oscillation(rows[:, 0], sign * rows[:, column])
        closed_period, closed_ratio = _box_closed_form(axis, lever)
        assert period == pytest.approx(closed_period, rel=0.005)
        assert ratio == pytest.approx(closed_ratio, rel=0.02)
    assert rows[-1, 1] == pytest.approx(BOX_MASS * 9.81 / (4 * BOX_K), abs=1e-9)


# -- (i) static: the carrier on its springs against the closed form ----------------------


def _settled(pads: np.ndarray, k: float, weight: float, cog: np.ndarray, lever: float) -> np.ndarray:
    """The reduced-order engine's carrier (:func:`spring_step`; 71 t, 1e6 kg m^2 about x and y,
    pads at critical damping for its bounce) started level on ``pads``' springs ``k`` and left 20 s under
    ``weight`` at ``cog`` with the P-delta ``lever``: its pads' sinking, m."""
    mass = weight / 9.81
    body = np.zeros(BODY_SIZE)
    body[9], body[10], body[36] = 4, mass, 1.0
    body[16:25] = np.diag([1e6, 1e6, 2e6]).ravel()
    ground = np.column_stack([pads, np.full(len(pads), k), np.full(len(pads), 2.0 * math.sqrt(k * mass / 4))])
    for _ in range(20 * 240):
        spring_step(body, ground, weight, float(cog[0]), float(cog[1]), lever, 1.0, 0.0, 0.0, 0.0, 0.0, 1 / 240)
    return body[0] + body[1] * pads[:, 0] + body[2] * pads[:, 1]


def test_the_reduced_order_carrier_settles_to_the_closed_form(at60: Crane) -> None:
    """The AT-60 on loose sand at its rated load at 29 m / 14 m, the boom over a side: the
    carrier left to settle on its springs sinks as numpy's solve of the closed form (1e-9 m,
    against settlements of 3-90 mm), its pads carrying the weight at the centre moved out by
    L s / W."""
    k = parse_ground("loose-sand", Mat(1.5, 1.5)).stiffness_n_m
    weight, cog, lever = at_rest(at60, 29.0, 14.0, 5000.0, math.radians(90.0))
    settle, slope = closed_form(at60.pads, k, weight, cog, lever)
    assert (settle > 0).all()
    assert _settled(at60.pads, k, weight, cog, lever) == pytest.approx(settle, abs=1e-9)
    forces = k * settle
    assert forces @ at60.pads == pytest.approx(weight * cog + lever * slope, rel=1e-12)


def test_a_pad_that_would_pull_is_lifted(at60: Crane) -> None:
    """With the centre of gravity near a corner the far pad would pull: the carrier settles on
    the other three as numpy's solve on those three (1e-9 m), the far pad clear of the ground."""
    k = 8e6
    weight, lever = 7e5, 3e6
    cog = np.array([3.0, 2.7])  # inside the polygon, outside its kern
    settle4, _ = closed_form(at60.pads, k, weight, cog, lever)
    far = int(np.argmin(settle4))
    assert settle4[far] < 0
    keep = [i for i in range(4) if i != far]
    settle3, slope3 = closed_form(at60.pads[keep], k, weight, cog, lever)
    assert (settle3 > 0).all()
    sinking = _settled(at60.pads, k, weight, cog, lever)
    assert sinking[keep] == pytest.approx(settle3, abs=1e-9)
    w = settle3[0] - slope3 @ at60.pads[keep][0]
    assert sinking[far] == pytest.approx(w + slope3 @ at60.pads[far], abs=1e-9) and sinking[far] < 0


def test_the_reduced_order_inertia_is_mujocos(at60: Crane) -> None:
    """The AT-60 on soft clay at 41 m / 24 m with 9 t, the boom at 90 deg: the reduced-order
    carrier's mass matrix (heave, roll, pitch) and its coupling to the slew (:data:`BODY_SIZE`)
    against MuJoCo's joint-space
    inertia of the same crane, the rope's freedoms eliminated (its Schur complement: the load
    hanging on its rope counts only where the rope holds it), and the slewing inertia. Within 2 % of the diagonal's
    scale (measured: heave-roll 1.9 %, roll 1.3 %, the load hanging plumb below the tip the
    springs' tilt moved 0.29 m; the others 0.02 % or less)."""
    pytest.importorskip("mujoco")
    from crane_advisor.engines.mujoco import MujocoWorld

    crane = at60.with_ground(parse_ground("soft-clay", Mat(1.5, 1.5)))
    model = slew_model(crane, SlewCase(41.0, 24.0, 9000.0, 6.0))
    alpha = math.radians(90.0)
    with MujocoWorld() as world:
        world.build(model, alpha)
        mj, m, d = world.mj, world.model, world.data
        mj.mj_forward(m, d)
        full = np.zeros((m.nv, m.nv))
        mj.mj_fullM(m, d, full)
    kept, rope = full[:4, :4], full[:4, 4:]  # heave (up), roll, pitch, slew; the rope's ball joint
    mujoco = kept - rope @ np.linalg.solve(full[4:, 4:], rope.T)
    body = carrier_body(model, alpha, pad_springs(model))
    entries = mass_matrix(body, 0.0, 1.0, model.load, 0.0, model.pose.radius)
    ours = np.array([[entries[0], entries[1], entries[2]], [entries[1], entries[3], entries[4]],
                     [entries[2], entries[4], entries[5]]])
    to_ours = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # (w, s_x, s_y) of (z, roll, pitch)
    scale = np.sqrt(np.outer(np.diag(mujoco[:3, :3]), np.diag(mujoco[:3, :3])))
    assert (np.abs(to_ours.T @ ours @ to_ours - mujoco[:3, :3]) / scale).max() < 0.02
    ca, sa = 0.0, 1.0  # the reaction's moment per unit slew acceleration (spring_step's p)
    coupling = np.array([0.0, -(sa * body[31] + ca * body[32]), ca * body[31] - sa * body[32]])
    assert to_ours.T @ coupling == pytest.approx(-mujoco[:3, 3], abs=0.002 * mujoco[3, 3])
    assert body[36] == pytest.approx(mujoco[3, 3], rel=0.001)  # the slewing inertia


def test_the_pendulum_engine_at_rest_is_the_closed_form(at60: Crane) -> None:
    """The engine's own ground reaction at rest (no slew, the load hanging plumb) on soft clay,
    its carrier started at rest on its springs: its centre of pressure is the closed form's
    within 1e-9 m, and the weight it carries (1e-12), standing."""
    crane = at60.with_ground(parse_ground("soft-clay", Mat(1.5, 1.5)))
    case = SlewCase(29.0, 14.0, 5000.0, 1.0)
    model = slew_model(crane, case)
    alpha = math.radians(150.0)
    ca, sa = math.cos(alpha), math.sin(alpha)
    pose, g = model.pose, crane.gravity
    parts = _rigid_parts(model)
    springs = pad_springs(model)
    result = ground_and_rock(
        0.0, 0.0, ca, sa, pose.radius * ca, pose.radius * sa, 0.0, 0.0, -model.load * g, pose.tip_z,
        model.load, (0.0, 0.0, -g), _tipping_lines(crane), parts, _static_moments(parts, model),
        0.0, pose.mass * pose.length**2 / 12.0, math.cos(pose.elevation), 0.5 * crane.drive.inertia_kg_m2,
        model.dt, 0.0, 0.0, -1, springs, carrier_body(model, alpha, springs))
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


@pytest.mark.parametrize("speed, lifts", [(2.5, False), (2.7, True)])
def test_the_three_engines_agree_on_the_soft_clay_lift_off(at60: Crane, speed: float, lifts: bool) -> None:
    """The AT-60 at 41 m / 24 m with 9 t on soft clay (5.4 MN/m pads on 1.5 m mats): the three
    engines lift a side in the same slews, at 2.7 deg/s (the band 2.59-3.0 deg/s where the stop
    meets the load's swing and the carrier's rocking) and not at 2.5, and when they lift, within
    0.1 s of each other (measured 33.75, 33.77 and 33.78 s). At 2.6 deg/s quasi-static springs,
    and MuJoCo with its carrier yawing on soft friction, lifted none (least margins 0.23, 0.74)."""
    from crane_advisor.engines import simulate

    crane = at60.with_ground(parse_ground("soft-clay", Mat(1.5, 1.5)))
    engines = ["pendulum", "pybullet"]
    if importlib.util.find_spec("mujoco") is not None:
        engines.append("mujoco")
    times = [simulate(crane, SlewCase(41.0, 24.0, 9000.0, speed), engine).lift_off_time_s for engine in engines]
    assert [t is not None for t in times] == [lifts] * len(engines), times
    if lifts:
        assert max(times) - min(times) < 0.1, times


def test_stiffer_ground_converges_to_rigid(at60: Crane) -> None:
    """The AT-60 at 41 m / 24 m with its rated 9 t, reduced-order engine: the lift-off speed
    above 8 deg/s rises with the pads' stiffness toward the rigid crane's, and springs 35 times
    the stiffest soil's (1000 MN/m^3 against compact sand's 28.8 on these mats) lift within 1 %
    of where rigid pads do (measured 11.49 against 11.56 deg/s)."""
    speeds = []
    for modulus in ("3 MN/m^3", "10 MN/m^3", "30 MN/m^3", "100 MN/m^3", "1000 MN/m^3"):
        crane = at60.with_ground(parse_ground(modulus, Mat(1.5, 1.5)))
        speeds.append(lift_off_speed(crane, "pendulum", 8.0, 14.0, 0.01))
    rigid = lift_off_speed(at60, "pendulum", 8.0, 14.0, 0.01)
    assert speeds == sorted(speeds) and speeds[0] < 0.85 * rigid
    assert speeds[-1] == pytest.approx(rigid, rel=0.01)


def test_springs_the_step_cannot_follow_are_refused(lab: Crane) -> None:
    """A whole-crane engine refuses springs that bounce faster than its step resolves (omega dt
    above 1), naming --ground and the step it would need; the reduced-order engine (its
    springs in substeps) takes them."""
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

