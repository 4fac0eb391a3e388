"""MuJoCo engine: the whole crane as a free multibody on its outrigger pads, a third
model written separately from the PyBullet one to check it.

Built from the spec for each case (an MJCF text, no files): the carrier is a free body
whose only geoms are one small sphere per outrigger pad, resting on a ground plane, so
it stands on point contacts at the pad centres and can really lift off and tip (on
elastic ground it heaves, rolls and pitches on frictionless spring contacts, held horizontally
and in yaw where its pads' friction holds it); the
slewing body (superstructure + boom at the case's elevation, the mass, CoM and inertia
tensor of :func:`.bodies.slewing_body_inertia`) is a child body on a hinge about z; the
load is a point-like body (a sphere's inertia, radius 1 % of the rope) on a ball joint
at the boom tip, the rope being the massless rigid link between them; with a rigging
length (``hoist.rigging_length``) that body is the hook block, and the payload (its
sphere's radius 1 % of the rigging) hangs from it on a second ball joint, the rigging
the massless rigid link below the hook. No joint, body or
actuator damping anywhere (MuJoCo has none by default and none is set); semi-implicit
Euler at the spec's time step, as PyBullet.

Contacts (the settings that make pad reactions right; MuJoCo's contacts are soft, its
reference acceleration ``-b v - k r`` on the penetration r, with ``b = 2 / tc`` and
``k = 1 / (tc zeta)^2``, blended with the free motion by the impedance d):

* ``solimp = (0.9999, 0.9999, ...)``: a constant impedance d close to 1. At rest a pad
  sinks ``(1 - d)/d`` times the reference's static deflection (:func:`rest_penetration`;
  a standing lab crane sinks 0.9 um, the AT-60 3.4 um, against the 2 mm and 31 mm a
  far pad rises at the tip threshold),
  and a constant d makes every pad a linear spring of one stiffness (MuJoCo regularises
  with one approximate inverse mass per body pair, the same for all the carrier's pads):
  the pads share the weight as :func:`crane_advisor.statics.stability.pad_reactions` assumes
  (equal-stiffness pads on a rigid carrier; 1.5e-6 of the weight apart, a test), and
  the centre of pressure is the static CoG to 5e-7 m;
* ``solref = (2 dt_spec, 5)``: twice the spec's time step (or the case's, where coarser):
  the shortest time constant MuJoCo accepts without disabling its safety clamp (2 dt) at
  the spec's step, and the same contact when a verdict near its threshold is refined at a
  quarter of the step (at 2 x the finer step the stiffer contact let a lightly loaded pad
  leave the ground for one step: a false lift-off at 1/2, 1/4 and 1/8 of the lab crane's
  step at 20 deg/s, where the other engines keep the centre of pressure 0.6 mm from the
  line; with the spec's time constant 0.647-0.649 mm at every step), overdamped 5 times.
  Critically damped (1), the nanometre settling of a lightly loaded pad after a step in
  drive torque overshoots, and the pad leaves the ground for one step: a false lift-off
  (stability margin 0) on 2 of 4 near-limit slews tried, where PyBullet and the
  reduced-order engine stay at 0.33-0.40; at 3 one remained, at 5 and 7 none, with the
  margins within 0.002 of the reduced-order engine's. A landing pad does not bounce;
* elliptic friction cones, coefficient 1 (PyBullet's pads), sliding only (condim 3),
  Newton solver to a 1e-10 tolerance;
* the pads start pressed in by half :func:`rest_penetration`, about where they settle:
  started on the surface, contacts are not active in the first step, and that step of
  free fall sets a load in the wind swinging by 0.005 deg.

The slew drive is a torque motor whose control is computed every step from the law of
PyBullet's VELOCITY_CONTROL (and of the reduced-order engine): the torque that brings
the slew rate to the rate the drive's position loop asks for
(:mod:`crane_advisor.dynamics.drive_loop`) in this step, capped at ``slew.max_torque``. MuJoCo
is asked for it: after the step's positions and velocities (``mj_step1``), the slew
joint's acceleration is evaluated at zero torque and at the cap (``mj_forwardSkip``
from the velocity stage, so the rope's reaction, the load's coupling and the carrier's
contacts are all in it), the torque is interpolated between the two (the response is
linear in the torque to the solver's tolerance: unclamped, the rate after the step is
the commanded one to 3e-7 rad/s), clipped to the cap and applied (``mj_step2``). With a ramp (``slew.acceleration``) the
step's target is the commanded rate limited to the current rate +- ramp x dt, as in
the other engines. A
``velocity`` actuator with a ``forcerange`` was not chosen: a gain kv closes only
``kv dt / (J + kv dt)`` of the rate error per step under the implicit integrators (and
explicit Euler is unstable for ``kv dt > 2 J``), so it meets the law only in the limit
of infinite gain, and J, the inertia the drive meets, is not a constant (the swinging
load, the carrier on its pads).

A steady wind force on the payload (horizontal, radially outward along the boom's
current slew angle) is set every step in ``xfrc_applied`` at the payload's centre of mass;
the load starts at rest leaning ``atan(F / (m g))`` outward (with rigging: the rope so,
with m hook block and payload, and the rigging ``atan(F / (m_p g))``). Before the slew the crane
stands :data:`.bullet.SETTLE_S` on its pads with the drive holding. The trace is
recorded as PyBullet's (:func:`crane_advisor.dynamics.model.record_interval` steps per sample),
every step's joint state and ground reaction (from the pad contacts' normal forces) kept for
the short events (:mod:`crane_advisor.dynamics.steps`), and summarised by
:func:`crane_advisor.dynamics.result.summarize`, the tip-over at
:data:`crane_advisor.dynamics.outcome.TIP_TILT_DEG` of carrier tilt.

Hoisting while slewing (``SlewCase.hoist_rate_m_s``, one pendulum only; built only when
the rate is not zero): the ball joint at the tip carries a point body of 1e-6 of the load,
and below it the load hangs on a slide joint along the rope, driven by a force motor.
The hoist's force is solved for every step with the drive's torque, from the same linear
response (three ``mj_forwardSkip`` evaluations: zero controls, the torque cap, one load
weight of hoist force), so that the slide lands on ``L((k + 1) dt) - L0`` at the end of
the step and the drive's rate law holds; where the drive's torque is clipped, the force is
solved for again. The rope follows ``L0 + V t`` to 1e-9 relative (a test). A ``position``
actuator or a joint equality constraint was not chosen: both are springs (a gain, or a
``solref`` time constant) that lag a moving target by about ``V x time constant`` (1 mm on
the lab crane at 0.06 m/s with MuJoCo's safe minimum 2 dt), and an equality's velocity
residual is not relative to the moving target.

``mujoco`` is an optional dependency (``pip install crane-advisor[mujoco]``), imported
only when a simulator is opened.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from crane_advisor.core.errors import InputError
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.drive_loop import loop_target, speed_cap
from crane_advisor.dynamics.model import SlewModel, record_interval, simulated_steps, slew_model
from crane_advisor.dynamics.outcome import TIP_TILT_DEG
from crane_advisor.dynamics.reference import build_command
from crane_advisor.dynamics.rest_bound import EarlyStop, Swing
from crane_advisor.dynamics.result import SlewResult, summarize
from crane_advisor.engines import REFINE_MARGIN, fall_line, springs
from crane_advisor.engines.mujoco_model import crane_mjcf, import_mujoco, rest_penetration
from crane_advisor.engines.shared import hanging_at_rest, record_trace
from crane_advisor.statics.crane import Crane

__all__ = ["MujocoWorld", "open_simulator"]


#: The pads' contacts' impedance d on elastic ground (:meth:`MujocoWorld._springs`): small,
#: so that the contact is a spring and damper.
SPRING_IMPEDANCE = 1e-3



class MujocoWorld:
    """The MuJoCo engine as a :class:`~crane_advisor.engines.Simulator`: the model is
    compiled anew for every simulation (a few ms), so runs are deterministic and
    independent."""

    def __init__(self) -> None:
        self.mj = import_mujoco()
        self.model: Any = None
        self.data: Any = None
        self._force = np.zeros(6)

    def close(self) -> None:
        """Drop the compiled model and its data."""
        self.model = self.data = None

    def __enter__(self) -> "MujocoWorld":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def build(self, model: SlewModel, start_angle: float) -> None:
        """Compile the crane of ``model`` with the boom at ``start_angle`` rad and the load
        at rest in its wind-deflected equilibrium (``self.model``, ``self.data``).

        Parameters
        ----------
        model : SlewModel
            The case's rigid-body model.
        start_angle : float
            Slew angle, rad.
        """
        mj = self.mj
        springs.check_resolved(model, "mujoco")
        m = mj.MjModel.from_xml_string(crane_mjcf(model))
        d = mj.MjData(m)
        self.model, self.data = m, d
        self.slew_q = int(m.jnt_qposadr[m.joint("slew").id])
        self.slew_v = int(m.jnt_dofadr[m.joint("slew").id])
        self.tip_body = int(m.body("load").id)  # its frame is at the boom tip
        # the load's body, and the hoist's slide joint (-1: a fixed rope)
        self.hoist = int(m.joint("hoist").id) if model.hoist_rate else -1
        self.load_body = int(m.body("hoisted").id) if self.hoist >= 0 else self.tip_body
        self.hoist_unit = model.load * model.crane.gravity  # N, the hoist force of the linear response
        # the body the wind acts on, and the rigging's joint (-1: no rigging)
        self.rigging = int(m.joint("rigging").id) if model.rigging_length is not None else -1
        self.payload_body = int(m.body("payload").id) if self.rigging >= 0 else self.load_body
        # the pads start pressed into the ground by about their penetration at rest (see
        # rest_penetration): starting on the surface, MuJoCo's contacts are not active in
        # the first step, and that one step of free fall would set the load swinging in a wind
        d.qpos[2] = -0.5 * rest_penetration(model)
        rest = None
        if model.crane.ground is not None:  # the carrier where it settles on its springs
            self._springs(model)
            rest = springs.rest_pose(model, start_angle)
            roll, pitch, _ = rest[1].as_euler("XYZ")  # the carrier's hinges: about x, then y
            d.qpos[:3] = (-rest[0], roll, pitch)
        d.qpos[self.slew_q] = start_angle
        # the load at rest in the wind: the rope leans outward, a rotation about the boom frame's -y
        half = -0.5 * model.wind_deflection
        rope_q = int(m.jnt_qposadr[m.joint("rope").id])
        d.qpos[rope_q: rope_q + 4] = (math.cos(half), 0.0, math.sin(half), 0.0)
        if rest is not None:  # plumb below the tilted carrier's tip
            x, y, z, w = springs.plumb(rest[1], start_angle, model.wind_deflection)
            d.qpos[rope_q: rope_q + 4] = (w, x, y, z)
        if self.rigging >= 0:  # the rigging leans further, relative to the rope
            half = -0.5 * (model.payload_wind_deflection - model.wind_deflection)
            rigging_q = int(m.jnt_qposadr[self.rigging])
            d.qpos[rigging_q: rigging_q + 4] = (math.cos(half), 0.0, math.sin(half), 0.0)
        if model.fall_line_deg is not None:  # out of level: hanging along the tilted gravity (and the wind)
            for joint, (x, y, z, w) in zip(("rope", "rigging"), hanging_at_rest(model, start_angle)):
                address = int(m.jnt_qposadr[m.joint(joint).id])
                d.qpos[address: address + 4] = (w, x, y, z)
        mj.mj_forward(m, d)

    def step(self, rate: float, torque_max: float, wind: float, extension: float = 0.0) -> float:
        """One time step with the drive commanded to ``rate`` rad/s, its torque capped at
        ``torque_max`` N m, and ``wind`` N on the load; returns the drive torque applied.

        While hoisting, the hoist's force is solved for with the drive's torque (the
        response is linear in both) so that the slide joint ends the step at ``extension``
        (semi-implicit Euler: its velocity becomes the step's change over dt), the drive's
        law unchanged; the drive's torque clipped, the force is solved for again.

        Parameters
        ----------
        rate : float
            Commanded slew rate, rad/s.
        torque_max : float
            Drive torque limit, N m.
        wind : float
            Wind force on the payload, N, radially outward.
        extension : float
            While hoisting: the rope's length at the step's end less its initial length, m.

        Returns
        -------
        float
            The drive torque of this step, N m.
        """
        mj, m, d = self.mj, self.model, self.data
        if wind:
            angle = d.qpos[self.slew_q]
            d.xfrc_applied[self.payload_body, 0] = wind * math.cos(angle)
            d.xfrc_applied[self.payload_body, 1] = wind * math.sin(angle)
        mj.mj_step1(m, d)
        if self.hoist >= 0:
            return self._step_hoisting(rate, torque_max, extension)
        v = self.slew_v
        d.ctrl[0] = 0.0
        mj.mj_forwardSkip(m, d, mj.mjtStage.mjSTAGE_VEL, 0)
        free = d.qacc[v]
        d.ctrl[0] = torque_max
        mj.mj_forwardSkip(m, d, mj.mjtStage.mjSTAGE_VEL, 0)
        per_torque = (d.qacc[v] - free) / torque_max
        needed = ((rate - d.qvel[v]) / m.opt.timestep - free) / per_torque
        torque = min(max(needed, -torque_max), torque_max)
        d.ctrl[0] = torque
        mj.mj_step2(m, d)
        return torque

    def _step_hoisting(self, rate: float, torque_max: float, extension: float) -> float:
        """The rest of :meth:`step` (after ``mj_step1``) with the hoist's slide joint: the
        slew and slide accelerations at zero controls, at the torque cap and at one load
        weight of hoist force (``hoist_unit``) give the 2 x 2 linear response; solved for both targets."""
        mj, m, d = self.mj, self.model, self.data
        dt = m.opt.timestep
        dofs = [self.slew_v, int(m.jnt_dofadr[self.hoist])]
        slide = int(m.jnt_qposadr[self.hoist])
        unit = [torque_max, self.hoist_unit]
        response = np.empty((2, 2))
        d.ctrl[:] = 0.0
        mj.mj_forwardSkip(m, d, mj.mjtStage.mjSTAGE_VEL, 0)
        free = d.qacc[dofs].copy()
        for i in range(2):
            d.ctrl[:] = 0.0
            d.ctrl[i] = unit[i]
            mj.mj_forwardSkip(m, d, mj.mjtStage.mjSTAGE_VEL, 0)
            response[:, i] = (d.qacc[dofs] - free) / unit[i]
        wanted = np.array([(rate - d.qvel[dofs[0]]) / dt,
                           ((extension - d.qpos[slide]) / dt - d.qvel[dofs[1]]) / dt]) - free
        torque, force = np.linalg.solve(response, wanted)
        if abs(torque) > torque_max:
            torque = math.copysign(torque_max, torque)
            force = (wanted[1] - response[1, 0] * torque) / response[1, 1]
        d.ctrl[:] = (torque, force)
        mj.mj_step2(m, d)
        return float(torque)

    def _springs(self, model: SlewModel) -> None:
        """Make the pads' contacts the elastic ground's springs (:mod:`crane_advisor.statics.subgrade`).

        A negative ``solref = (-K, -B)`` is MuJoCo's direct stiffness and damping of a contact's
        reference acceleration; with the impedance d and the contact's approximate inverse mass
        ``a`` (the carrier's translational ``body_invweight0``, the ground's being 0) the contact
        pushes ``(K r + B r') / ((1 - d) a)`` at a penetration r. So ``K = k (1 - d) a`` and
        ``B = c (1 - d) a`` for the pad's spring k (N/m) and damper c (N s/m), at the small
        impedance :data:`SPRING_IMPEDANCE` (near 1, the contact is a near-hard constraint that
        relaxes on the reference's own time scale instead: the lab crane took seconds to tilt).
        Measured on a 10 kg body on one such contact (k 10 kN/m, damping ratio 0.1): static
        settlement 0.99994 of m g / k, period 1.0015 of the spring's, damping ratio 0.1007. Set
        on the ground's geom and the pads' alike, so that the pair's mix is theirs. The friction
        rows would share the impedance: on these springs the AT-60's carrier yawed 13 deg and slid
        0.26 m under the drive's reaction (41 m / 24 m, 9 t, soft clay, 9.5 deg/s; 8 deg with
        ``impratio`` 100 or 10000), so the contacts are frictionless here and the carrier's
        joints hold it horizontally and in yaw (:func:`.mujoco_model.crane_mjcf`)."""
        m, crane = self.model, model.crane
        ground = crane.ground
        assert ground is not None
        self.pads = [int(m.geom(f"pad{i}").id) for i in range(len(crane.pads))]
        d = SPRING_IMPEDANCE
        scale = (1.0 - d) * float(m.body_invweight0[m.body("carrier").id, 0])
        mass = crane.carrier_mass + crane.superstructure_mass + model.pose.mass + model.load
        solref = (-ground.stiffness_n_m * scale, -ground.damping_n_s_m(mass / len(crane.pads)) * scale)
        for geom in [int(m.geom("ground").id), *self.pads]:
            m.geom_solref[geom] = solref
            m.geom_solimp[geom, :2] = (d, d)

    def ground_reaction(self) -> tuple[float, float, float]:
        """The ground reaction of the last step: total vertical force (N) and its moments
        about the y and x axes through the origin, ``(sum f, sum f x, sum f y)``, from the
        normal forces of the pad contacts (the ground is the plane z = 0, so the normal is
        vertical and friction horizontal).

        Returns
        -------
        (float, float, float)
        """
        mj, m, d = self.mj, self.model, self.data
        force = self._force
        fz = fx = fy = 0.0
        positions = d.contact.pos
        for i in range(d.ncon):
            mj.mj_contactForce(m, d, i, force)
            normal = float(force[0])
            if normal > 0.0:
                fz += normal
                fx += normal * float(positions[i, 0])
                fy += normal * float(positions[i, 1])
        return fz, fx, fy

    def run(self, crane: Crane, case: SlewCase, keep_trace: bool = False) -> SlewResult:
        """Simulate one slew (the model is rebuilt for it).

        Parameters
        ----------
        crane : Crane
            The crane, built once from its spec.
        case : SlewCase
            The slew.
        keep_trace : bool
            Keep every time history in the result.

        Returns
        -------
        SlewResult
        """
        model = slew_model(crane, case, fall_line(crane, case))
        command = build_command(case, model)
        self.build(model, math.radians(case.start_deg))
        mj, m, d = self.mj, self.model, self.data
        torque_max = model.max_torque
        wind = model.wind_force
        for _ in range(int(round(springs.settle_s(model) / model.dt))):
            self.step(0.0, torque_max, wind)

        n_command = len(command.rate)
        n_total = simulated_steps(command, model)
        rates = command.rate.tolist() + [0.0] * (n_total - n_command)
        every = record_interval(model, n_total)
        payload = self.payload_body if self.rigging >= 0 else -1
        rec = np.empty((n_total // every + 1, 15 if payload < 0 else 18))
        per_step = np.empty((n_total, 6))  # every step's joint state and ground reaction
        tip_cos = math.cos(math.radians(TIP_TILT_DEG))
        tip_index = None
        early = EarlyStop(model, case, command, max(case.thresholds) + REFINE_MARGIN, n_total)
        load, tip, sq, sv = self.load_body, self.tip_body, self.slew_q, self.slew_v
        ramp_step = model.ramp * model.dt
        ramped = math.isfinite(ramp_step)
        # the drive's position loop (crane_advisor.dynamics.drive_loop)
        angle_ref = math.radians(case.start_deg)
        gain = model.position_gain
        cap = speed_cap(math.radians(crane.drive.max_speed_deg_s), command.peak_rate, command.kind)
        n = 0
        for k in range(n_total):
            rate = loop_target(rates[k], angle_ref, float(d.qpos[sq]), gain, cap)
            angle_ref += rates[k] * model.dt
            if ramped:  # the slew controls' ramp: the target at most ramp x dt from the current rate
                now = float(d.qvel[sv])
                rate = now + min(max(rate - now, -ramp_step), ramp_step)
            applied = self.step(rate, torque_max, wind, float(model.rope_at((k + 1) * model.dt)) - model.rope_length)
            fz, fx, fy = self.ground_reaction()
            per_step[k] = (d.qpos[sq], d.qvel[sv], applied, fz, fx, fy)
            if (k + 1) % every and k + 1 < n_total:
                continue
            mj.mj_kinematics(m, d)  # positions of the new state (mj_step leaves the old ones)
            load_pos, tip_pos = d.xipos[load], d.xpos[tip]
            qx, qy = d.qpos[4], d.qpos[5]
            if crane.ground is not None:  # the rocking beyond the springs, as a rotation about x
                qx, qy = math.sin(0.5 * springs.rocking_tilt(model, d.geom_xpos[self.pads, 2] - crane.pad_radius)), 0.0
            row = (
                k + 1, d.qpos[sq], d.qvel[sv], applied, load_pos[0] - tip_pos[0], load_pos[1] - tip_pos[1],
                load_pos[2] - tip_pos[2], qx, qy, fz, fx, fy, *load_pos,
            )
            rec[n] = row if payload < 0 else (*row, *(d.xipos[payload] - d.xpos[payload]))
            n += 1
            if tip_index is None and 1.0 - 2.0 * (qx * qx + qy * qy) < tip_cos:
                tip_index = n - 1
                if case.stop_on_tip:
                    break
            if tip_index is None and early.decided(k + 1, float(d.qpos[sq]), float(d.qvel[sv]), (fz, fx, fy),
                                                    self.swing):
                trace, steps = record_trace(rec[:n], per_step[:k + 1], model)
                result = summarize(trace, steps, command, model, case, "mujoco", None, keep_trace)
                return early.apply(result, (k + 1) * model.dt)
        trace, steps = record_trace(rec[:n], per_step[:k + 1], model)
        return summarize(trace, steps, command, model, case, "mujoco", tip_index, keep_trace)

    def swing(self) -> Swing:
        """The load's swing relative to the boom tip (one pendulum on a fixed rope; after
        ``mj_kinematics``): its energy (kinetic, of its velocity relative to the tip, plus
        ``m g`` times its height above the lowest point of its rope circle), horizontal
        offset and velocity.

        Returns
        -------
        Swing
        """
        mj, m, d = self.mj, self.model, self.data
        mj.mj_comPos(m, d)
        jac = np.zeros((3, m.nv))
        mj.mj_jacBodyCom(m, d, jac, None, self.load_body)
        load_velocity = jac @ d.qvel
        tip = d.xpos[self.tip_body]
        mj.mj_jac(m, d, jac, None, tip, self.tip_body)
        relative = load_velocity - jac @ d.qvel
        offset = d.xipos[self.load_body] - tip
        mass = float(m.body_subtreemass[self.load_body])
        energy = 0.5 * mass * float(relative @ relative) + mass * float(-m.opt.gravity[2]) * (
            float(offset[2]) + float(np.linalg.norm(offset)))
        return Swing(energy, (float(offset[0]), float(offset[1])), (float(relative[0]), float(relative[1])))


def open_simulator(gui: bool = False) -> MujocoWorld:
    """The engine registry's entry point.

    Parameters
    ----------
    gui : bool
        Refused: this engine has no view here.

    Returns
    -------
    MujocoWorld

    Raises
    ------
    InputError
        For ``gui``, or when ``mujoco`` is not installed.
    """
    if gui:
        raise InputError("--gui: only the pybullet engine has a GUI")
    return MujocoWorld()
