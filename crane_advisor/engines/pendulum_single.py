"""The reduced-order engine's kernels for one pendulum (compiled with numba): the RK4 step of
the slewing body and the load on its rope (fixed or hoisted), the ground reaction and the
carrier's rocking about a tipping line, and the record row. The physics is stated in
:mod:`crane_advisor.engines.pendulum`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from crane_advisor.engines.pendulum_springs import spring_rocking, spring_step, spring_tilt

__all__ = ["step_drive_and_load"]


@numba.njit(cache=True)
def integrate_single(rates: np.ndarray, angle_ref: np.ndarray, gain: float, cap: float, dt: float, alpha0: float,
                     radius: float, height: float, rope: float, load: float, gravity: tuple, inertia: float,
                     tau_max: float, edges: np.ndarray, parts: tuple, static: tuple, product_xz: float,
                     tip_tilt: float, stop_on_tip: bool, wind: float, ramp_step: float, rod: float,
                     cos_elevation: float, disc: float, hoist: float, ground: np.ndarray, body: np.ndarray,
                     out: np.ndarray) -> tuple[int, int]:
    """The one-pendulum run (module docstring), the rope ``rope + hoist t`` m long at ``t`` s
    from the slew's start, the drive's position loop (:mod:`crane_advisor.dynamics.drive_loop`:
    the reference angle ``angle_ref`` at each step's start, gain 1/s, cap rad/s) ahead of its
    ramp and torque limit; ``out`` rows: time, slew angle and rate, rope vector, tilt, margin (m)
    and stability margin, torque, ground reaction, its centre of pressure, the rope's side
    force on the tip (N). ``gravity`` is ``(g_x, g_y, g_z)`` in the carrier frame, m/s^2
    (tilted out of level); ``ground`` rows are the pads' springs (x, y m, k N/m, c N s/m; none:
    rigid ground) and ``body`` the carrier's state on them
    (:func:`~crane_advisor.engines.pendulum_springs.carrier_body`, moved in place)."""
    n_total = rates.shape[0]
    gx, gy, gz = gravity
    arm = parts[1][0] * parts[1][1] + parts[2][0] * parts[2][1]  # the slewing parts' moment along the boom, kg m
    arm_z = parts[1][0] * parts[1][1] * parts[1][3] + parts[2][0] * parts[2][1] * parts[2][3]  # kg m^2
    alpha = alpha0
    omega = 0.0
    ca, sa = math.cos(alpha), math.sin(alpha)
    if gx == 0.0 and gy == 0.0:
        # load at rest below the tip, deflected outward by the wind (atan(f / g))
        lean = math.atan2(wind, -gz)
        reach = radius + rope * math.sin(lean)
        px = reach * ca
        py = reach * sa
        pz = height - rope * math.cos(lean)
    else:  # at rest along gravity and the wind
        dx, dy = wind * ca + gx, wind * sa + gy
        scale = rope / math.sqrt(dx * dx + dy * dy + gz * gz)
        px, py, pz = radius * ca + dx * scale, radius * sa + dy * scale, height + gz * scale
    elastic = ground.shape[0] > 0
    if elastic:  # plumb below the tip of the carrier at rest on its springs
        px, py = px + height * body[1], py + height * body[2]
    vx = vy = vz = 0.0
    hanging = -load * gz  # the rope's vertical pull on the tip, N
    phi = 0.0
    phi_dot = 0.0
    phi_ddot = 0.0
    edge = -1
    tip_index = -1
    n = 0
    for k in range(n_total):
        if elastic:
            rock, rock_torque = spring_rocking(body, height, ca, sa, gz, arm, radius, hanging)
        else:
            rock, rock_torque = rocking(edges, edge, height, phi, phi_dot, phi_ddot, ca, sa, gz, arm, arm_z)
        (alpha, omega, px, py, pz, vx, vy, vz, tau, acc, ca, sa, qx, qy, rx, ry, rz, wx, wy,
         wz) = _advance(alpha, ca, sa, omega, px, py, pz, vx, vy, vz,
                        min(max(rates[k] + gain * (angle_ref[k] - alpha), -cap), cap), dt, radius, height, rope,
                        load, gx, gy, gz, arm, inertia, tau_max, wind, ramp_step, k * dt, hoist, rock, rock_torque)
        length = rope + hoist * ((k + 1) * dt)

        # ground reaction: gravity and d'Alembert forces of the rigid parts, rope at the tip (its
        # tension on springs with the tip's acceleration from the carrier's motion; rocking on
        # rigid ground without it: ground_and_rock counts that share in the rocking's inertia)
        qddx = -radius * omega * omega * ca - radius * acc * sa + (rock[4] if elastic else 0.0)
        qddy = -radius * omega * omega * sa + radius * acc * ca + (rock[5] if elastic else 0.0)
        was = phi_dot
        lam = load / length * (rx * (wind * ca + gx - qddx) + ry * (wind * sa + gy - qddy) + rz * gz
                               + wx * wx + wy * wy + wz * wz - hoist * hoist)
        phi, phi_dot, edge, margin, stability, weight, copx, copy = ground_and_rock(
            omega, acc, ca, sa, qx, qy, lam * rx / length, lam * ry / length, lam * rz / length, height,
            load, gravity, edges, parts, static, product_xz, rod, cos_elevation, disc, dt, phi, phi_dot, edge, ground,
            body)
        phi_ddot = (phi_dot - was) / dt
        hanging = -lam * rz / length
        if elastic:  # the slew the carrier's motion added (pendulum_springs.spring_step)
            alpha, omega = alpha + body[34], omega + body[35]
            ca, sa = math.cos(alpha), math.sin(alpha)

        record_row(out, n, (k + 1) * dt, alpha, omega, rx, ry, rz, phi, margin, stability, tau, weight, copx, copy)
        out[n, 13] = lam / length * (ry * ca - rx * sa)  # the rope's pull on the tip across the boom
        n += 1
        if tip_index < 0 and phi > tip_tilt:
            tip_index = n - 1
            if stop_on_tip:
                break
    return n, tip_index


@numba.njit(cache=True, inline="always")
def rocking(edges: np.ndarray, edge: int, height: float, phi: float, phi_dot: float, phi_ddot: float, ca: float,
            sa: float, gz: float, arm: float, arm_z: float) -> tuple[tuple, float]:
    """The carrier's rocking about tipping line ``edge`` (-1: standing) as the slewing body and
    the load feel it: the boom tip ``height`` m up moves out across the line by height x phi
    (offset, velocity, acceleration, m, m/s, m/s^2, x and y), and the drive meets the torque
    (N m) of gravity's component g phi out across the line and of the rocking's d'Alembert
    force -m z phi'' on the slewing parts (``arm`` = sum m r, kg m, ``arm_z`` = sum m r z, kg m^2,
    along the boom at slew angle cos/sin ``ca``, ``sa``). Standing: exact zeros."""
    if edge < 0:
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0
    nx, ny = edges[edge, 0], edges[edge, 1]
    out = height * phi
    rate = height * phi_dot
    accel = height * phi_ddot
    across = ca * ny - sa * nx
    torque = across * (-gz * phi * arm - phi_ddot * arm_z)
    return (nx * out, ny * out, nx * rate, ny * rate, nx * accel, ny * accel), torque


@numba.njit(cache=True, inline="always")
def moved(rock: tuple, tau: float) -> tuple:
    """The tip's rocking offset ``rock`` (at a step's start: offset m, velocity m/s,
    acceleration m/s^2, x and y) ``tau`` s later, at the step's constant acceleration."""
    ox, oy, ovx, ovy, oax, oay = rock
    return (ox + tau * (ovx + 0.5 * tau * oax), oy + tau * (ovy + 0.5 * tau * oay), ovx + tau * oax, ovy + tau * oay,
            oax, oay)


@numba.njit(cache=True, inline="always")
def record_row(out: np.ndarray, n: int, time: float, alpha: float, omega: float, rx: float, ry: float, rz: float,
            phi: float, margin: float, stability: float, tau: float, weight: float, copx: float, copy: float) -> None:
    """Row ``n`` of an integrator's record: time (s), slew angle (rad) and rate (rad/s), the
    rope vector tip -> load (with rigging, -> hook; m), carrier tilt (rad), margin (m),
    stability margin, drive torque (N m), ground reaction (N) and its centre of pressure (m);
    the integrators add the rope's side force on the tip (N) and the double pendulum the
    rigging's vector after them."""
    out[n, 0] = time
    out[n, 1] = alpha
    out[n, 2] = omega
    out[n, 3] = rx
    out[n, 4] = ry
    out[n, 5] = rz
    out[n, 6] = phi
    out[n, 7] = margin
    out[n, 8] = stability
    out[n, 9] = tau
    out[n, 10] = weight
    out[n, 11] = copx
    out[n, 12] = copy


@numba.njit(cache=True, inline="always")
def ground_and_rock(omega: float, acc: float, ca: float, sa: float, qx: float, qy: float, tx: float, ty: float,
                     tz: float, height: float, load: float, gravity: tuple, edges: np.ndarray,
                     parts: tuple, static: tuple, product_xz: float, rod: float, cos_elevation: float,
                     disc: float, dt: float, phi: float, phi_dot: float, edge: int,
                     ground: np.ndarray,
                     body: np.ndarray) -> tuple[float, float, int, float, float, float, float, float]:
    """The quasi-static ground reaction of one step (module docstring) and the rocking it
    drives: gravity and d'Alembert forces of the rigid parts, and the rope's force
    ``(tx, ty, tz)`` (N) on the tip at ``(qx, qy, height)`` (the standing carrier's; the force
    along the rope from the tip where the rocking moved it, :func:`rocking`); ``edges`` rows
    are the tipping lines' outward normal (x, y), offset (m) and the carrier's own inertia
    about them (kg m^2), ``parts`` the rigid parts of :func:`_rigid_parts` and ``static`` the
    crane at rest of :func:`_static_moments`;
    ``gravity`` (m/s^2, carrier frame) acts on every part, out of level its horizontal
    components too, at the parts' heights; ``ground`` rows the pads' springs (x, y m, k N/m,
    c N s/m), none on rigid ground: on springs this reaction drives the carrier on them
    (:func:`~crane_advisor.engines.pendulum_springs.spring_step`, its state ``body``), whose
    pads' forces are the reaction, and the tilt is its rocking beyond the springs. Returns the
    new tilt, tilt rate and tipping line (-1: standing), the margin (m), the stability margin
    (the margin over the crane's at rest at this slew angle), the ground reaction's total (N)
    and its centre of pressure (m)."""
    n_edges = edges.shape[0]
    gx, gy, gz = gravity
    fz_total = 0.0
    mx = 0.0
    my = 0.0
    lever = 0.0  # sum of vertical load x height: tilting by phi shortens arms by z phi
    for i in range(3):
        m, x, y, z = parts[i]
        if i == 0:
            ax = ay = 0.0
        else:
            r_i = x
            x, y = r_i * ca, r_i * sa
            ax = -r_i * omega * omega * ca - r_i * acc * sa
            ay = -r_i * omega * omega * sa + r_i * acc * ca
        Fx, Fy, Fz = -m * ax + m * gx, -m * ay + m * gy, m * gz
        mx += y * Fz - z * Fy
        my += z * Fx - x * Fz
        fz_total += Fz
        lever -= Fz * z
    # rotating tilted boom: -dH/dt = -(I_xz w' e_r + I_xz w^2 e_t) about its CoM
    mx -= product_xz * (acc * ca - omega * omega * sa)
    my -= product_xz * (acc * sa + omega * omega * ca)
    Fx, Fy, Fz = tx, ty, tz
    mx += qy * Fz - height * Fy
    my += height * Fx - qx * Fz
    fz_total += Fz
    # the rope: rocking moves the tip out by height x phi, the rope's vertical pull with it; the
    # rope's lean from the load to the moved tip is in (tx, ty) already (the load integrated
    # below the moving tip, :func:`rocking`)
    parts_lever = lever
    lever -= Fz * height
    # reaction R = -F at the CoP (z = 0) balances the x, y moments
    weight = -fz_total
    copx = -my / fz_total
    copy = mx / fz_total
    carrier_x, carrier_y, slewing, total = static
    static_x, static_y = (carrier_x + slewing * ca) / total, (carrier_y + slewing * sa) / total
    if ground.shape[0] > 0:  # on springs: the carrier's own motion, its pads' forces the reaction
        # the load hangs below the tilted tip: its weight's lever is the tip's height x tilt
        weight, copx, copy = spring_step(body, ground, weight, copx, copy, parts_lever - Fz * height, ca, sa, load,
                                         qx, qy, dt)
        worst = 1e300
        at_rest = 1e300
        for e in range(n_edges):
            worst = min(worst, edges[e, 2] - edges[e, 0] * copx - edges[e, 1] * copy)
            at_rest = min(at_rest, edges[e, 2] - edges[e, 0] * static_x - edges[e, 1] * static_y)
        margin = worst if worst > 0.0 and weight > 0.0 else 0.0
        return spring_tilt(ground, edges, body), 0.0, -1, margin, margin / at_rest, weight, copx, copy
    worst = 1e300
    worst_edge = 0
    at_rest = 1e300
    for e in range(n_edges):
        d = edges[e, 2] - edges[e, 0] * copx - edges[e, 1] * copy
        if d < worst:
            worst = d
            worst_edge = e
        at_rest = min(at_rest, edges[e, 2] - edges[e, 0] * static_x - edges[e, 1] * static_y)

    # rocking about a tipping line once the CoP would leave the polygon
    if phi <= 0.0 and worst < 0.0:
        edge = worst_edge
    if edge >= 0:
        nx, ny, offset = edges[edge, 0], edges[edge, 1], edges[edge, 2]
        d_e = offset - nx * copx - ny * copy
        # own inertias about the tipping line: the carrier's, the boom rod's (m L^2/12 about
        # an axis at angle acos(d.t) to it) and the turntable disc's (I/2, horizontal axis)
        along = cos_elevation * (nx * sa - ny * ca)
        i_e = edges[edge, 3] + rod * (1.0 - along * along) + disc
        # the load moves with the tip along its rope: as the crane rocks, the tip's acceleration
        # along the rope, d_u phi'' with d_u = t . ((q - p) x u) the distance of the rope's line
        # from the tipping line (u along the rope, p on the line), changes the tension by
        # m d_u phi'' and its moment by m d_u^2 phi'': the load counts at d_u for the rocking.
        # (Taken as the tip's height inside the line, the rope plumb, the LTM 1050-3.1 at 11.4 m /
        # 7 m rocked 9 % further than PyBullet and MuJoCo: its rope leans 10 deg out, and the tip's
        # horizontal rocking then pulls along it too.)
        h_tip = offset - nx * qx - ny * qy
        pull = math.sqrt(tx * tx + ty * ty + tz * tz)
        if pull > 0.0:
            dx, dy = qx - nx * offset, qy - ny * offset
            ux, uy, uz = tx / pull, ty / pull, tz / pull
            d_u = -ny * (dy * uz - height * uy) + nx * (height * ux - dx * uz)
            i_e += load * d_u * d_u
        # out of level, gravity's component out across the line (g_n) tilts with the crane too:
        # a weight h inside the line loses m g_n h of restoring moment per rad
        g_n = gx * nx + gy * ny
        stiffness = lever + load * g_n * h_tip
        for i in range(3):
            m, x, y, z = parts[i]
            if i > 0:
                x, y = x * ca, x * sa
            h = offset - nx * x - ny * y
            i_e += m * (h * h + z * z)
            stiffness += m * g_n * h
        phi_dot += -(weight * d_e - stiffness * phi) / i_e * dt
        phi = min(phi + phi_dot * dt, 0.5 * math.pi)  # lying on its side: model ends
        if phi <= 0.0:
            phi = 0.0
            phi_dot = 0.0
            edge = -1
    margin = worst if worst > 0.0 else 0.0
    if phi > 0.0:
        margin = 0.0
    return phi, phi_dot, edge, margin, margin / at_rest, weight, copx, copy


@numba.njit(cache=True, inline="always")
def _advance(alpha: float, ca: float, sa: float, omega: float, px: float, py: float, pz: float, vx: float,
             vy: float, vz: float, rate: float, dt: float, radius: float, height: float, rope: float, load: float,
             gx: float, gy: float, gz: float, arm: float, inertia: float, tau_max: float, wind: float, ramp_step: float,
             t: float, hoist: float, rock: tuple, rock_torque: float) -> tuple:
    """One step of the drive and the load (module docstring) from slew angle ``alpha``
    (cos/sin ``ca``, ``sa``) ``t`` s after the slew's start, the rope ``rope + hoist t`` m
    long at time t (its constraint ``|r|^2`` = L^2 adds L L'' + L'^2 = hoist^2 to the
    multiplier), gravity ``(gx, gy, gz)`` m/s^2 in the carrier frame: the drive torque from the
    rope tension and, out of level, gravity's torque on the slewing parts (their moment ``arm``
    kg m along the boom) about the tilted slew axis at the step start, and the load's share of
    the inertia the drive meets (:mod:`crane_advisor.engines.pendulum`), RK4 of the load
    with the tip at constant acceleration, then the projection back onto the rope, its
    stretching rate set to ``hoist``. Returns the new slew angle and rate, load position and
    velocity, the torque and acceleration, and the step end's cos/sin of the slew angle,
    tip position, rope vector and the load's velocity relative to the tip.

    The tip's angle takes three values over the step (its start, the midpoint of stages 2
    and 3, its end, which is also stage 4's and the next step's start), so each one's
    cosine and sine is evaluated once, the midpoint's from the start's (:func:`turned`);
    and the state is divided by nothing but the inertia the drive meets and the square root
    of the projection: by the step's constants (its rope lengths, dt) it is multiplied with
    their reciprocals, which do not wait for the state."""
    # rope tension at the step start: lambda = (m/l)(r.(g + f - q'') + |r'|^2 - l'^2)
    length = rope + hoist * t
    ox, oy, ovx, ovy, oax, oay = rock
    qx, qy = radius * ca + ox, radius * sa + oy
    qdx, qdy = -radius * omega * sa + ovx, radius * omega * ca + ovy
    rx, ry, rz = px - qx, py - qy, pz - height
    wx, wy, wz = vx - qdx, vy - qdy, vz
    # q'' for zero drive acceleration (centripetal only) gives the tension that sets tau_rope
    qddx, qddy = -radius * omega * omega * ca + oax, -radius * omega * omega * sa + oay
    lam = load / length * (rx * (wind * ca + gx - qddx) + ry * (wind * sa + gy - qddy) + rz * gz
                           + wx * wx + wy * wy + wz * wz - hoist * hoist)
    fx, fy = lam * rx * (1.0 / length), lam * ry * (1.0 / length)
    tau_rope = qx * fy - qy * fx + arm * (ca * gy - sa * gx) + rock_torque
    target = omega + min(max(rate - omega, -ramp_step), ramp_step)  # the controls' ramp
    # the tip's own acceleration R acc e_t changes the tension by -(m/l) R acc (r.e_t), and so
    # the rope's torque by -m (R r.e_t / l)^2 acc: the load's share of the inertia the drive meets
    across = radius * (ry * ca - rx * sa) * (1.0 / length)
    felt = inertia + load * across * across
    needed = felt * (target - omega) * (1.0 / dt) - tau_rope
    tau = min(max(needed, -tau_max), tau_max)
    acc = (tau + tau_rope) / felt

    # RK4 of the load over the step, tip moving with constant acc
    h = 0.5 * dt
    w_mid = omega + acc * h
    c_mid, s_mid = turned(alpha, ca, sa, omega * h + 0.5 * acc * h * h)
    l_mid = rope + hoist * (t + h)
    alpha_end = alpha + omega * dt + 0.5 * acc * dt * dt
    omega_end = omega + acc * dt
    c_end, s_end = math.cos(alpha_end), math.sin(alpha_end)
    l_end = rope + hoist * (t + dt)
    rock_mid, rock_end = moved(rock, h), moved(rock, dt)
    a1 = _load_accel(px, py, pz, vx, vy, vz, ca, sa, omega, acc, radius, height, length, gx, gy, gz, wind, hoist,
                     rock)
    x2, y2, z2 = px + h * vx, py + h * vy, pz + h * vz
    u2, v2, w2 = vx + h * a1[0], vy + h * a1[1], vz + h * a1[2]
    a2 = _load_accel(x2, y2, z2, u2, v2, w2, c_mid, s_mid, w_mid, acc, radius, height, l_mid, gx, gy, gz, wind, hoist,
                     rock_mid)
    x3, y3, z3 = px + h * u2, py + h * v2, pz + h * w2
    u3, v3, w3 = vx + h * a2[0], vy + h * a2[1], vz + h * a2[2]
    a3 = _load_accel(x3, y3, z3, u3, v3, w3, c_mid, s_mid, w_mid, acc, radius, height, l_mid, gx, gy, gz, wind, hoist,
                     rock_mid)
    x4, y4, z4 = px + dt * u3, py + dt * v3, pz + dt * w3
    u4, v4, w4 = vx + dt * a3[0], vy + dt * a3[1], vz + dt * a3[2]
    a4 = _load_accel(x4, y4, z4, u4, v4, w4, c_end, s_end, omega_end, acc, radius, height, l_end, gx, gy, gz, wind,
                     hoist, rock_end)
    sixth = dt / 6.0
    px += sixth * (vx + 2.0 * u2 + 2.0 * u3 + u4)
    py += sixth * (vy + 2.0 * v2 + 2.0 * v3 + v4)
    pz += sixth * (vz + 2.0 * w2 + 2.0 * w3 + w4)
    vx += sixth * (a1[0] + 2.0 * a2[0] + 2.0 * a3[0] + a4[0])
    vy += sixth * (a1[1] + 2.0 * a2[1] + 2.0 * a3[1] + a4[1])
    vz += sixth * (a1[2] + 2.0 * a2[2] + 2.0 * a3[2] + a4[2])
    alpha, omega, ca, sa, length = alpha_end, omega_end, c_end, s_end, l_end
    # project back onto the rope constraint, the tip where the rocking has moved it
    qx, qy = radius * ca + rock_end[0], radius * sa + rock_end[1]
    qdx, qdy = -radius * omega * sa + rock_end[2], radius * omega * ca + rock_end[3]
    rx, ry, rz = px - qx, py - qy, pz - height
    scale = length / math.sqrt(rx * rx + ry * ry + rz * rz)
    rx, ry, rz = rx * scale, ry * scale, rz * scale
    wx, wy, wz = vx - qdx, vy - qdy, vz
    radial = (wx * rx + wy * ry + wz * rz) * (1.0 / (length * length))
    stretch = hoist / length
    wx, wy, wz = wx - radial * rx + stretch * rx, wy - radial * ry + stretch * ry, wz - radial * rz + stretch * rz
    px, py, pz = qx + rx, qy + ry, height + rz
    vx, vy, vz = qdx + wx, qdy + wy, wz
    qx, qy = radius * ca, radius * sa  # the tip on the standing carrier (the ground reaction's frame)
    return alpha, omega, px, py, pz, vx, vy, vz, tau, acc, ca, sa, qx, qy, rx, ry, rz, wx, wy, wz


@numba.njit(cache=True, inline="always")
def turned(alpha: float, c: float, s: float, d: float) -> tuple[float, float]:
    """Cosine and sine of ``alpha + d`` (rad) from ``alpha``'s, ``c`` and ``s``: by the angle
    sum, ``d``'s own from their Taylor series up to d^7 (the next terms are below 3e-21 for
    |d| <= 0.01 rad, more than the slew turns in half a step that resolves the swing), which
    need not wait for a library call; for a larger ``d``, the library's."""
    if abs(d) > 0.01:
        return math.cos(alpha + d), math.sin(alpha + d)
    d2 = d * d
    cos_d = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)))
    sin_d = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0))))
    return c * cos_d - s * sin_d, s * cos_d + c * sin_d


@numba.njit(cache=True)
def step_drive_and_load(state: np.ndarray, rate: float, dt: float, radius: float, height: float, rope: float,
                        load: float, g: float, inertia: float, tau_max: float, wind: float,
                        ramp_step: float, gain: float, cap: float) -> None:
    """One step of this engine's drive and load, in place, for a closed loop that sets the
    rate reference step by step (the same functions :func:`simulate_pendulum` runs, the drive's
    position loop on the reference integrated here).

    Parameters
    ----------
    state : numpy.ndarray
        ``[alpha, omega, px, py, pz, vx, vy, vz, alpha_ref]``: slew angle (rad) and rate
        (rad/s), load position (m) and velocity (m/s), the reference angle (rad).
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
    gain, cap : float
        The position loop's gain (1/s) and speed cap (rad/s).
    """
    alpha = state[0]
    target = min(max(rate + gain * (state[8] - alpha), -cap), cap)
    out = _advance(alpha, math.cos(alpha), math.sin(alpha), state[1], state[2], state[3], state[4], state[5],
                   state[6], state[7], target, dt, radius, height, rope, load, 0.0, 0.0, -g, 0.0, inertia, tau_max,
                   wind, ramp_step, 0.0, 0.0, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0)
    for i in range(8):
        state[i] = out[i]
    state[8] += rate * dt


@numba.njit(cache=True, inline="always")
def _load_accel(px: float, py: float, pz: float, vx: float, vy: float, vz: float, ca: float, sa: float,
                w: float, acc: float, radius: float, height: float, length: float,
                gx: float, gy: float, gz: float, wind: float, hoist: float,
                rock: tuple) -> tuple[float, float, float]:
    """Load acceleration (m/s^2) on a rope ``length`` m long, lengthening at ``hoist`` m/s,
    from a tip at slew angle cos/sin ``ca``, ``sa``, rate ``w`` and constant slew acc,
    under gravity ``(gx, gy, gz)`` (m/s^2, carrier frame) with the wind's acceleration
    ``wind`` (m/s^2) radially outward along the boom."""
    ox, oy, ovx, ovy, oax, oay = rock
    qx, qy = radius * ca + ox, radius * sa + oy
    qdx, qdy = -radius * w * sa + ovx, radius * w * ca + ovy
    qddx = -radius * w * w * ca - radius * acc * sa + oax
    qddy = -radius * w * w * sa + radius * acc * ca + oay
    rx, ry, rz = px - qx, py - qy, pz - height
    wx, wy, wz = vx - qdx, vy - qdy, vz
    fx, fy = wind * ca + gx, wind * sa + gy  # the wind and gravity's horizontal part (out of level)
    # tension per unit mass over rope length: (r.(g + f - q'') + |r'|^2 - l'^2) / l^2
    k = ((rx * (fx - qddx) + ry * (fy - qddy) + rz * gz + wx * wx + wy * wy + wz * wz - hoist * hoist)
         * (1.0 / (length * length)))
    return (fx - k * rx, fy - k * ry, gz - k * rz)
