"""The reduced-order engine's carrier on elastic ground (compiled with numba): the crane's rigid
body (carrier, superstructure, boom) heaving, rolling and pitching on its pads' damped springs
(:mod:`crane_advisor.statics.subgrade`), driven by the ground reaction's forces and moments
the engine computes on rigid ground, with the weights' P-delta.

Coordinates ``q = (w, s_x, s_y)``: the pad plane sinks by ``delta_i = w + s_x x_i + s_y y_i``
(m, down) under pad ``i`` at ``(x_i, y_i)``, a rotation by ``(-s_y, s_x)`` about horizontal axes
through the origin at ground level (to first order a rotation about any parallel line at
ground level, a tipping line too, with a heave). A point at ``(x, y, z)`` moves down by
``w + s . (x, y)`` and across by ``z s``, so the mass matrix is ``M = [[m, m x, m y], [m x,
J_yy, -J_xy], [m y, -J_xy, J_xx]]`` summed over the parts, ``J`` their inertia tensors about
the origin (the carrier's box and the slewing body's of
:func:`~crane_advisor.engines.shared.slewing_body_inertia`, turned to the slew angle, the same
the whole-crane engines build), and the load, which hangs on its rope, counts for the heave
and the tilt's vertical motion at the boom tip (its swing is the pendulum's). Lagrange's
equations of the small motion:

    M q'' = (W, W c_x, W c_y) + (0, L s_x, L s_y) - sum_i F_i (1, x_i, y_i),

``W`` and ``c`` the ground reaction and its centre of pressure on rigid ground (gravity, the
slewing parts' d'Alembert forces and the rope's pull at the tip), ``L = sum W_j z_j`` the
weights' P-delta (the load's at the tip's height) and ``F_i = k delta_i + c delta_i'`` the
pad's force while it presses into the ground and pushes, else 0 (a pad that would pull lifts).
At rest it is the closed form of a rigid carrier on linear springs
(:func:`~crane_advisor.engines.springs.rest_pose`). Integrated by semi-implicit Euler in
substeps of the engine's step, ``omega_max h <= 0.1`` for the stiffest mode (period error
below 0.1 %); the ground reaction recorded is the pads' forces, and the tilt the rocking
beyond the springs (:func:`~crane_advisor.engines.springs.rocking_tilt`'s, from the pads'
clearances ``-delta_i``). The tilt moves the boom tip ``height`` up across by ``height s``:
the load is integrated below the moved tip, and the drive meets the weights' torque about the
tilted slew axis (:func:`spring_rocking`) and the carrier's reaction through the slewing body's
products of inertia, solved with the carrier (:func:`spring_step`).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from scipy.spatial.transform import Rotation

from crane_advisor.dynamics.model import SlewModel
from crane_advisor.engines.shared import slewing_body_inertia
from crane_advisor.engines.springs import rest_pose

__all__ = ["BODY_SIZE", "OMEGA_STEP", "carrier_body", "mass_matrix", "spring_step", "spring_tilt", "spring_rocking"]

#: The carrier state array's layout: the coordinates q (0-2), their rates (3-5) and their mean
#: acceleration over the last step (6-8), the substeps per step (9), the carrier's and the
#: slewing body's mass (10, 11), the slewing body's CoM (x, y) at slew angle 0 (12, 13), the
#: carrier's moment m (x, y) (14, 15), the inertia tensors about the origin, row by row, of the
#: carrier (16-24) and of the slewing body at slew angle 0 (25-33), the slew's angle and rate
#: the carrier's motion added in the last step (34, 35; rad, rad/s), the slewing inertia (36,
#: kg m^2) and the last step's load W, W c_x, W c_y, L (37-40; W 0: none yet).
BODY_SIZE = 41


@numba.njit(cache=True)
def mass_matrix(body: np.ndarray, ca: float, sa: float, load: float, tip_x: float,
                tip_y: float) -> tuple[float, float, float, float, float, float]:
    """The mass matrix (module docstring; kg, kg m, kg m^2) at slew angle cos/sin ``ca``,
    ``sa`` with the ``load`` (kg) at the standing tip ``(tip_x, tip_y)`` (m): its entries
    ``M_ww, M_wx, M_wy, M_xx, M_xy, M_yy``."""
    m_s = body[11]
    xs, ys = body[12] * ca - body[13] * sa, body[12] * sa + body[13] * ca
    # the slewing body's tensor turned by alpha about z: J = R J0 R^T (its x, y block)
    j0xx, j0xy, j0yy = body[25], body[26], body[29]
    jxx = ca * ca * j0xx - 2.0 * ca * sa * j0xy + sa * sa * j0yy
    jyy = sa * sa * j0xx + 2.0 * ca * sa * j0xy + ca * ca * j0yy
    jxy = ca * sa * (j0xx - j0yy) + (ca * ca - sa * sa) * j0xy
    m_ww = body[10] + m_s + load
    m_wx = body[14] + m_s * xs + load * tip_x
    m_wy = body[15] + m_s * ys + load * tip_y
    m_xx = body[20] + jyy + load * tip_x * tip_x
    m_xy = -body[17] - jxy + load * tip_x * tip_y
    m_yy = body[16] + jxx + load * tip_y * tip_y
    return m_ww, m_wx, m_wy, m_xx, m_xy, m_yy


@numba.njit(cache=True)
def spring_step(body: np.ndarray, ground: np.ndarray, weight: float, copx: float, copy: float, lever: float,
                ca: float, sa: float, load: float, tip_x: float, tip_y: float,
                dt: float) -> tuple[float, float, float]:
    """One step ``dt`` (s) of the carrier on its springs (module docstring), in place in
    ``body``, driven by the rigid ground's reaction ``weight`` (N) at ``(copx, copy)`` (m) and
    the P-delta ``lever`` (N m/rad); ``ground`` rows are the pads (x, y m, k N/m, c N s/m).
    Returns the pads' reaction at the step's end: its total (N) and centre of pressure (m).

    The slew and the tilt are coupled through the slewing body's products of inertia about the
    origin, ``p = (0, -J_zy, J_zx)``: the reaction's moment per unit slew acceleration (in the
    rigid ground's reaction, at the drive's acceleration) and the drive's reaction torque per
    unit ``q''``, which adds ``p.q'' / J`` to the slew's acceleration (``J`` the slewing
    inertia, the drive's torque given). Solved together within the substeps: the carrier moves
    with the mass matrix ``M - p p^T / J`` and the slew gains ``p.q'' / J``, an angle and a
    rate (``body[34:36]``) the engine adds to its slew. Free of springs, the slew then
    accelerates at ``tau / (J - p^T M^-1 p)`` (Sherman-Morrison), the whole crane's.

    The load ramps over the step from the last step's (a first-order hold): a mode far faster
    than the step follows it quasi-statically instead of ringing at each step."""
    a, b, c, d, e, f = mass_matrix(body, ca, sa, load, tip_x, tip_y)
    p1 = -(sa * body[31] + ca * body[32])
    p2 = ca * body[31] - sa * body[32]
    inertia = body[36]
    d, e, f = d - p1 * p1 / inertia, e - p1 * p2 / inertia, f - p2 * p2 / inertia
    # the inverse of the symmetric [[a, b, c], [b, d, e], [c, e, f]]
    i00, i01, i02 = d * f - e * e, c * e - b * f, b * e - c * d
    det = a * i00 + b * i01 + c * i02
    i11, i12, i22 = a * f - c * c, b * c - a * e, a * d - b * b
    i00, i01, i02, i11, i12, i22 = i00 / det, i01 / det, i02 / det, i11 / det, i12 / det, i22 / det
    n_sub = int(body[9])
    h = dt / n_sub
    q0, q1, q2, v0, v1, v2 = body[0], body[1], body[2], body[3], body[4], body[5]
    b0, b1, b2 = weight, weight * copx, weight * copy
    if body[37] == 0.0:  # the first step: no load before it
        body[37], body[38], body[39], body[40] = b0, b1, b2, lever
    angle = rate = 0.0
    for j in range(n_sub):
        u = 1.0 - (j + 0.5) / n_sub  # the last step's share of the load at the substep's middle
        ramp = lever + u * (body[40] - lever)
        f0 = b0 + u * (body[37] - b0)
        f1 = b1 + u * (body[38] - b1) + ramp * q1
        f2 = b2 + u * (body[39] - b2) + ramp * q2
        for i in range(ground.shape[0]):
            x, y = ground[i, 0], ground[i, 1]
            sink = q0 + q1 * x + q2 * y
            if sink > 0.0:
                force = ground[i, 2] * sink + ground[i, 3] * (v0 + v1 * x + v2 * y)
                if force > 0.0:
                    f0 -= force
                    f1 -= force * x
                    f2 -= force * y
        a0 = i00 * f0 + i01 * f1 + i02 * f2
        a1 = i01 * f0 + i11 * f1 + i12 * f2
        a2 = i02 * f0 + i12 * f1 + i22 * f2
        rate += h * (p1 * a1 + p2 * a2) / inertia
        angle += h * rate
        v0 += h * a0
        v1 += h * a1
        v2 += h * a2
        q0 += h * v0
        q1 += h * v1
        q2 += h * v2
    # the step's mean acceleration (a mode faster than the step averages out of it)
    a0, a1, a2 = (v0 - body[3]) / dt, (v1 - body[4]) / dt, (v2 - body[5]) / dt
    body[0], body[1], body[2], body[3], body[4], body[5], body[6], body[7], body[8] = q0, q1, q2, v0, v1, v2, a0, a1, a2
    body[34], body[35] = angle, rate
    body[37], body[38], body[39], body[40] = b0, b1, b2, lever
    total = moment_x = moment_y = 0.0
    for i in range(ground.shape[0]):
        x, y = ground[i, 0], ground[i, 1]
        sink = q0 + q1 * x + q2 * y
        if sink > 0.0:
            force = ground[i, 2] * sink + ground[i, 3] * (v0 + v1 * x + v2 * y)
            if force > 0.0:
                total += force
                moment_x += force * x
                moment_y += force * y
    if total <= 0.0:  # in the air: no centre of pressure
        return 0.0, 0.0, 0.0
    return total, moment_x / total, moment_y / total


@numba.njit(cache=True)
def spring_tilt(ground: np.ndarray, edges: np.ndarray, body: np.ndarray) -> float:
    """The carrier's rocking beyond its springs (rad): about each tipping line (``edges`` rows:
    outward normal x, y, offset m) the least ``h_i / d_i`` of the pads off the line (``h_i`` =
    ``-delta_i`` a pad's clearance, 0 while it presses in, ``d_i`` its distance from the line),
    the largest over the lines (:func:`~crane_advisor.engines.springs.rocking_tilt`'s)."""
    q0, q1, q2 = body[0], body[1], body[2]
    tilt = 0.0
    for e in range(edges.shape[0]):
        nx, ny, offset = edges[e, 0], edges[e, 1], edges[e, 2]
        least = math.inf
        for i in range(ground.shape[0]):
            x, y = ground[i, 0], ground[i, 1]
            distance = offset - nx * x - ny * y
            if distance > 1e-9 * (1.0 + abs(offset)):
                least = min(least, max(-(q0 + q1 * x + q2 * y), 0.0) / distance)
        if least < math.inf:
            tilt = max(tilt, least)
    return tilt


@numba.njit(cache=True, inline="always")
def spring_rocking(body: np.ndarray, height: float, ca: float, sa: float, gz: float, arm: float, radius: float,
                   hanging: float) -> tuple[tuple, float]:
    """The carrier's tilt on its springs as the slewing body and the load feel it (the rigid
    ground's :func:`~crane_advisor.engines.pendulum_single.rocking` for a tilt ``s`` in any
    direction): the boom tip ``height`` m up moves across by ``height s`` (offset, velocity,
    acceleration, x and y), and the drive meets the torque of the weights about the tilted slew
    axis, ``(-g_z arm + T R) s.e_t`` (``arm`` = sum m r, kg m, of the slewing parts along the
    boom at cos/sin ``ca``, ``sa``; the rope's vertical pull ``hanging`` T, N, at the tip's
    ``radius`` R, m), N m; the reaction to the tilt's acceleration is :func:`spring_step`'s."""
    sx, sy, vx, vy, ax, ay = body[1], body[2], body[4], body[5], body[7], body[8]
    torque = (-gz * arm + hanging * radius) * (ca * sy - sa * sx)
    return (height * sx, height * sy, height * vx, height * vy, height * ax, height * ay), torque

#: The stiffest mode's ``omega h`` the substeps keep to (semi-implicit Euler's period error is
#: about ``(omega h)^2 / 24``: 0.04 %).
OMEGA_STEP = 0.1


def carrier_body(model: SlewModel, alpha: float, ground: np.ndarray) -> np.ndarray:
    """The carrier state array (:data:`BODY_SIZE`) of ``model``'s crane on its pads' springs
    (``ground`` rows: x, y m, k N/m, c N s/m), at rest with the boom at ``alpha`` rad and the
    load plumb below the tip (:func:`~crane_advisor.engines.springs.rest_pose`); empty on rigid
    ground (no rows). The substeps keep the stiffest mode of ``M^-1 K`` at :data:`OMEGA_STEP`,
    its frequency the largest over 24 slew angles.

    Parameters
    ----------
    model : SlewModel
        The slew's model.
    alpha : float
        Slew angle at the start, rad.
    ground : numpy.ndarray
        The pads' springs.

    Returns
    -------
    numpy.ndarray
        (:data:`BODY_SIZE`,) or (0,).
    """
    if ground.shape[0] == 0:
        return np.empty(0)
    crane = model.crane
    body = np.zeros(BODY_SIZE)
    com = np.asarray(crane.carrier_com, dtype=float)
    body[10] = crane.carrier_mass
    body[14:16] = crane.carrier_mass * com[:2]
    body[16:25] = (np.diag(crane.carrier_inertia)
                   + crane.carrier_mass * (com @ com * np.eye(3) - np.outer(com, com))).ravel()
    mass, slew_com, frame, moments = slewing_body_inertia(model)
    axes = Rotation.from_quat(frame).as_matrix()
    c = np.asarray(slew_com)
    body[11], body[12:14] = mass, c[:2]
    body[25:34] = (axes @ np.diag(moments) @ axes.T + mass * (c @ c * np.eye(3) - np.outer(c, c))).ravel()
    x, y, k = ground[:, 0], ground[:, 1], ground[:, 2]
    stiffness = np.array([[k.sum(), k @ x, k @ y], [k @ x, k @ (x * x), k @ (x * y)],
                          [k @ y, k @ (x * y), k @ (y * y)]])
    omega = 0.0
    for angle in np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False):
        ca, sa = math.cos(angle), math.sin(angle)
        m_ww, m_wx, m_wy, m_xx, m_xy, m_yy = mass_matrix(body, ca, sa, model.load, model.pose.radius * ca,
                                                         model.pose.radius * sa)
        matrix = np.array([[m_ww, m_wx, m_wy], [m_wx, m_xx, m_xy], [m_wy, m_xy, m_yy]])
        omega = max(omega, float(np.sqrt(np.linalg.eigvals(np.linalg.solve(matrix, stiffness)).real.max())))
    body[9] = max(1, math.ceil(omega * model.dt / OMEGA_STEP))
    w, tilt = rest_pose(model, alpha)
    rotvec = tilt.as_rotvec()  # (-s_y, s_x, 0)
    body[0], body[1], body[2] = w, rotvec[1], -rotvec[0]
    body[36] = model.slew_inertia
    return body
