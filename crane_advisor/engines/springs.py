"""The pads' springs of elastic ground (:mod:`crane_advisor.statics.subgrade`) in the whole-crane
engines (PyBullet, MuJoCo): the step they need, where the carrier starts and how long it
settles on them, the pads' heights and the carrier's rocking beyond the springs.

PyBullet's pads are its soft contacts (``changeDynamics(contactStiffness=k, contactDamping=c)``
on the carrier, the damping less its implicit spring's own: :func:`bullet_damping`), MuJoCo's
a direct ``solref`` (:meth:`.mujoco.MujocoWorld._springs`); in both the pads' forces at rest
are the closed form's of a rigid carrier on linear springs with its weights' P-delta within
0.06 % of the mean pad force (tests/test_elastic_ground.py). The carrier starts at its pose at
rest (:func:`rest_pose`) and settles longer (:func:`settle_s`); its recorded tilt is its
rocking about a tipping line beyond the springs (:func:`rocking_tilt`), what the reduced-order
engine's tilt is, not the springs' own settlement and tilt.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from crane_advisor.core.errors import InputError
from crane_advisor.dynamics.model import SlewModel
from crane_advisor.engines.shared import SETTLE_S
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.subgrade import DAMPING_RATIO

__all__ = ["SPRING_STEP_LIMIT", "check_resolved", "rest_pose", "plumb", "settle_s", "pad_heights",
           "rocking_tilt", "bullet_damping"]


#: The largest ``omega dt`` of the carrier's bounce on its pads' springs the whole-crane engines
#: take: up to 1.07 both kept the lab crane's pad forces at rest within 0.06 % of the closed
#: form; at 1.28 MuJoCo's explicit contact diverged (tests/test_elastic_ground.py).
SPRING_STEP_LIMIT = 1.0


def _bounce(model: SlewModel) -> float:
    """The carrier's bounce on its pads' springs, ``sqrt(sum k / M)``, rad/s."""
    crane = model.crane
    assert crane.ground is not None
    mass = crane.carrier_mass + crane.superstructure_mass + model.pose.mass + model.load
    return math.sqrt(len(crane.pads) * crane.ground.stiffness_n_m / mass)


def bullet_damping(stiffness: float, damping: float, dt: float) -> float:
    """PyBullet's ``contactDamping`` (N s/m) for a pad's spring ``stiffness`` (N/m) and damper
    ``damping`` (N s/m) at the step ``dt`` (s): its soft contact is implicit in the spring, the
    force at the step's end ``-k x_(n+1) = -k x_n - k dt v_(n+1)``, which adds ``k dt`` of
    damping (``omega dt / 2`` of critical; a 10 kg body on a 10 kN/m contact at 1/240 s damped
    at 0.164 of critical for the 0.1 asked), so it is given ``c - k dt`` (measured: 0.0993).
    Where that is not positive (``omega dt`` above twice the damping ratio) the least PyBullet
    takes, 1e-3 ``c``: the springs then damp at ``k dt``, more than asked.

    Parameters
    ----------
    stiffness : float
        k, N/m.
    damping : float
        c, N s/m.
    dt : float
        s.

    Returns
    -------
    float
        N s/m.

    Examples
    --------
    >>> bullet_damping(1e4, 200.0, 1e-2), bullet_damping(1e4, 50.0, 1e-2)
    (100.0, 0.05)
    """
    return max(damping - stiffness * dt, 1e-3 * damping)


def check_resolved(model: SlewModel, engine: str) -> None:
    """Refuse elastic ground whose springs the time step cannot follow in ``engine`` (a
    whole-crane engine integrates them): ``omega dt`` above :data:`SPRING_STEP_LIMIT`.

    Parameters
    ----------
    model : SlewModel
        The slew's model (its crane's ground and its time step).
    engine : str
        The engine's name, for the message.

    Raises
    ------
    InputError
        Naming ``--ground``, the bounce's frequency and the step it needs.
    """
    if model.crane.ground is None:
        return
    omega = _bounce(model)
    if omega * model.dt > SPRING_STEP_LIMIT:
        raise InputError(
            f"--ground: the pads' springs ({model.crane.ground.stiffness_n_m / 1e6:.4g} MN/m each) bounce at "
            f"{omega / (2 * math.pi):.3g} Hz, too fast for the {engine} engine's step of {model.dt * 1e3:.4g} ms; "
            f"give --dt {SPRING_STEP_LIMIT / omega * 1e3:.3g} ms or less, or use rigid ground (their stiff limit) "
            "or the pendulum engine (its carrier's springs in substeps)")


def rest_pose(model: SlewModel, alpha: float) -> tuple[float, Rotation]:
    """The carrier's pose at rest on its pads' springs with the boom at ``alpha`` (rad) and the
    load hanging plumb below the tip: its sinking w (m) at the slew axis and its tilt, the
    closed form of a rigid carrier on linear springs with its weights' P-delta
    (``sum k delta_i = W``, ``sum k delta_i r_i = W c + s sum W_j z_j``, ``delta_i = w + s.r_i``,
    the load at the tip's height; a pad that would pull lifted), so that the whole-crane
    engines start where they settle: started level, the AT-60 on soft clay rocked as it settled
    and set its 9 t load swinging, which lifted two pads before any slew.

    Parameters
    ----------
    model : SlewModel
        The slew's model, its crane on elastic ground.
    alpha : float
        Slew angle, rad.

    Returns
    -------
    w : float
        m, down.
    tilt : scipy.spatial.transform.Rotation
        The carrier's rotation (the pad plane falls by s.r).
    """
    crane = model.crane
    assert crane.ground is not None
    masses, positions = crane.fixed_masses(model.pose, alpha)
    g = crane.gravity
    weight = (float(masses.sum()) + model.load) * g
    lever = g * (float(masses @ positions[:, 2]) + model.load * model.pose.tip_z)
    cog = model.static_cog(np.array(alpha))
    pads, k = crane.pads, crane.ground.stiffness_n_m
    pushing = np.ones(len(pads), dtype=bool)
    for _ in range(len(pads) - 2):
        x, y = pads[pushing, 0], pads[pushing, 1]
        matrix = k * np.array([[len(x), x.sum(), y.sum()], [x.sum(), (x * x).sum(), (x * y).sum()],
                               [y.sum(), (x * y).sum(), (y * y).sum()]]) - lever * np.diag([0.0, 1.0, 1.0])
        w, sx, sy = np.linalg.solve(matrix, [weight, weight * cog[0], weight * cog[1]])
        settle = w + sx * pads[:, 0] + sy * pads[:, 1]
        if not (settle[pushing] < 0).any():
            break
        pushing[np.flatnonzero(pushing)[np.argmin(settle[pushing])]] = False
    return float(w), Rotation.from_rotvec([-sy, sx, 0.0])


def plumb(tilt: Rotation | None, alpha: float, lean: float) -> np.ndarray:
    """The rope joint's rotation (quaternion x, y, z, w, in the slewing body's frame, the boom at
    ``alpha`` rad on a carrier tilted by ``tilt``; None: level) that hangs the rope leaning
    ``lean`` rad outward in the wind (about the boom frame's -y) as on a level carrier: the tilt
    undone in the slewing frame, ``R_z(alpha)^-1 tilt^-1 R_z(alpha) R_y(-lean)``.

    Parameters
    ----------
    tilt : scipy.spatial.transform.Rotation or None
        The carrier's tilt (None: level).
    alpha : float
        Slew angle, rad.
    lean : float
        The rope's lean outward in the wind, rad.

    Returns
    -------
    numpy.ndarray
        (4,) quaternion x, y, z, w.
    """
    half = -0.5 * lean
    level = np.array([0.0, math.sin(half), 0.0, math.cos(half)])  # as the engines always built it
    if tilt is None:
        return level
    slew = Rotation.from_rotvec([0.0, 0.0, alpha])
    return np.asarray((slew.inv() * tilt.inv() * slew * Rotation.from_quat(level)).as_quat())


def settle_s(model: SlewModel) -> float:
    """How long the whole-crane engines let the crane settle before a slew, s: :data:`SETTLE_S`
    on rigid ground; on the pads' springs (:mod:`crane_advisor.statics.subgrade`) that plus five
    time constants ``1 / (zeta omega)`` of the carrier's bounce on them, ``omega = sqrt(sum k /
    M)`` (its amplitude down to e^-5 = 0.7 %), ``zeta`` the springs' damping ratio.

    Parameters
    ----------
    model : SlewModel
        The slew's model.

    Returns
    -------
    float
        s.
    """
    if model.crane.ground is None:
        return SETTLE_S
    return SETTLE_S + 5.0 / (DAMPING_RATIO * _bounce(model))


def pad_heights(crane: Crane, position: tuple[float, float, float],
                orientation: tuple[float, float, float, float]) -> np.ndarray:
    """The pads' lowest points' heights above the ground (m; below 0: pressed in) of ``crane``'s
    carrier with its centre of mass at ``position`` (m) and its ``orientation`` (quaternion
    x, y, z, w): each pad sphere's centre (x, y, radius) of the carrier's frame, less its radius.

    Parameters
    ----------
    crane : Crane
        The crane (its pads and their radius).
    position : tuple of float
        The carrier's centre of mass, m.
    orientation : tuple of float
        The carrier's orientation, quaternion x, y, z, w.

    Returns
    -------
    numpy.ndarray
        (n,) m.
    """
    rotation = Rotation.from_quat(orientation).as_matrix()
    radius = crane.pad_radius
    local = np.column_stack([crane.pads, np.full(len(crane.pads), radius)]) - crane.carrier_com
    return position[2] + local @ rotation[2] - radius


def rocking_tilt(model: SlewModel, pad_bottoms: np.ndarray) -> float:
    """The carrier's rocking on elastic ground (rad): its rotation about a tipping line with
    every pad off that line clear of the ground, the smallest ``h_i / d_i`` of those pads (``h_i``
    a pad's height above the ground, ``d_i`` its distance from the line), the largest over the
    lines. The springs' own settlement and tilt are not rocking: while any pad off a line
    touches the ground (on three pads, a fourth lifted by the springs' tilt) the rotation about
    it is 0. What the reduced-order engine's tilt is (its rotation about the tipping line once a
    side lifted) and what the tip-over threshold reads.

    Parameters
    ----------
    model : SlewModel
        The slew's model (its support polygon).
    pad_bottoms : numpy.ndarray
        (n,) the pads' lowest points' heights, m (below 0: pressed into the ground).

    Returns
    -------
    float
        rad.
    """
    polygon = model.crane.polygon
    distances = polygon.offsets[:, None] - polygon.normals @ model.crane.pads.T  # (lines, pads)
    off_line = distances > 1e-9 * (1.0 + np.abs(polygon.offsets).max())
    ratios = np.where(off_line, np.maximum(pad_bottoms, 0.0) / np.where(off_line, distances, 1.0), np.inf)
    return float(ratios.min(axis=1).max())
