"""What the whole-crane engines (PyBullet, MuJoCo) share: the slewing body's mass, centre of
mass and principal inertias, consistent with the slewing inertia the reduced-order engine
uses; the pads' friction, the load's size, the hoist link's mass and the settling time
before a slew; out of level, the fall line and the load's rest along the tilted gravity; and
the trace built from their records.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from crane_advisor.dynamics.fall_line import from_plumb
from crane_advisor.dynamics.model import SlewModel
from crane_advisor.dynamics.result import Trace, swing_components
from crane_advisor.dynamics.steps import Steps, ground_margins

__all__ = ["SETTLE_S", "PAD_FRICTION", "PAYLOAD_RADIUS_FRACTION", "HOIST_LINK_MASS_FRACTION", "record_trace",
           "slewing_body_inertia", "hanging_at_rest", "in_carrier_frame"]

SETTLE_S = 0.25  # s on the pads before the slew starts, drive holding


PAD_FRICTION = 1.0


PAYLOAD_RADIUS_FRACTION = 0.01  # payload sphere radius / rope: 4e-5 relative period shift


#: While hoisting, the spherical rope joint's link (at the boom tip) weighs this fraction of the
#: load: PyBullet's links need a mass; at the tip it moves with the boom, 1e-6 of the load.
HOIST_LINK_MASS_FRACTION = 1e-6


def record_trace(rec: np.ndarray, per_step: np.ndarray, model: SlewModel) -> tuple[Trace, Steps]:
    """The trace and the step record of a whole-crane engine's records.

    Parameters
    ----------
    rec : numpy.ndarray
        One row per recorded sample: step, slew angle (rad) and rate (rad/s), drive torque
        (N m), the rope vector (m), the carrier's orientation (quaternion x, y), the ground
        reaction (F_z N, its moments N m), the load's position (m; with rigging the hook
        block's) and, with rigging, the rigging (hook -> payload, m).
    per_step : numpy.ndarray
        One row per step: slew angle (rad) and rate (rad/s), drive torque (N m) and the
        ground reaction (F_z N, its moments N m).
    model : SlewModel
        The slew's model.

    Returns
    -------
    Trace, Steps
    """
    time = model.dt * rec[:, 0]
    alpha = rec[:, 1]
    # the swings from the plumb line (out of level: from gravity's direction)
    tangential, radial, total = swing_components(from_plumb(rec[:, 4:7], model.gravity), alpha)
    qx, qy = rec[:, 7], rec[:, 8]
    tilt = np.arccos(np.clip(1.0 - 2.0 * (qx**2 + qy**2), -1.0, 1.0))
    cop, margin, stability = ground_margins(rec[:, 9:12], alpha, model)
    double = rec.shape[1] > 15
    payload = swing_components(from_plumb(rec[:, 15:18], model.gravity), alpha)[2] if double else None
    # anything else that is not finite stays so: summarize gives it no verdict
    trace = Trace(
        time=time, slew_angle=alpha, slew_rate=rec[:, 2], swing_tangential=tangential, swing_radial=radial,
        swing=total, carrier_tilt=tilt, margin_m=margin, stability_margin=stability, drive_torque=rec[:, 3],
        vertical_force=rec[:, 9], cop=cop, payload_swing=payload,
    )
    steps_time = model.dt * np.arange(1, len(per_step) + 1)
    step_cop, step_margin, step_stability = ground_margins(per_step[:, 3:6], per_step[:, 0], model)
    masses = [(model.hook_mass, rec[:, 12:15]), (model.payload, rec[:, 12:15] + rec[:, 15:18])] if double else [
        (model.load, rec[:, 12:15])]
    side = _rope_side_force(time, alpha, masses, model.gravity)
    steps = Steps(
        time=steps_time, slew_rate=per_step[:, 1], drive_torque=per_step[:, 2], vertical_force=per_step[:, 3],
        cop=step_cop, margin_m=step_margin, stability_margin=step_stability,
        rope_side_force=np.interp(steps_time, time, side) if len(time) > 1 else np.full(len(steps_time), side[0]),
    )
    return trace, steps


def _rope_side_force(time: np.ndarray, alpha: np.ndarray, masses: list[tuple[float, np.ndarray]],
                     gravity: tuple[float, float, float]) -> np.ndarray:
    """The rope's pull on the boom tip across the boom's plane at each sample, N: the wind
    (radial) has no component across it, nor gravity on level ground, so it is
    ``sum m_i (g - a_i) . e_t`` over the hanging masses (the hook block and the payload), their
    accelerations ``a_i`` the second differences of their positions ``(n, 3)`` m over the
    samples' times (second order on the engines' uniform samples, 64 per swing period: 0.08 %
    on a sinusoid), ``g . e_t`` zero but out of level."""
    e_t = np.column_stack([-np.sin(alpha), np.cos(alpha)])
    side = np.zeros(len(time))
    if len(time) < 3:
        return side
    across = e_t @ np.asarray(gravity[:2]) if gravity[:2] != (0.0, 0.0) else None
    for mass, position in masses:
        acceleration = np.gradient(np.gradient(position[:, :2], time, axis=0), time, axis=0)
        side -= mass * np.einsum("ij,ij->i", acceleration, e_t)
        if across is not None:
            side += mass * across
    return side


def in_carrier_frame(point: tuple[float, float, float], centre: tuple[float, float, float],
                     rotation: tuple[float, ...], model: SlewModel) -> tuple[float, float]:
    """A world ``point`` (m) in the carrier's frame (x, y), from the carrier's centre of mass
    ``centre`` (m, world) and orientation (``rotation``, its matrix row by row, 9 values):
    ``R^T (p - c) + c_0``, ``c_0`` the centre of mass in the carrier frame (plain floats: it
    runs for every contact of every step). Out of level PyBullet's pads creep on their
    friction contacts over a long slew (0.2 mm and 6e-4 rad of yaw on the lab crane in 30 s on
    2 deg, against its 1 mm static margin there), so their centre of pressure is read where it
    lies on the carrier.

    Parameters
    ----------
    point, centre : tuple of float
        m, world frame.
    rotation : tuple of float
        The carrier's orientation, a rotation matrix row by row.
    model : SlewModel
        The slew's model (the carrier's centre of mass).

    Returns
    -------
    (float, float)
        m.
    """
    x, y, z = point[0] - centre[0], point[1] - centre[1], point[2] - centre[2]
    r = rotation
    cx, cy, _ = model.crane.carrier_com
    return r[0] * x + r[3] * y + r[6] * z + float(cx), r[1] * x + r[4] * y + r[7] * z + float(cy)


def hanging_at_rest(model: SlewModel, start_angle: float) -> list[list[float]]:
    """Out of level: the rope's ball joint at rest (a quaternion x, y, z, w relative to the
    slewing body at slew angle ``start_angle`` rad), then with rigging the rigging's
    (relative to the hook block): the rope along ``m g + F``, the rigging along ``m_p g + F``
    (``g`` the tilted gravity, ``F`` the wind, radially outward; ``m`` hook block and payload).

    Parameters
    ----------
    model : SlewModel
        The case's model.
    start_angle : float
        Slew angle, rad.

    Returns
    -------
    list of list of float
        One quaternion per joint, the rope's first.
    """
    gx, gy, gz = model.gravity
    c, s = math.cos(start_angle), math.sin(start_angle)
    down = np.array([c * gx + s * gy, -s * gx + c * gy, gz])  # gravity in the slewing body's frame
    wind = np.array([model.wind_force, 0.0, 0.0])
    rests = [Rotation.from_quat(_from_below(model.load * down + wind))]
    if model.rigging_length is not None:
        rigging = Rotation.from_quat(_from_below(model.payload * down + wind))
        rests.append(rests[0].inv() * rigging)
    return [r.as_quat().tolist() for r in rests]


def _from_below(direction: np.ndarray) -> np.ndarray:
    """The quaternion (x, y, z, w) of the shortest rotation taking ``(0, 0, -1)`` to ``direction``:
    ``((0, 0, -1) x u, 1 + (0, 0, -1) . u)`` normalised, ``u`` its unit vector."""
    u = direction / np.linalg.norm(direction)
    q = np.array([u[1], -u[0], 0.0, 1.0 - u[2]])
    return q / np.linalg.norm(q)


def slewing_body_inertia(model: SlewModel) -> tuple[float, list[float], list[float], list[float]]:
    """Mass (kg), CoM (m, slewing frame: x along the boom, z up), principal-axes
    orientation (quaternion xyzw) and principal inertias (kg m^2) of superstructure +
    boom of ``model``, consistent with :meth:`crane_advisor.statics.crane.Crane.slewing_inertia` about the axis.

    Superstructure: a point mass. Boom: a slender rod along its axis. ``slew.inertia``:
    a flat disc on the slew axis (I_zz = I, I_xx = I_yy = I / 2).

    Parameters
    ----------
    model : SlewModel
        The case's model.

    Returns
    -------
    mass : float
    com : list of float
    orientation : list of float
    inertias : list of float
    """
    pose, crane = model.pose, model.crane
    s_r, s_z = crane.superstructure_com
    m_s, m_b = crane.superstructure_mass, pose.mass
    mass = m_s + m_b
    points = np.array([[s_r, 0.0, s_z], [pose.com_r, 0.0, pose.com_z]])
    masses = np.array([m_s, m_b])
    com = masses @ points / mass
    direction = np.array([math.cos(pose.elevation), 0.0, math.sin(pose.elevation)])
    tensor = m_b * pose.length**2 / 12.0 * (np.eye(3) - np.outer(direction, direction))
    tensor += np.diag([0.5, 0.5, 1.0]) * crane.drive.inertia_kg_m2
    for m, p in zip(masses, points):
        r = p - com
        tensor += m * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
    moments, axes = np.linalg.eigh(tensor)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    moments = np.maximum(moments, 1e-9 * moments.max())
    quat = Rotation.from_matrix(axes).as_quat()
    return mass, com.tolist(), quat.tolist(), moments.tolist()
