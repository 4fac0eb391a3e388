"""PyBullet engine: the whole crane as a free multibody on its outrigger pads.

Built from the spec for each case (no URDF): the carrier is the free base, with
one small sphere per outrigger pad as its collision shape, so it rests on point
contacts at the pad centres and can really lift off and tip; the slewing body
(superstructure + boom at the case's elevation) is one link on a vertical revolute
joint; the load is a point-like sphere on a spherical joint at the boom tip, the
rope being the massless link between them.

PyBullet defaults that would falsify the dynamics are switched off: body linear
and angular damping (0.04 by default), joint damping, and the motors on the rope
joint (a spherical joint holds its pose unless its motor force is zeroed). A steady
wind force on the payload is applied every step (``applyExternalForce`` at its centre of
mass). The
slew drive is PyBullet's VELOCITY_CONTROL with ``force = slew.max_torque``: a
velocity constraint whose impulse per step is capped at tau_max dt, i.e. a
torque-limited speed controller as the seed paper uses. With a ramp
(``slew.acceleration``) each step's target moves ramp x dt at most, from the last
target and from the current rate.
"""

from __future__ import annotations

import math
import os
import sys
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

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

__all__ = ["BulletWorld", "open_simulator", "slewing_body_inertia"]


def _import_pybullet() -> Any:
    """pybullet, imported with the process's stderr silenced: its C code prints its build
    date there on import, which is noise in every command's output."""
    sys.stderr.flush()
    saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet

        return pybullet
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


pb = _import_pybullet()

SETTLE_S = 0.25  # s on the pads before the slew starts, drive holding
PAD_FRICTION = 1.0
PAYLOAD_RADIUS_FRACTION = 0.01  # payload sphere radius / rope: 4e-5 relative period shift
SAMPLES_PER_PERIOD = 64  # recorded samples per swing period


class BulletWorld:
    """One PyBullet physics client, rebuilt for every simulation.

    Rebuilding (``resetSimulation`` + ``createMultiBody``) costs a few ms and keeps
    results bit-for-bit deterministic; ``restoreState`` does not. pybullet holds the
    GIL, so run one world per worker process for parallel sweeps.
    """

    def __init__(self, gui: bool = False) -> None:
        self.client = pb.connect(pb.GUI if gui else pb.DIRECT)
        if self.client < 0:
            raise RuntimeError("could not start a PyBullet client")
        self.gui = gui

    def close(self) -> None:
        """Disconnect the PyBullet client."""
        if self.client >= 0 and pb.isConnected(self.client):
            pb.disconnect(self.client)
        self.client = -1

    def __enter__(self) -> "BulletWorld":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- model -------------------------------------------------------------------------

    def build(self, model: SlewModel, start_angle: float) -> int:
        """Create ground and crane for ``model`` with the boom at ``start_angle`` rad;
        returns the crane's body id."""
        c = self.client
        crane = model.crane
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(0, 0, -crane.gravity, physicsClientId=c)
        pb.setTimeStep(model.dt, physicsClientId=c)
        pb.setPhysicsEngineParameter(deterministicOverlappingPairs=1, physicsClientId=c)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self.ground = pb.createMultiBody(0, plane, physicsClientId=c)

        pads = crane.pads
        radius = crane.pad_radius
        pad_shape = pb.createCollisionShapeArray(
            [pb.GEOM_SPHERE] * len(pads),
            radii=[radius] * len(pads),
            collisionFramePositions=[[x, y, radius] for x, y in pads],
            physicsClientId=c,
        )
        carrier_com = crane.carrier_com.tolist()
        slew_mass, slew_com, slew_frame, slew_diag = slewing_body_inertia(model)
        load_r = PAYLOAD_RADIUS_FRACTION * model.rope_length
        body = pb.createMultiBody(
            baseMass=crane.carrier_mass,
            baseCollisionShapeIndex=pad_shape,
            basePosition=[0, 0, 0],
            baseInertialFramePosition=carrier_com,
            linkMasses=[slew_mass, model.load],
            linkCollisionShapeIndices=[-1, -1],
            linkVisualShapeIndices=[-1, -1],
            linkPositions=[[0, 0, 0], [model.pose.tip_r, 0, model.pose.tip_z]],
            linkOrientations=[[0, 0, 0, 1]] * 2,
            linkInertialFramePositions=[slew_com, [0, 0, -model.rope_length]],
            linkInertialFrameOrientations=[slew_frame, [0, 0, 0, 1]],
            linkParentIndices=[0, 1],
            linkJointTypes=[pb.JOINT_REVOLUTE, pb.JOINT_SPHERICAL],
            linkJointAxis=[[0, 0, 1], [0, 0, 1]],
            physicsClientId=c,
        )
        self.body = body
        pb.changeDynamics(
            body, -1, localInertiaDiagonal=list(crane.carrier_inertia), lateralFriction=PAD_FRICTION,
            restitution=0.0, linearDamping=0.0, angularDamping=0.0, physicsClientId=c,
        )
        pb.changeDynamics(self.ground, -1, lateralFriction=PAD_FRICTION, restitution=0.0, physicsClientId=c)
        pb.changeDynamics(
            body, 0, localInertiaDiagonal=slew_diag, linearDamping=0.0, angularDamping=0.0,
            jointDamping=0.0, physicsClientId=c,
        )
        payload_inertia = 0.4 * model.load * load_r**2
        pb.changeDynamics(
            body, 1, localInertiaDiagonal=[payload_inertia] * 3, linearDamping=0.0,
            angularDamping=0.0, jointDamping=0.0, physicsClientId=c,
        )
        pb.resetJointState(body, 0, start_angle, 0.0, physicsClientId=c)
        # the load at rest in the wind: the rope leans outward, a rotation about the boom frame's -y
        half = -0.5 * model.wind_deflection
        pb.resetJointStateMultiDof(body, 1, [0.0, math.sin(half), 0.0, math.cos(half)], physicsClientId=c)
        pb.setJointMotorControlMultiDof(
            body, 1, pb.POSITION_CONTROL, targetPosition=[0, 0, 0, 1], targetVelocity=[0, 0, 0],
            positionGain=0, velocityGain=0, force=[0, 0, 0], physicsClientId=c,
        )
        self.hold(0.0, crane.drive.max_torque_n_m)
        return body

    def hold(self, rate: float, torque: float) -> None:
        """Command the slew drive: target rate (rad/s) with torque limit (N m)."""
        pb.setJointMotorControl2(
            self.body, 0, pb.VELOCITY_CONTROL, targetVelocity=rate, force=torque, physicsClientId=self.client
        )

    def push(self, force: float) -> None:
        """Apply the wind force (N) on the payload for the next step, horizontal and
        radially outward along the boom (PyBullet clears external forces every step)."""
        c = self.client
        angle = pb.getJointState(self.body, 0, physicsClientId=c)[0]
        centre = pb.getLinkState(self.body, 1, physicsClientId=c)[0]
        pb.applyExternalForce(self.body, 1, [force * math.cos(angle), force * math.sin(angle), 0.0], centre,
                              pb.WORLD_FRAME, physicsClientId=c)

    # -- stepping (shared by run() and any closed loop) -------------------------------

    def start(self, model: SlewModel, start_angle: float) -> int:
        """Build the world for ``model`` with the boom at ``start_angle`` rad and let the
        carrier settle on its pads for SETTLE_S, drive holding; returns the body id. Then
        :meth:`step` the slew."""
        body = self.build(model, start_angle)
        self.model = model
        self.target = 0.0
        for _ in range(int(round(SETTLE_S / model.dt))):
            if model.wind_force:
                self.push(model.wind_force)
            pb.stepSimulation(physicsClientId=self.client)
        return body

    def step(self, rate: float) -> None:
        """One physics step with the slew-rate reference ``rate`` (rad/s).

        With the controls' ramp the drive's target moves ramp x dt per step at most from
        the last target, and never more than that from the current rate (a drive that fell
        behind does not catch up faster); the servo lands within 0.02 deg/s of each target.
        """
        c, model = self.client, self.model
        ramp_step = model.ramp * model.dt
        if math.isfinite(ramp_step):
            now = pb.getJointState(self.body, 0, physicsClientId=c)[1]
            rate = self.target + min(max(rate - self.target, -ramp_step), ramp_step)
            rate = min(max(rate, now - ramp_step), now + ramp_step)
        if rate != self.target:
            pb.setJointMotorControl2(self.body, 0, pb.VELOCITY_CONTROL, targetVelocity=rate,
                                     force=model.crane.drive.max_torque_n_m, physicsClientId=c)
            self.target = rate
        if model.wind_force:
            self.push(model.wind_force)
        pb.stepSimulation(physicsClientId=c)

    def ground_reaction(self) -> tuple[float, float, float]:
        """The pad contacts' total vertical force (N) and its moments (N m) about the y and x
        axes as sums of force x position: (F_z, sum F_z x, sum F_z y)."""
        fz = fx = fy = 0.0
        for contact in pb.getContactPoints(self.body, self.ground, -1, -1, physicsClientId=self.client):
            force = contact[9]
            if force > 0.0 and contact[8] <= 0.0:
                fz += force
                fx += force * contact[6][0]
                fy += force * contact[6][1]
        return fz, fx, fy

    def observe(self) -> tuple[float, float, float, tuple[float, float, float], tuple[float, float]]:
        """Slew angle (rad), rate (rad/s), drive torque (N m), rope vector tip -> load (m)
        and the carrier orientation's (qx, qy) quaternion parts."""
        c = self.client
        angle, speed, _, applied = pb.getJointState(self.body, 0, physicsClientId=c)
        payload = pb.getLinkState(self.body, 1, physicsClientId=c)
        _, (qx, qy, _, _) = pb.getBasePositionAndOrientation(self.body, physicsClientId=c)
        load_pos, tip_pos = payload[0], payload[4]
        rope = (load_pos[0] - tip_pos[0], load_pos[1] - tip_pos[1], load_pos[2] - tip_pos[2])
        return angle, speed, applied, rope, (qx, qy)

    # -- one slew ---------------------------------------------------------------------

    def run(self, crane: Crane, case: SlewCase, keep_trace: bool = False) -> SlewResult:
        """Simulate one slew (the world is rebuilt for it)."""
        model = slew_model(crane, case)
        command = build_command(case, model)
        self.start(model, math.radians(case.start_deg))
        n_command = len(command.rate)
        n_total = n_command + int(math.ceil(model.settle_time / model.dt))
        rates = command.rate.tolist() + [0.0] * (n_total - n_command)
        every = record_interval(model)
        rec = np.empty((n_total // every + 1, 12))
        tip_cos = math.cos(math.radians(TIP_TILT_DEG))
        tip_index = None
        n = 0
        fz = fx = fy = 0.0
        steps = 0
        for k in range(n_total):
            self.step(rates[k])
            # the ground reaction of every step, averaged over the sample interval: the contact
            # solver's single-step spikes (up to 0.19 in margin on the lab crane) average out
            z, x, y = self.ground_reaction()
            fz, fx, fy, steps = fz + z, fx + x, fy + y, steps + 1
            if (k + 1) % every and k + 1 < n_total:
                continue
            angle, speed, applied, rope, (qx, qy) = self.observe()
            rec[n] = (k + 1, angle, speed, applied, *rope, qx, qy, fz / steps, fx / steps, fy / steps)
            fz = fx = fy = 0.0
            steps = 0
            n += 1
            if tip_index is None and 1.0 - 2.0 * (qx * qx + qy * qy) < tip_cos:
                tip_index = n - 1
                if case.stop_on_tip:
                    break
        return summarize(
            _trace(rec[:n], model), command, model, case, "pybullet", tip_index, keep_trace
        )


def record_interval(model: SlewModel) -> int:
    """Steps between recorded samples, with or without a kept trace: at least
    SAMPLES_PER_PERIOD per swing period (peak swing and margin minima resolved to
    1 - cos(pi / 64) = 0.12 %). The ground reaction of a sample is the mean over its
    interval."""
    period = 2 * math.pi / model.omega_n
    return max(1, int(period / (SAMPLES_PER_PERIOD * model.dt)))


def _trace(rec: np.ndarray, model: SlewModel) -> Trace:
    time = model.dt * rec[:, 0]
    alpha = rec[:, 1]
    tangential, radial, total = swing_components(rec[:, 4:7], alpha)
    qx, qy = rec[:, 7], rec[:, 8]
    tilt = np.arccos(np.clip(1.0 - 2.0 * (qx**2 + qy**2), -1.0, 1.0))
    fz = rec[:, 9]
    airborne = fz <= 0  # no ground contact at all: margins -1 by convention, the CoP at the origin
    with np.errstate(invalid="ignore", divide="ignore"):
        cop = np.column_stack([rec[:, 10] / fz, rec[:, 11] / fz])
    cop[airborne] = 0.0
    margin = model.crane.polygon.margin(cop)
    margin[airborne] = -1.0
    stability = margin / model.static_margin(alpha)
    stability[airborne] = -1.0
    # anything else that is not finite stays so: summarize refuses it as a diverged simulation
    return Trace(
        time=time, slew_angle=alpha, slew_rate=rec[:, 2], swing_tangential=tangential, swing_radial=radial,
        swing=total, carrier_tilt=tilt, margin_m=margin, stability_margin=stability, drive_torque=rec[:, 3],
        vertical_force=fz, cop=cop,
    )


def slewing_body_inertia(model: SlewModel) -> tuple[float, list[float], list[float], list[float]]:
    """Mass (kg), CoM (m, slewing frame: x along the boom, z up), principal-axes
    orientation (quaternion xyzw) and principal inertias (kg m^2) of superstructure +
    boom of ``model``, consistent with :meth:`crane_advisor.crane.Crane.slewing_inertia` about the axis.

    Superstructure: a point mass. Boom: a slender rod along its axis. ``slew.inertia``:
    a flat disc on the slew axis (I_zz = I, I_xx = I_yy = I / 2).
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


def open_simulator(gui: bool = False) -> BulletWorld:
    """A PyBullet world (a DIRECT client, or the GUI when ``gui``): the engine registry's
    entry point."""
    return BulletWorld(gui=gui)
