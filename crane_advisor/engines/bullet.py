"""PyBullet engine: the whole crane as a free multibody on its outrigger pads.

Built from the spec for each case (no URDF): the carrier is the free base, with
one small sphere per outrigger pad as its collision shape, so it rests on point
contacts at the pad centres and can really lift off and tip; the slewing body
(superstructure + boom at the case's elevation) is one link on a vertical revolute
joint; the load is a point-like sphere on a spherical joint at the boom tip, the
rope being the massless link between them.

PyBullet defaults that would falsify the dynamics are switched off: body linear
and angular damping (0.04 by default), joint damping, and the motors on the rope
joint (a spherical joint holds its pose unless its motor force is zeroed). With a
rigging length (``hoist.rigging_length``) the load is two point-like spheres: the hook
block on the spherical joint at the boom tip, and the payload on a second spherical joint
at the hook, each link a massless rigid rope; both joints are freed the same way. A steady
wind force on the payload is applied every step (``applyExternalForce`` at its centre of
mass).

Hoisting while slewing (``SlewCase.hoist_rate_m_s``, one pendulum only): a spherical joint
cannot change length, so the rope becomes the spherical joint at the tip (on a link of
1e-6 of the load) followed by a prismatic joint along the rope carrying the load, built
only when the rate is not zero (so a fixed rope is the same multibody, bit for bit). The
prismatic joint is a velocity motor, every step at the rate that covers the rest of the
way from its present extension to ``L((k + 1) dt) - L0`` (force cap 1000 load weights, far
above the rope's tension; no damping): the rope follows ``L0 + V t`` within 3e-6 relative
(1.2e-6 measured on the lab crane at -0.06 m/s; a test), and it carries the rope's tension
like the rigid link. Rebuilding the multibody at each length was not chosen: it would lose
the swing's state (PyBullet restores a state only into the same multibody) and cost
milliseconds per step. The link states PyBullet reports are those of the step before, so
the recorded rope lags one step of hoisting. The slew drive is PyBullet's VELOCITY_CONTROL
with ``force = slew.max_torque``: a velocity constraint whose impulse per step is capped
at tau_max dt, i.e. a torque-limited speed controller as the seed paper uses, asked each
step for the rate of the drive's position loop (:mod:`crane_advisor.dynamics.drive_loop`).
With a ramp (``slew.acceleration``) each step's target moves ramp x dt at most, from the
last target and from the current rate. Every step's joint state and ground reaction are
kept for the short events (:mod:`crane_advisor.dynamics.steps`); the trace is sampled. On
elastic ground the pads are soft contacts (:mod:`.springs`).
"""

from __future__ import annotations

import math

import numpy as np

from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.drive_loop import loop_target, speed_cap
from crane_advisor.dynamics.model import SlewModel, record_interval, simulated_steps, slew_model
from crane_advisor.dynamics.outcome import TIP_TILT_DEG
from crane_advisor.dynamics.reference import build_command
from crane_advisor.dynamics.rest_bound import EarlyStop, Swing
from crane_advisor.dynamics.result import SlewResult, summarize
from crane_advisor.engines import REFINE_MARGIN, fall_line, springs
from crane_advisor.engines.pybullet_loader import pb
from crane_advisor.engines.shared import (
    HOIST_LINK_MASS_FRACTION,
    PAD_FRICTION,
    PAYLOAD_RADIUS_FRACTION,
    hanging_at_rest,
    in_carrier_frame,
    record_trace,
    slewing_body_inertia,
)
from crane_advisor.statics.crane import Crane

__all__ = ["BulletWorld", "open_simulator"]


#: The hoist's force limit, in load weights: never reached, so the rope's length is imposed.
HOIST_FORCE_WEIGHTS = 1e3


class BulletWorld:
    """One PyBullet physics client, rebuilt for every simulation.

    Rebuilding (``resetSimulation`` + ``createMultiBody``) costs a few ms and keeps
    results bit-for-bit deterministic; ``restoreState`` does not. pybullet holds the
    GIL, so run one world per worker process for parallel sweeps.

    Parameters
    ----------
    gui : bool
        Open PyBullet's GUI instead of a DIRECT client (needs a display).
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
        returns the crane's body id.

        Parameters
        ----------
        model : SlewModel
            The case's model.
        start_angle : float
            Slew angle, rad.

        Returns
        -------
        int
        """
        c = self.client
        crane = model.crane
        springs.check_resolved(model, "pybullet")
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(*model.gravity, physicsClientId=c)  # out of level: tilted, the pad plane the ground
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
        rest = None if crane.ground is None else springs.rest_pose(model, start_angle)  # where it settles
        slew_mass, slew_com, slew_frame, slew_diag = slewing_body_inertia(model)
        load_r = PAYLOAD_RADIUS_FRACTION * model.rope_length
        tip = [model.pose.tip_r, 0, model.pose.tip_z]
        # slewing body, then the load (with rigging: the hook block, then the payload below it)
        links: list[tuple[float, list[float], list[float], int]] = [
            (slew_mass, [0, 0, 0], slew_com, pb.JOINT_REVOLUTE), (model.load, tip, [0, 0, -model.rope_length],
                                                                  pb.JOINT_SPHERICAL)]
        if model.rigging_length is not None:
            links[1] = (model.hook_mass, tip, [0, 0, -model.rope_length], pb.JOINT_SPHERICAL)
            links.append((model.payload, [0, 0, -model.rope_length], [0, 0, -model.rigging_length],
                          pb.JOINT_SPHERICAL))
        elif model.hoist_rate:  # the rope's direction on the spherical joint, its length on a prismatic one
            links[1] = (HOIST_LINK_MASS_FRACTION * model.load, tip, [0, 0, 0], pb.JOINT_SPHERICAL)
            links.append((model.load, [0, 0, 0], [0, 0, -model.rope_length], pb.JOINT_PRISMATIC))
        body = pb.createMultiBody(
            baseMass=crane.carrier_mass,
            baseCollisionShapeIndex=pad_shape,
            basePosition=[0, 0, 0] if rest is None else [0, 0, -rest[0]],
            baseOrientation=[0, 0, 0, 1] if rest is None else rest[1].as_quat().tolist(),
            baseInertialFramePosition=carrier_com,
            linkMasses=[link[0] for link in links],
            linkCollisionShapeIndices=[-1] * len(links),
            linkVisualShapeIndices=[-1] * len(links),
            linkPositions=[link[1] for link in links],
            linkOrientations=[[0, 0, 0, 1]] * len(links),
            linkInertialFramePositions=[link[2] for link in links],
            linkInertialFrameOrientations=[slew_frame] + [[0, 0, 0, 1]] * (len(links) - 1),
            linkParentIndices=list(range(len(links))),
            linkJointTypes=[link[3] for link in links],
            linkJointAxis=[[0, 0, -1] if link[3] == pb.JOINT_PRISMATIC else [0, 0, 1] for link in links],
            physicsClientId=c,
        )
        self.body = body
        pb.changeDynamics(
            body, -1, localInertiaDiagonal=list(crane.carrier_inertia), lateralFriction=PAD_FRICTION,
            restitution=0.0, linearDamping=0.0, angularDamping=0.0, physicsClientId=c,
        )
        pb.changeDynamics(self.ground, -1, lateralFriction=PAD_FRICTION, restitution=0.0, physicsClientId=c)
        if crane.ground is not None:  # the pads' springs: PyBullet's soft contact, F = k x + c x'
            k = crane.ground.stiffness_n_m
            pb.changeDynamics(body, -1, contactStiffness=k, physicsClientId=c, contactDamping=springs.bullet_damping(
                k, crane.ground.damping_n_s_m(model.total_mass / len(pads)), model.dt))
        pb.changeDynamics(
            body, 0, localInertiaDiagonal=slew_diag, linearDamping=0.0, angularDamping=0.0,
            jointDamping=0.0, physicsClientId=c,
        )
        # the load at rest in the wind leans outward (about the boom frame's -y); a payload further
        leans = [(links[1][0], load_r, model.wind_deflection)]
        if model.hoist_rate:
            pb.changeDynamics(body, 2, localInertiaDiagonal=[0.4 * model.load * load_r**2] * 3, linearDamping=0.0,
                              angularDamping=0.0, jointDamping=0.0, physicsClientId=c)
        if model.rigging_length is not None:
            leans.append((model.payload, PAYLOAD_RADIUS_FRACTION * model.rigging_length,
                          model.payload_wind_deflection - model.wind_deflection))
        pb.resetJointState(body, 0, start_angle, 0.0, physicsClientId=c)
        tilted = None if model.fall_line_deg is None else hanging_at_rest(model, start_angle)
        for joint, (mass, size, lean) in enumerate(leans, start=1):
            payload_inertia = 0.4 * mass * size**2
            pb.changeDynamics(
                body, joint, localInertiaDiagonal=[payload_inertia] * 3, linearDamping=0.0,
                angularDamping=0.0, jointDamping=0.0, physicsClientId=c,
            )
            if tilted is not None:  # out of level: hanging along the tilted gravity
                joint_rest = tilted[joint - 1]
            else:  # plumb below the tip (of a carrier tilted on its springs)
                tilt = None if rest is None or joint > 1 else rest[1]
                joint_rest = springs.plumb(tilt, start_angle, lean).tolist()
            pb.resetJointStateMultiDof(body, joint, joint_rest, physicsClientId=c)
            pb.setJointMotorControlMultiDof(
                body, joint, pb.POSITION_CONTROL, targetPosition=[0, 0, 0, 1], targetVelocity=[0, 0, 0],
                positionGain=0, velocityGain=0, force=[0, 0, 0], physicsClientId=c,
            )
        self.payload_link = len(links) - 1
        self.hoisted = bool(model.hoist_rate)
        self.hold(0.0, model.max_torque)
        return body

    def hold(self, rate: float, torque: float) -> None:
        """Command the slew drive: target rate (rad/s) with torque limit (N m).

        Parameters
        ----------
        rate : float
            rad/s.
        torque : float
            N m.
        """
        pb.setJointMotorControl2(
            self.body, 0, pb.VELOCITY_CONTROL, targetVelocity=rate, force=torque, physicsClientId=self.client
        )

    def push(self, force: float) -> None:
        """Apply the wind force (N) on the payload for the next step, horizontal and
        radially outward along the boom (PyBullet clears external forces every step).

        Parameters
        ----------
        force : float
            N.
        """
        c = self.client
        angle = pb.getJointState(self.body, 0, physicsClientId=c)[0]
        centre = pb.getLinkState(self.body, self.payload_link, physicsClientId=c)[0]
        pb.applyExternalForce(self.body, self.payload_link, [force * math.cos(angle), force * math.sin(angle), 0.0],
                              centre, pb.WORLD_FRAME, physicsClientId=c)

    # -- stepping (shared by run() and any closed loop) -------------------------------

    def start(self, model: SlewModel, start_angle: float) -> int:
        """Build the world for ``model`` with the boom at ``start_angle`` rad and let the
        carrier settle on its pads for :func:`.springs.settle_s`, drive holding; returns the body id. Then
        :meth:`step` the slew.

        Parameters
        ----------
        model : SlewModel
            The case's model.
        start_angle : float
            Slew angle, rad.

        Returns
        -------
        int
        """
        body = self.build(model, start_angle)
        self.model = model
        self.ramp_step = model.ramp * model.dt  # rad/s per step (inf: no ramp)
        self.torque = model.max_torque
        self.target = 0.0
        self.steps = 0
        for _ in range(int(round(springs.settle_s(model) / model.dt))):
            if model.wind_force:
                self.push(model.wind_force)
            self.hoist(0.0)
            pb.stepSimulation(physicsClientId=self.client)
        self.joint = self._joint_state()
        # the drive's position loop (crane_advisor.dynamics.drive_loop): its reference angle and settings
        self.angle_ref = start_angle
        self.gain = model.position_gain
        self.cap = math.radians(model.crane.drive.max_speed_deg_s)
        return body

    def _joint_state(self) -> tuple[float, float, float]:
        """The slew joint's angle (rad), rate (rad/s) and the drive's torque over the last step (N m)."""
        angle, rate, _, torque = pb.getJointState(self.body, 0, physicsClientId=self.client)
        return angle, rate, torque

    def hoist(self, time: float) -> None:
        """Drive the prismatic rope joint (built while hoisting only) to the rope's length at
        ``time`` s from the slew's start, landing there at the end of this step: a velocity
        motor (the strongest :data:`HOIST_FORCE_WEIGHTS` x the load's weight) at the rate
        that covers the step's change of length, from the joint's present extension.

        Parameters
        ----------
        time : float
            s, from the slew's start.
        """
        if not self.hoisted:
            return
        model, c = self.model, self.client
        extension = pb.getJointState(self.body, 2, physicsClientId=c)[0]
        target = float(model.rope_at(time)) - model.rope_length
        pb.setJointMotorControl2(self.body, 2, pb.VELOCITY_CONTROL, targetVelocity=(target - extension) / model.dt,
                                 force=HOIST_FORCE_WEIGHTS * model.load * model.crane.gravity, physicsClientId=c)

    def step(self, rate: float) -> None:
        """One physics step with the slew-rate reference ``rate`` (rad/s).

        The drive's position loop (:mod:`crane_advisor.dynamics.drive_loop`) sets the step's
        target from the reference and the angle error, its reference angle moving on by
        ``rate`` x dt; with the controls' ramp the target moves ramp x dt per step at most
        from the last target, and never more than that from the current rate (a drive that
        fell behind does not catch up faster); the servo lands within 0.02 deg/s of each
        target. :attr:`joint` is the slew joint's state after the step.

        Parameters
        ----------
        rate : float
            rad/s.
        """
        c, model = self.client, self.model
        angle, now, _ = self.joint
        target = loop_target(rate, self.angle_ref, angle, self.gain, self.cap)
        self.angle_ref += rate * model.dt
        ramp_step = self.ramp_step
        if ramp_step != math.inf:
            target = self.target + min(max(target - self.target, -ramp_step), ramp_step)
            target = min(max(target, now - ramp_step), now + ramp_step)
        if target != self.target:
            pb.setJointMotorControl2(self.body, 0, pb.VELOCITY_CONTROL, targetVelocity=target, force=self.torque,
                                     physicsClientId=c)
            self.target = target
        if model.wind_force:
            self.push(model.wind_force)
        self.steps += 1
        if self.hoisted:
            self.hoist(self.steps * model.dt)
        pb.stepSimulation(physicsClientId=c)
        self.joint = self._joint_state()

    def ground_reaction(self) -> tuple[float, float, float]:
        """The pad contacts' total vertical force (N) and its moments (N m) about the y and x
        axes as sums of force x position: (F_z, sum F_z x, sum F_z y); out of level with the
        contacts in the carrier's frame (:func:`~crane_advisor.engines.shared.in_carrier_frame`).

        Returns
        -------
        (float, float, float)
        """
        fz = fx = fy = 0.0
        base = None if self.model.fall_line_deg is None else pb.getBasePositionAndOrientation(self.body,
                                                                                             physicsClientId=self.client)
        for contact in pb.getContactPoints(self.body, self.ground, -1, -1, physicsClientId=self.client):
            force = contact[9]
            if force > 0.0 and contact[8] <= 0.0:
                position = contact[6] if base is None else in_carrier_frame(
                    contact[6], base[0], pb.getMatrixFromQuaternion(base[1]), self.model)
                fz += force
                fx += force * position[0]
                fy += force * position[1]
        return fz, fx, fy

    def observe(self) -> tuple[float, float, float, tuple[float, float, float], tuple[float, float]]:
        """Slew angle (rad), rate (rad/s), drive torque (N m), rope vector tip -> load (m;
        with rigging, tip -> hook) and the carrier orientation's (qx, qy) quaternion parts.

        Returns
        -------
        angle, rate, torque : float
        rope : (float, float, float)
        quaternion : (float, float)
        """
        angle, speed, applied = self.joint
        _, (qx, qy, _, _) = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return angle, speed, applied, self.link_vector(1, 2 if self.hoisted else 1), (qx, qy)

    def link_vector(self, link: int, end_link: int | None = None) -> tuple[float, float, float]:
        """From the joint of ``link`` to the centre of mass of ``end_link`` (default: the same
        link), m: the rope (1; while hoisting, to the load on the prismatic link 2) or the
        rigging (2).

        Parameters
        ----------
        link : int
            The link whose joint the vector starts at.
        end_link : int, optional
            The link whose centre of mass it ends at.

        Returns
        -------
        (float, float, float)
        """
        joint = pb.getLinkState(self.body, link, physicsClientId=self.client)[4]
        end = pb.getLinkState(self.body, link if end_link is None else end_link, physicsClientId=self.client)[0]
        return end[0] - joint[0], end[1] - joint[1], end[2] - joint[2]

    # -- one slew ---------------------------------------------------------------------

    def run(self, crane: Crane, case: SlewCase, keep_trace: bool = False) -> SlewResult:
        """Simulate one slew (the world is rebuilt for it).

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
        model = slew_model(crane, case, fall_line(crane, case))
        command = build_command(case, model)
        self.start(model, math.radians(case.start_deg))
        self.cap = speed_cap(self.cap, command.peak_rate, command.kind)
        n_command = len(command.rate)
        n_total = simulated_steps(command, model)
        rates = command.rate.tolist() + [0.0] * (n_total - n_command)
        every = record_interval(model, n_total)
        double = model.rigging_length is not None
        rec = np.empty((n_total // every + 1, 18 if double else 15))
        per_step = np.empty((n_total, 6))  # every step's joint state and ground reaction
        tip_cos = math.cos(math.radians(TIP_TILT_DEG))
        tip_index = None
        early = EarlyStop(model, case, command, max(case.thresholds) + REFINE_MARGIN, n_total)
        hanging = 2 if self.hoisted else 1  # the link of the load (with rigging: of the hook block)
        n = 0
        for k in range(n_total):
            self.step(rates[k])
            reaction = self.ground_reaction()
            per_step[k] = (*self.joint, *reaction)
            if (k + 1) % every and k + 1 < n_total:
                continue
            angle, speed, applied, rope, (qx, qy) = self.observe()
            if crane.ground is not None:  # the rocking beyond the springs, as a rotation about x
                pose = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
                qx, qy = math.sin(0.5 * springs.rocking_tilt(model, springs.pad_heights(crane, *pose))), 0.0
            position = pb.getLinkState(self.body, hanging, physicsClientId=self.client)[0]
            row = (k + 1, angle, speed, applied, *rope, qx, qy, *reaction, *position)
            rec[n] = (*row, *self.link_vector(2)) if double else row
            n += 1
            if tip_index is None and 1.0 - 2.0 * (qx * qx + qy * qy) < tip_cos:
                tip_index = n - 1
                if case.stop_on_tip:
                    break
            if tip_index is None and early.decided(k + 1, angle, speed, reaction, self.swing):
                trace, steps = record_trace(rec[:n], per_step[:k + 1], model)
                result = summarize(trace, steps, command, model, case, "pybullet", None, keep_trace)
                return early.apply(result, (k + 1) * model.dt)
        trace, steps = record_trace(rec[:n], per_step[:k + 1], model)
        return summarize(trace, steps, command, model, case, "pybullet", tip_index, keep_trace)

    def swing(self) -> Swing:
        """The load's swing relative to the boom tip (one pendulum on a fixed rope): its
        energy (kinetic, of its velocity relative to the tip, plus ``m g`` times its height
        above the lowest point of its rope circle), horizontal offset and velocity.

        Returns
        -------
        Swing
        """
        c, body, model = self.client, self.body, self.model
        boom = pb.getLinkState(body, 0, computeLinkVelocity=1, physicsClientId=c)
        load = pb.getLinkState(body, 1, computeLinkVelocity=1, physicsClientId=c)
        tip = np.asarray(load[4])
        relative = np.asarray(load[6]) - np.asarray(boom[6]) - np.cross(boom[7], tip - np.asarray(boom[0]))
        offset = np.asarray(load[0]) - tip
        energy = 0.5 * model.load * float(relative @ relative) + model.load * model.crane.gravity * (
            float(offset[2]) + model.rope_length)
        return Swing(energy, (float(offset[0]), float(offset[1])), (float(relative[0]), float(relative[1])))


def open_simulator(gui: bool = False) -> BulletWorld:
    """A PyBullet world (a DIRECT client, or the GUI when ``gui``): the engine registry's
    entry point.

    Parameters
    ----------
    gui : bool
        Open the GUI.

    Returns
    -------
    BulletWorld
    """
    return BulletWorld(gui=gui)
