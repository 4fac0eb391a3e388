"""Reduced-order engine: a nonlinear spherical pendulum on the moving boom tip.

The slewing body (superstructure + boom) turns on a torque-limited speed drive that
sees the rope's reaction torque; the load hangs from the boom tip on a massless
rope of fixed length; the carrier stands on the ground until the ground reaction's
centre of pressure would leave the support polygon, then rocks about that tipping
line. Integrated at the PyBullet time step with the same drive law as
PyBullet's VELOCITY_CONTROL motor (target velocity reached each step unless that
needs more than ``tau_max``), so the two engines are comparable case by case.

Physics, per step dt:

* drive: tau = clip(J (w_tgt - w)/dt - tau_rope, -tau_max, tau_max),
  alpha'' = (tau + tau_rope)/J, with J the slewing inertia without the load,
  tau_rope the z-moment of the rope tension at the tip, and w_tgt the reference
  w_ref limited to w +- a dt by the slew controls' ramp a (``slew.acceleration``).
* load (Cartesian, r = p - q the rope vector, |r| = l): p'' = g + f - lambda r/(m l),
  lambda = (m/l)(r . (g + f - q'') + |r'|^2) (rope tension, N), with f = F_w/m e_r the
  wind's acceleration (radially outward along the boom), RK4 with the tip q(t)
  following the step's constant alpha''; the constraint is re-projected after
  each step.
* stability (quasi-static, physics notes on the seed's eq. 1 generalised): the
  ground reaction balances gravity and d'Alembert forces of carrier, slewing body
  and the rope tension at the tip; its centre of pressure gives the margin. When
  it would lie outside a tipping line the crane rotates about that line,
  I_e phi'' = -(net restoring moment), until it lands again or passes the tip-over
  tilt.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..crane import Crane
from ..slewing import (
    TIP_TILT_DEG,
    SlewCase,
    SlewModel,
    SlewResult,
    Trace,
    build_command,
    slew_model,
    summarize,
    swing_components,
)

__all__ = ["PendulumModel", "open_simulator", "simulate_pendulum", "step_drive_and_load"]


class PendulumModel:
    """The reduced-order engine as a :class:`~crane_advisor.engines.Simulator` (it holds
    no resources: ``close`` does nothing)."""

    def run(self, crane: Crane, case: SlewCase, keep_trace: bool = False) -> SlewResult:
        """Simulate one slew with the reduced-order model."""
        return simulate_pendulum(crane, case, keep_trace)

    def close(self) -> None:
        """Nothing to release."""

    def __enter__(self) -> "PendulumModel":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_simulator(gui: bool = False) -> PendulumModel:
    """The engine registry's entry point (``gui`` is refused: this model has no view)."""
    if gui:
        from ..errors import InputError

        raise InputError("--gui: only the pybullet engine has a GUI")
    return PendulumModel()


def simulate_pendulum(crane: Crane, case: SlewCase, keep_trace: bool = False) -> SlewResult:
    """Simulate one slew with the reduced-order model.

    Parameters
    ----------
    crane : Crane
        The crane, built once from its spec.
    case : SlewCase
        The slew.
    keep_trace : bool
        Keep the time histories in the result.

    Returns
    -------
    SlewResult
    """
    model = slew_model(crane, case)
    command = build_command(case, model)
    n_total = len(command.rate) + int(math.ceil(model.settle_time / model.dt))
    rates = np.zeros(n_total)
    rates[: len(command.rate)] = command.rate
    masses, points = _rigid_parts(model)
    pose = model.pose
    # boom rod's product of inertia in the slewing frame (x along the boom, z up)
    product_xz = -pose.mass * pose.length**2 / 12.0 * math.cos(pose.elevation) * math.sin(pose.elevation)
    out = np.empty((n_total, 13))
    n, tip_index = _integrate(
        rates, model.dt, math.radians(case.start_deg), pose.radius, pose.tip_z, model.rope_length,
        model.load, crane.gravity, model.slew_inertia, crane.drive.max_torque_n_m, crane.polygon.normals,
        crane.polygon.offsets, masses, points, crane.tipping_inertia(), product_xz, math.radians(TIP_TILT_DEG),
        case.stop_on_tip, model.wind_force / model.load, model.ramp * model.dt,
        pose.mass * pose.length**2 / 12.0, math.cos(pose.elevation), 0.5 * crane.drive.inertia_kg_m2, out,
    )
    trace = _trace(out[:n], model)
    return summarize(trace, command, model, case, "pendulum", tip_index if tip_index >= 0 else None, keep_trace)


def _rigid_parts(model: SlewModel) -> tuple[np.ndarray, np.ndarray]:
    """Point masses (kg) of carrier (fixed frame x, y, z) and slewing parts (slewing
    frame r, 0, z), m. The rocking inertia adds their parallel-axis terms to the
    carrier's own inertia; the slewing parts' own inertia about horizontal axes is
    neglected."""
    crane, pose = model.crane, model.pose
    s_r, s_z = crane.superstructure_com
    cx, cy, cz = crane.carrier_com
    masses = np.array([crane.carrier_mass, crane.superstructure_mass, pose.mass])
    points = np.array([[cx, cy, cz], [s_r, 0.0, s_z], [pose.com_r, 0.0, pose.com_z]])
    return masses, points


@numba.njit(cache=True)
def _integrate(rates: np.ndarray, dt: float, alpha0: float, radius: float, height: float, rope: float,
               load: float, g: float, inertia: float, tau_max: float, normals: np.ndarray, offsets: np.ndarray,
               masses: np.ndarray, points: np.ndarray, own_inertia: np.ndarray, product_xz: float,
               tip_tilt: float, stop_on_tip: bool, wind: float, ramp_step: float, rod: float,
               cos_elevation: float, disc: float, out: np.ndarray) -> tuple[int, int]:
    n_total = rates.shape[0]
    n_edges = offsets.shape[0]
    alpha = alpha0
    omega = 0.0
    # load at rest below the tip, deflected outward by the wind (atan(f / g))
    lean = math.atan2(wind, g)
    reach = radius + rope * math.sin(lean)
    px = reach * math.cos(alpha)
    py = reach * math.sin(alpha)
    pz = height - rope * math.cos(lean)
    vx = vy = vz = 0.0
    phi = 0.0
    phi_dot = 0.0
    edge = -1
    tip_index = -1
    n = 0
    for k in range(n_total):
        (alpha, omega, px, py, pz, vx, vy, vz, tau, acc, ca, sa, qx, qy, rx, ry, rz, wx, wy,
         wz) = _advance(alpha, omega, px, py, pz, vx, vy, vz, rates[k], dt, radius, height, rope, load, g, inertia,
                        tau_max, wind, ramp_step)

        # ground reaction: gravity and d'Alembert forces of the rigid parts, rope at the tip
        qddx = -radius * omega * omega * ca - radius * acc * sa
        qddy = -radius * omega * omega * sa + radius * acc * ca
        lam = load / rope * (rx * (wind * ca - qddx) + ry * (wind * sa - qddy) + rz * (-g)
                             + wx * wx + wy * wy + wz * wz)
        fz_total = 0.0
        mx = 0.0
        my = 0.0
        lever = 0.0  # sum of vertical load x height: tilting by phi shortens arms by z phi
        for i in range(masses.shape[0]):
            m = masses[i]
            if i == 0:
                x, y, z = points[0, 0], points[0, 1], points[0, 2]
                ax = ay = 0.0
            else:
                r_i, z = points[i, 0], points[i, 2]
                x, y = r_i * ca, r_i * sa
                ax = -r_i * omega * omega * ca - r_i * acc * sa
                ay = -r_i * omega * omega * sa + r_i * acc * ca
            Fx, Fy, Fz = -m * ax, -m * ay, -m * g
            mx += y * Fz - z * Fy
            my += z * Fx - x * Fz
            fz_total += Fz
            lever -= Fz * z
        # rotating tilted boom: -dH/dt = -(I_xz w' e_r + I_xz w^2 e_t) about its CoM
        mx -= product_xz * (acc * ca - omega * omega * sa)
        my -= product_xz * (acc * sa + omega * omega * ca)
        Fx, Fy, Fz = lam * rx / rope, lam * ry / rope, lam * rz / rope
        mx += qy * Fz - height * Fy
        my += height * Fx - qx * Fz
        fz_total += Fz
        # the rope: rocking moves the tip out by height x phi while the load, inertial across its
        # rope on the rocking time scale, stays: the tension's line pivots about the load and
        # crosses the ground height x (height / rope - 1) x phi further in (restoring when the
        # tip is higher than the rope is long)
        lever -= Fz * height * (1.0 - height / rope)
        # reaction R = -F at the CoP (z = 0) balances the x, y moments
        weight = -fz_total
        copx = -my / fz_total
        copy = mx / fz_total
        worst = 1e300
        worst_edge = 0
        for e in range(n_edges):
            d = offsets[e] - normals[e, 0] * copx - normals[e, 1] * copy
            if d < worst:
                worst = d
                worst_edge = e

        # rocking about a tipping line once the CoP would leave the polygon
        if phi <= 0.0 and worst < 0.0:
            edge = worst_edge
        if edge >= 0:
            d_e = offsets[edge] - normals[edge, 0] * copx - normals[edge, 1] * copy
            # own inertias about the tipping line: the carrier's, the boom rod's (m L^2/12 about
            # an axis at angle acos(d.t) to it) and the turntable disc's (I/2, horizontal axis)
            along = cos_elevation * (normals[edge, 0] * sa - normals[edge, 1] * ca)
            i_e = own_inertia[edge] + rod * (1.0 - along * along) + disc
            # the load moves with the tip along its rope (nearly vertical): as the crane rocks the
            # rope tension changes by m h phi'', so the load counts at the tip for the rocking
            h_tip = offsets[edge] - normals[edge, 0] * qx - normals[edge, 1] * qy
            i_e += load * h_tip * h_tip
            for i in range(masses.shape[0]):
                if i == 0:
                    x, y, z = points[0, 0], points[0, 1], points[0, 2]
                else:
                    x, y, z = points[i, 0] * ca, points[i, 0] * sa, points[i, 2]
                h = offsets[edge] - normals[edge, 0] * x - normals[edge, 1] * y
                i_e += masses[i] * (h * h + z * z)
            phi_dot += -(weight * d_e - lever * phi) / i_e * dt
            phi = min(phi + phi_dot * dt, 0.5 * math.pi)  # lying on its side: model ends
            if phi <= 0.0:
                phi = 0.0
                phi_dot = 0.0
                edge = -1
        margin = worst if worst > 0.0 else 0.0
        if phi > 0.0:
            margin = 0.0

        out[n, 0] = (k + 1) * dt
        out[n, 1] = alpha
        out[n, 2] = omega
        out[n, 3] = rx
        out[n, 4] = ry
        out[n, 5] = rz
        out[n, 6] = phi
        out[n, 7] = margin
        out[n, 8] = tau
        out[n, 9] = weight
        out[n, 10] = copx
        out[n, 11] = copy
        out[n, 12] = lam
        n += 1
        if tip_index < 0 and phi > tip_tilt:
            tip_index = n - 1
            if stop_on_tip:
                break
    return n, tip_index


@numba.njit(cache=True, inline="always")
def _advance(alpha: float, omega: float, px: float, py: float, pz: float, vx: float, vy: float, vz: float,
             rate: float, dt: float, radius: float, height: float, rope: float, load: float, g: float,
             inertia: float, tau_max: float, wind: float, ramp_step: float) -> tuple:
    """One step of the drive and the load (module docstring): the drive torque from the
    rope tension at the step start, RK4 of the load with the tip at constant acceleration,
    then the projection back onto the rope. Returns the new slew angle and rate, load
    position and velocity, the torque and acceleration, and the step end's cos/sin of the
    slew angle, tip position, rope vector and the load's velocity relative to the tip."""
    # rope tension at the step start: lambda = (m/l)(r.(g + f - q'') + |r'|^2)
    ca, sa = math.cos(alpha), math.sin(alpha)
    qx, qy = radius * ca, radius * sa
    qdx, qdy = -radius * omega * sa, radius * omega * ca
    rx, ry, rz = px - qx, py - qy, pz - height
    wx, wy, wz = vx - qdx, vy - qdy, vz
    # q'' for zero drive acceleration (centripetal only) gives the tension that sets tau_rope
    qddx, qddy = -radius * omega * omega * ca, -radius * omega * omega * sa
    lam = load / rope * (rx * (wind * ca - qddx) + ry * (wind * sa - qddy) + rz * (-g)
                         + wx * wx + wy * wy + wz * wz)
    fx, fy = lam * rx / rope, lam * ry / rope
    tau_rope = qx * fy - qy * fx
    target = omega + min(max(rate - omega, -ramp_step), ramp_step)  # the controls' ramp
    needed = inertia * (target - omega) / dt - tau_rope
    tau = min(max(needed, -tau_max), tau_max)
    acc = (tau + tau_rope) / inertia

    # RK4 of the load over the step, tip moving with constant acc
    h = 0.5 * dt
    a1 = _load_accel(px, py, pz, vx, vy, vz, 0.0, alpha, omega, acc, radius, height, rope, g, wind)
    x2, y2, z2 = px + h * vx, py + h * vy, pz + h * vz
    u2, v2, w2 = vx + h * a1[0], vy + h * a1[1], vz + h * a1[2]
    a2 = _load_accel(x2, y2, z2, u2, v2, w2, h, alpha, omega, acc, radius, height, rope, g, wind)
    x3, y3, z3 = px + h * u2, py + h * v2, pz + h * w2
    u3, v3, w3 = vx + h * a2[0], vy + h * a2[1], vz + h * a2[2]
    a3 = _load_accel(x3, y3, z3, u3, v3, w3, h, alpha, omega, acc, radius, height, rope, g, wind)
    x4, y4, z4 = px + dt * u3, py + dt * v3, pz + dt * w3
    u4, v4, w4 = vx + dt * a3[0], vy + dt * a3[1], vz + dt * a3[2]
    a4 = _load_accel(x4, y4, z4, u4, v4, w4, dt, alpha, omega, acc, radius, height, rope, g, wind)
    sixth = dt / 6.0
    px += sixth * (vx + 2.0 * u2 + 2.0 * u3 + u4)
    py += sixth * (vy + 2.0 * v2 + 2.0 * v3 + v4)
    pz += sixth * (vz + 2.0 * w2 + 2.0 * w3 + w4)
    vx += sixth * (a1[0] + 2.0 * a2[0] + 2.0 * a3[0] + a4[0])
    vy += sixth * (a1[1] + 2.0 * a2[1] + 2.0 * a3[1] + a4[1])
    vz += sixth * (a1[2] + 2.0 * a2[2] + 2.0 * a3[2] + a4[2])
    alpha = alpha + omega * dt + 0.5 * acc * dt * dt
    omega = omega + acc * dt
    # project back onto the rope constraint
    ca, sa = math.cos(alpha), math.sin(alpha)
    qx, qy = radius * ca, radius * sa
    qdx, qdy = -radius * omega * sa, radius * omega * ca
    rx, ry, rz = px - qx, py - qy, pz - height
    scale = rope / math.sqrt(rx * rx + ry * ry + rz * rz)
    rx, ry, rz = rx * scale, ry * scale, rz * scale
    wx, wy, wz = vx - qdx, vy - qdy, vz
    radial = (wx * rx + wy * ry + wz * rz) / (rope * rope)
    wx, wy, wz = wx - radial * rx, wy - radial * ry, wz - radial * rz
    px, py, pz = qx + rx, qy + ry, height + rz
    vx, vy, vz = qdx + wx, qdy + wy, wz
    return alpha, omega, px, py, pz, vx, vy, vz, tau, acc, ca, sa, qx, qy, rx, ry, rz, wx, wy, wz


@numba.njit(cache=True)
def step_drive_and_load(state: np.ndarray, rate: float, dt: float, radius: float, height: float, rope: float,
                        load: float, g: float, inertia: float, tau_max: float, wind: float,
                        ramp_step: float) -> None:
    """One step of this engine's drive and load, in place, for a closed loop that sets the
    rate reference step by step (the same function :func:`simulate_pendulum` runs).

    Parameters
    ----------
    state : numpy.ndarray
        ``[alpha, omega, px, py, pz, vx, vy, vz]``: slew angle (rad) and rate (rad/s), load
        position (m) and velocity (m/s).
    rate : float
        Slew-rate reference, rad/s.
    dt : float
        Step, s.
    radius, height, rope : float
        Boom-tip radius and height, rope length, m.
    load : float
        kg.
    g : float
        m/s^2.
    inertia : float
        Slewing inertia without the load, kg m^2.
    tau_max : float
        Drive torque limit, N m.
    wind : float
        Wind acceleration of the load, m/s^2, radially outward.
    ramp_step : float
        The controls' ramp x dt, rad/s (``inf``: none).
    """
    out = _advance(state[0], state[1], state[2], state[3], state[4], state[5], state[6], state[7], rate, dt,
                   radius, height, rope, load, g, inertia, tau_max, wind, ramp_step)
    for i in range(8):
        state[i] = out[i]


@numba.njit(cache=True, inline="always")
def _load_accel(px: float, py: float, pz: float, vx: float, vy: float, vz: float, tau: float, alpha: float,
                omega: float, acc: float, radius: float, height: float, rope: float,
                g: float, wind: float) -> tuple[float, float, float]:
    """Load acceleration (m/s^2) on the rope from a tip moving with constant slew acc,
    with the wind's acceleration ``wind`` (m/s^2) radially outward along the boom."""
    a = alpha + omega * tau + 0.5 * acc * tau * tau
    w = omega + acc * tau
    ca, sa = math.cos(a), math.sin(a)
    qx, qy = radius * ca, radius * sa
    qdx, qdy = -radius * w * sa, radius * w * ca
    qddx = -radius * w * w * ca - radius * acc * sa
    qddy = -radius * w * w * sa + radius * acc * ca
    rx, ry, rz = px - qx, py - qy, pz - height
    wx, wy, wz = vx - qdx, vy - qdy, vz
    fx, fy = wind * ca, wind * sa
    # tension per unit mass over rope length: (r.(g + f - q'') + |r'|^2) / l^2
    k = (rx * (fx - qddx) + ry * (fy - qddy) + rz * (-g) + wx * wx + wy * wy + wz * wz) / (rope * rope)
    return (fx - k * rx, fy - k * ry, -g - k * rz)


def _trace(out: np.ndarray, model: SlewModel) -> Trace:
    alpha = out[:, 1]
    tangential, radial, total = swing_components(out[:, 3:6], alpha)
    margin = out[:, 7]
    return Trace(
        time=out[:, 0], slew_angle=alpha, slew_rate=out[:, 2], swing_tangential=tangential, swing_radial=radial,
        swing=total, carrier_tilt=out[:, 6], margin_m=margin, stability_margin=margin / model.static_margin(alpha),
        drive_torque=out[:, 8], vertical_force=out[:, 9], cop=out[:, 10:12],
    )
