"""The reduced-order engine's kernels for a rigged payload (compiled with numba): the hook
block on the rope and the payload on the rigging, a Cartesian double spherical pendulum
whose two rope multipliers come from a 2 x 2 solve at each RK4 stage, both ropes projected
back after each step. The physics is stated in :mod:`crane_advisor.engines.pendulum`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from crane_advisor.engines.pendulum_single import ground_and_rock, moved, record_row, rocking
from crane_advisor.engines.pendulum_springs import spring_rocking


@numba.njit(cache=True)
def integrate_double(rates: np.ndarray, angle_ref: np.ndarray, gain: float, cap: float, dt: float, alpha0: float,
                     radius: float, height: float, rope: float, rigging: float, hook: float, payload: float,
                     gravity: tuple, inertia: float, tau_max: float, edges: np.ndarray, parts: tuple, static: tuple,
                     product_xz: float, tip_tilt: float, stop_on_tip: bool, wind: float, ramp_step: float, rod: float,
                     cos_elevation: float, disc: float, ground: np.ndarray, body: np.ndarray,
                     out: np.ndarray) -> tuple[int, int]:
    """:func:`integrate_single` for a hook block on the rope with the payload on its rigging
    (module docstring): the same drive and position loop, ground reaction and rocking, fed by
    the rope's tension; ``wind`` is the payload's wind acceleration, m/s^2. ``out`` rows are
    :func:`integrate_single`'s, with the rigging vector (hook -> payload, m) in columns 14-16;
    ``gravity`` is ``(g_x, g_y, g_z)`` in the carrier frame, m/s^2; ``ground`` and ``body`` the
    pads' springs and the carrier's state on them, as there."""
    n_total = rates.shape[0]
    gx, gy, gz = gravity
    arm = parts[1][0] * parts[1][1] + parts[2][0] * parts[2][1]  # the slewing parts' moment along the boom, kg m
    arm_z = parts[1][0] * parts[1][1] * parts[1][3] + parts[2][0] * parts[2][1] * parts[2][3]  # kg m^2
    load = hook + payload
    alpha = alpha0
    omega = 0.0
    y = np.zeros(12)  # hook position and velocity, payload position and velocity
    ca, sa = math.cos(alpha), math.sin(alpha)
    if gx == 0.0 and gy == 0.0:
        # at rest in the wind: the rope leans atan(F / ((m_h + m_p) g)), the rigging atan(F / (m_p g))
        upper = math.atan2(wind * payload, load * -gz)
        lower = math.atan2(wind, -gz)
        reach = radius + rope * math.sin(upper)
        y[0], y[1], y[2] = reach * ca, reach * sa, height - rope * math.cos(upper)
        reach += rigging * math.sin(lower)
        y[6], y[7], y[8] = reach * ca, reach * sa, y[2] - rigging * math.cos(lower)
    else:  # at rest along gravity and the wind: the rope along (m_h + m_p) g + F, the rigging along m_p g + F
        dx, dy, dz = load * gx + payload * wind * ca, load * gy + payload * wind * sa, load * gz
        scale = rope / math.sqrt(dx * dx + dy * dy + dz * dz)
        y[0], y[1], y[2] = radius * ca + dx * scale, radius * sa + dy * scale, height + dz * scale
        dx, dy = gx + wind * ca, gy + wind * sa
        scale = rigging / math.sqrt(dx * dx + dy * dy + gz * gz)
        y[6], y[7], y[8] = y[0] + dx * scale, y[1] + dy * scale, y[2] + gz * scale
    elastic = ground.shape[0] > 0
    if elastic:  # plumb below the tip of the carrier at rest on its springs
        for i in (0, 6):
            y[i] += height * body[1]
            y[i + 1] += height * body[2]
    hanging = -load * gravity[2]  # the rope's vertical pull on the tip, N
    phi = 0.0
    phi_dot = 0.0
    phi_ddot = 0.0
    edge = -1
    tip_index = -1
    n = 0
    for k in range(n_total):
        target = min(max(rates[k] + gain * (angle_ref[k] - alpha), -cap), cap)
        if elastic:
            rock, rock_torque = spring_rocking(body, height, ca, sa, gravity[2], arm, radius, hanging)
        else:
            rock, rock_torque = rocking(edges, edge, height, phi, phi_dot, phi_ddot, ca, sa, gravity[2], arm, arm_z)
        alpha, omega, tau, acc = _advance_double(y, alpha, omega, target, dt, radius, height, rope, rigging,
                                                 hook, payload, gravity, arm, inertia, tau_max, wind, ramp_step,
                                                 rock, rock_torque)
        ca, sa = math.cos(alpha), math.sin(alpha)
        qx, qy = radius * ca, radius * sa
        tip = moved(rock, dt)
        # the rope's tension: on springs with the tip's acceleration from the carrier's motion; rocking on
        # rigid ground without it (ground_and_rock counts that share in the rocking's inertia)
        qddx = -radius * omega * omega * ca - radius * acc * sa + (tip[4] if elastic else 0.0)
        qddy = -radius * omega * omega * sa + radius * acc * ca + (tip[5] if elastic else 0.0)
        r1x, r1y, r1z = y[0] - qx - tip[0], y[1] - qy - tip[1], y[2] - height
        mu1, _ = _tensions(y, alpha, omega, qddx, qddy, radius, height, rope, rigging, hook, payload, gravity, wind,
                           tip)
        was = phi_dot
        phi, phi_dot, edge, margin, stability, weight, copx, copy = ground_and_rock(
            omega, acc, ca, sa, qx, qy, mu1 * r1x, mu1 * r1y, mu1 * r1z, height, load, gravity, edges, parts,
            static, product_xz, rod, cos_elevation, disc, dt, phi, phi_dot, edge, ground, body)
        phi_ddot = (phi_dot - was) / dt
        hanging = -mu1 * r1z
        if elastic:  # the slew the carrier's motion added (pendulum_springs.spring_step)
            alpha, omega = alpha + body[34], omega + body[35]
            ca, sa = math.cos(alpha), math.sin(alpha)

        record_row(out, n, (k + 1) * dt, alpha, omega, r1x, r1y, r1z, phi, margin, stability, tau, weight, copx, copy)
        out[n, 13] = mu1 * (r1y * ca - r1x * sa)  # the rope's pull on the tip across the boom
        out[n, 14] = y[6] - y[0]
        out[n, 15] = y[7] - y[1]
        out[n, 16] = y[8] - y[2]
        n += 1
        if tip_index < 0 and phi > tip_tilt:
            tip_index = n - 1
            if stop_on_tip:
                break
    return n, tip_index


@numba.njit(cache=True, inline="always")
def _tensions(y: np.ndarray, alpha: float, omega: float, qddx: float, qddy: float, radius: float, height: float,
              rope: float, rigging: float, hook: float, payload: float, gravity: tuple,
              wind: float, tip: tuple) -> tuple[float, float]:
    """The rope's and the rigging's tension per unit length, N/m (mu_1, mu_2: the force
    on the hook is -mu_1 r_1 + mu_2 r_2, on the payload -mu_2 r_2), for the state ``y``
    with the tip at slew angle ``alpha``, rate ``omega`` and acceleration ``(qddx, qddy)``:
    the 2 x 2 system of the two constraints' accelerations, r_1.r_1'' + |r_1'|^2 = 0 and
    r_2.r_2'' + |r_2'|^2 = 0 (r_1 tip -> hook, r_2 hook -> payload), under ``gravity`` (m/s^2,
    carrier frame; it acts on both and drops out of the rigging's), the tip moved by the
    carrier's rocking by ``tip`` (offset m and velocity m/s, x and y:
    :func:`~crane_advisor.engines.pendulum_single.moved`; its acceleration is in ``(qddx, qddy)``)."""
    gx, gy, gz = gravity
    ca, sa = math.cos(alpha), math.sin(alpha)
    r1x, r1y, r1z = y[0] - radius * ca - tip[0], y[1] - radius * sa - tip[1], y[2] - height
    w1x, w1y, w1z = y[3] + radius * omega * sa - tip[2], y[4] - radius * omega * ca - tip[3], y[5]
    r2x, r2y, r2z = y[6] - y[0], y[7] - y[1], y[8] - y[2]
    w2x, w2y, w2z = y[9] - y[3], y[10] - y[4], y[11] - y[5]
    # mu_1 L^2 / m_h - mu_2 (r_1.r_2) / m_h = r_1.(g - q'') + |r_1'|^2
    # -mu_1 (r_1.r_2) / m_h + mu_2 l^2 (1/m_h + 1/m_p) = r_2.f + |r_2'|^2
    b1 = -r1x * (qddx - gx) - r1y * (qddy - gy) + r1z * gz + w1x * w1x + w1y * w1y + w1z * w1z
    b2 = wind * (r2x * ca + r2y * sa) + w2x * w2x + w2y * w2y + w2z * w2z
    a11 = rope * rope / hook
    a12 = -(r1x * r2x + r1y * r2y + r1z * r2z) / hook
    a22 = rigging * rigging * (1.0 / hook + 1.0 / payload)
    det = a11 * a22 - a12 * a12
    return (a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det


@numba.njit(cache=True, inline="always")
def _double_rates(y: np.ndarray, tau: float, alpha: float, omega: float, acc: float, radius: float, height: float,
                  rope: float, rigging: float, hook: float, payload: float, gravity: tuple,
                  wind: float, rock: tuple) -> np.ndarray:
    """d``y``/dt of hook and payload (``y`` as in :func:`integrate_double`) at ``tau`` s
    into a step whose tip moves with constant slew acceleration ``acc`` and is moved by the
    carrier's rocking ``rock`` (at the step's start, as :func:`~crane_advisor.engines.pendulum_single.rocking`)."""
    a = alpha + omega * tau + 0.5 * acc * tau * tau
    w = omega + acc * tau
    ca, sa = math.cos(a), math.sin(a)
    tip = moved(rock, tau)
    qddx = -radius * w * w * ca - radius * acc * sa + tip[4]
    qddy = -radius * w * w * sa + radius * acc * ca + tip[5]
    mu1, mu2 = _tensions(y, a, w, qddx, qddy, radius, height, rope, rigging, hook, payload, gravity, wind, tip)
    gx, gy, gz = gravity
    r1x, r1y, r1z = y[0] - radius * ca - tip[0], y[1] - radius * sa - tip[1], y[2] - height
    r2x, r2y, r2z = y[6] - y[0], y[7] - y[1], y[8] - y[2]
    d = np.empty(12)
    d[0:3] = y[3:6]
    d[3] = (-mu1 * r1x + mu2 * r2x) / hook + gx
    d[4] = (-mu1 * r1y + mu2 * r2y) / hook + gy
    d[5] = (-mu1 * r1z + mu2 * r2z) / hook + gz
    d[6:9] = y[9:12]
    d[9] = wind * ca + gx - mu2 * r2x / payload
    d[10] = wind * sa + gy - mu2 * r2y / payload
    d[11] = gz - mu2 * r2z / payload
    return d


@numba.njit(cache=True)
def _advance_double(y: np.ndarray, alpha: float, omega: float, rate: float, dt: float, radius: float,
                    height: float, rope: float, rigging: float, hook: float, payload: float, gravity: tuple, arm: float,
                    inertia: float, tau_max: float, wind: float, ramp_step: float, rock: tuple,
                    rock_torque: float) -> tuple[float, float, float, float]:
    """One step of the drive and the double pendulum, ``y`` in place (as :func:`_advance`:
    the drive torque from the rope's tension at the step start and the load's share of the
    inertia the drive meets, RK4 with the tip at
    constant acceleration, then the rope and the rigging projected back onto their
    lengths, the rope first); out of level gravity's torque on the slewing parts (moment
    ``arm`` kg m along the boom) about the tilted slew axis adds to the rope's, and the
    carrier's rocking ``rock`` moves the tip and adds ``rock_torque`` N m (:func:`_advance`'s).
    Returns the new slew angle and rate, the torque and the acceleration."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    qx, qy = radius * ca + rock[0], radius * sa + rock[1]
    # the rope's tension for zero drive acceleration (centripetal only) sets tau_rope
    mu1, _ = _tensions(y, alpha, omega, -radius * omega * omega * ca + rock[4], -radius * omega * omega * sa + rock[5],
                       radius, height, rope, rigging, hook, payload, gravity, wind, rock)
    tau_rope = (qx * mu1 * (y[1] - qy) - qy * mu1 * (y[0] - qx) + arm * (ca * gravity[1] - sa * gravity[0])
                + rock_torque)
    target = omega + min(max(rate - omega, -ramp_step), ramp_step)  # the controls' ramp
    # the tension is linear in the tip's acceleration: at a unit drive acceleration (R e_t more)
    # the rope's torque changes by -(the load's share of the inertia the drive meets)
    unit, _ = _tensions(y, alpha, omega, -radius * omega * omega * ca - radius * sa + rock[4],
                        -radius * omega * omega * sa + radius * ca + rock[5], radius, height, rope, rigging, hook,
                        payload, gravity, wind, rock)
    felt = inertia - (unit - mu1) * (qx * (y[1] - qy) - qy * (y[0] - qx))
    needed = felt * (target - omega) / dt - tau_rope
    tau = min(max(needed, -tau_max), tau_max)
    acc = (tau + tau_rope) / felt

    h = 0.5 * dt
    k1 = _double_rates(y, 0.0, alpha, omega, acc, radius, height, rope, rigging, hook, payload, gravity, wind, rock)
    k2 = _double_rates(y + h * k1, h, alpha, omega, acc, radius, height, rope, rigging, hook, payload, gravity, wind,
                       rock)
    k3 = _double_rates(y + h * k2, h, alpha, omega, acc, radius, height, rope, rigging, hook, payload, gravity, wind,
                       rock)
    k4 = _double_rates(y + dt * k3, dt, alpha, omega, acc, radius, height, rope, rigging, hook, payload, gravity, wind,
                       rock)
    y += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    alpha = alpha + omega * dt + 0.5 * acc * dt * dt
    omega = omega + acc * dt
    # project back: the hook onto its rope about the tip, then the payload onto its rigging
    ca, sa = math.cos(alpha), math.sin(alpha)
    tip = moved(rock, dt)
    hook_x, hook_v = _project(y[0:3], y[3:6], np.array([radius * ca + tip[0], radius * sa + tip[1], height]),
                              np.array([-radius * omega * sa + tip[2], radius * omega * ca + tip[3], 0.0]), rope)
    y[6:9], y[9:12] = _project(y[6:9], y[9:12], hook_x, hook_v, rigging)
    y[0:3], y[3:6] = hook_x, hook_v
    return alpha, omega, tau, acc


@numba.njit(cache=True, inline="always")
def _project(p: np.ndarray, v: np.ndarray, anchor: np.ndarray, anchor_v: np.ndarray,
             length: float) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity of a point mass at ``p``, ``v`` moved onto the sphere of radius
    ``length`` about ``anchor`` (moving at ``anchor_v``): the link vector rescaled, its
    stretching rate removed."""
    r = p - anchor
    r = r * (length / math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]))
    w = v - anchor_v
    w = w - (w[0] * r[0] + w[1] * r[1] + w[2] * r[2]) / (length * length) * r
    return anchor + r, anchor_v + w

