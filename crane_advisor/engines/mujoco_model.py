"""The MuJoCo engine's model of the crane: the MJCF text built from a slew's rigid-body model
(carrier on sphere contacts at the pad centres, each pad the same linear spring; the slewing
body on a hinge; the load on a ball joint, with a slide joint when hoisting), its contact
and solver settings, and the import of the optional ``mujoco`` package with a clear error.
"""

from __future__ import annotations

from typing import Any

from crane_advisor.core.errors import InputError
from crane_advisor.dynamics.model import SlewModel
from crane_advisor.engines.shared import (
    HOIST_LINK_MASS_FRACTION,
    PAD_FRICTION,
    PAYLOAD_RADIUS_FRACTION,
    slewing_body_inertia,
)

__all__ = ["crane_mjcf", "import_mujoco", "rest_penetration"]


#: Constant contact impedance d (solimp dmin = dmax): a pad's penetration at rest is
#: (1 - d)/d of the reference spring's static deflection.
CONTACT_IMPEDANCE = 0.9999


#: Contact reference damping ratio: overdamped, so a lightly loaded pad does not leave the
#: ground for a step after a change in drive torque (see the module docstring).
CONTACT_DAMPING_RATIO = 5.0


SOLVER_TOLERANCE = 1e-10


SOLVER_ITERATIONS = 100


def import_mujoco() -> Any:
    """The ``mujoco`` module, or an InputError saying how to install it.

    Returns
    -------
    module
        ``mujoco``.

    Raises
    ------
    InputError
        When ``mujoco`` cannot be imported.
    """
    try:
        import mujoco
    except ImportError as error:
        raise InputError(
            f"--engine mujoco: the mujoco package is not installed ({error}); install it with"
            " `pip install crane-advisor[mujoco]`"
        ) from None
    return mujoco


def _f(value: float) -> str:
    return repr(float(value))


def _v(values: Any) -> str:
    return " ".join(_f(v) for v in values)


def rest_penetration(model: SlewModel) -> float:
    """The scale (m) of a pad's penetration at rest: ``(1 - d)/d g / k`` with k the
    contact reference's stiffness ``1 / (time constant x damping ratio)^2``, the
    penetration of one contact carrying its body's weight alone (the four pads of a
    standing crane sink about half of it: lab crane 0.9 um, AT-60 3.4 um).

    Parameters
    ----------
    model : SlewModel
        The case's rigid-body model (its time step and gravity; out of level, gravity's
        component normal to the pad plane).

    Returns
    -------
    float
        m.
    """
    d = CONTACT_IMPEDANCE
    stiffness = 1.0 / (model.contact_time * CONTACT_DAMPING_RATIO) ** 2
    return (1.0 - d) / d * -model.gravity[2] / stiffness


def _carrier_joints(model: SlewModel) -> str:
    """The carrier's joints: free on rigid ground (it stands and slides on its pads' friction);
    on elastic ground (:mod:`crane_advisor.statics.subgrade`) its heave (slide z) and its roll
    and pitch (hinges about x, then y, through the origin at ground level), the pads held
    horizontally and in yaw as their friction would hold them without slip: MuJoCo's soft
    contacts soften a contact's friction rows with its normal's impedance, and on the pads'
    springs the AT-60 (41 m / 24 m, 9 t, soft clay, 9.5 deg/s) yawed 13 deg and slid 0.26 m
    under the drive's reaction. A rotation about a tipping line at ground level is one about
    the parallel axis through the origin plus a heave, to first order in the tilt (second
    order: ``d (1 - cos(phi))``, 7e-5 m across 7 m at the 0.25 deg tip-over tilt).

    Parameters
    ----------
    model : SlewModel
        The case's model (its crane's ground).

    Returns
    -------
    str
        MJCF joint elements.
    """
    if model.crane.ground is None:
        return '<freejoint name="carrier"/>'
    return ('<joint name="heave" type="slide" axis="0 0 1" damping="0" armature="0"/>'
            '<joint name="roll" type="hinge" axis="1 0 0" damping="0" armature="0"/>'
            '<joint name="pitch" type="hinge" axis="0 1 0" damping="0" armature="0"/>')


def crane_mjcf(model: SlewModel) -> str:
    """The MJCF text of the crane of ``model``: ground plane, carrier on its pads, slewing
    body on the slew hinge, load on its ball joint, the slew motor.

    Parameters
    ----------
    model : SlewModel
        The case's rigid-body model (pose, load, rope and rigging, time step).

    Returns
    -------
    str
        An MJCF document; angles and the initial pose are set on the compiled model.
    """
    crane = model.crane
    dt = model.dt
    radius = crane.pad_radius
    slew_mass, slew_com, (qx, qy, qz, qw), slew_diag = slewing_body_inertia(model)
    load_r = PAYLOAD_RADIUS_FRACTION * model.rope_length
    hanging = model.load if model.rigging_length is None else model.hook_mass
    payload_inertia = 0.4 * hanging * load_r**2
    rigging = ""
    if model.rigging_length is not None:
        payload_r = PAYLOAD_RADIUS_FRACTION * model.rigging_length
        rigging = f"""
          <body name="payload" pos="0 0 {_f(-model.rope_length)}">
            <joint name="rigging" type="ball" damping="0" armature="0"/>
            <inertial pos="0 0 {_f(-model.rigging_length)}" mass="{_f(model.payload)}"
                      diaginertia="{_v([0.4 * model.payload * payload_r**2] * 3)}"/>
          </body>"""
    load_body = f"""
          <inertial pos="0 0 {_f(-model.rope_length)}" mass="{_f(hanging)}"
                    diaginertia="{_v([payload_inertia] * 3)}"/>{rigging}"""
    hoist_motor = ""
    if model.hoist_rate:  # the rope's direction on the ball joint, its length on a slide joint below it
        tip_mass = HOIST_LINK_MASS_FRACTION * model.load
        load_body = f"""
          <inertial pos="0 0 0" mass="{_f(tip_mass)}" diaginertia="{_v([0.4 * tip_mass * load_r**2] * 3)}"/>
          <body name="hoisted">
            <joint name="hoist" type="slide" axis="0 0 -1" damping="0" armature="0"/>
            <inertial pos="0 0 {_f(-model.rope_length)}" mass="{_f(hanging)}"
                      diaginertia="{_v([payload_inertia] * 3)}"/>
          </body>"""
        hoist_motor = '\n    <motor name="hoist" joint="hoist" gear="1"/>'
    solref = f"{_f(model.contact_time)} {_f(CONTACT_DAMPING_RATIO)}"
    solimp = f"{_f(CONTACT_IMPEDANCE)} {_f(CONTACT_IMPEDANCE)} 0.001 0.5 2"
    # on elastic ground the pads are frictionless springs and the carrier's joints hold it where
    # the pads' friction does (:func:`_carrier_joints`); on rigid ground it is free on friction
    condim = 3 if crane.ground is None else 1
    pads = "\n".join(
        f'        <geom name="pad{i}" type="sphere" size="{_f(radius)}" pos="{_f(x)} {_f(y)} {_f(radius)}"'
        f' condim="{condim}" friction="{_f(PAD_FRICTION)} 0 0" solref="{solref}" solimp="{solimp}"/>'
        for i, (x, y) in enumerate(crane.pads)
    )
    gravity = f"0 0 {_f(-crane.gravity)}" if model.fall_line_deg is None else _v(model.gravity)
    return f"""<mujoco model="crane">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{_f(dt)}" gravity="{gravity}" integrator="Euler" cone="elliptic"
          solver="Newton" iterations="{SOLVER_ITERATIONS}" tolerance="{SOLVER_TOLERANCE:g}"/>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 1" condim="{condim}" friction="{_f(PAD_FRICTION)} 0 0"
          solref="{solref}" solimp="{solimp}"/>
    <body name="carrier">
      {_carrier_joints(model)}
      <inertial pos="{_v(crane.carrier_com)}" mass="{_f(crane.carrier_mass)}"
                diaginertia="{_v(crane.carrier_inertia)}"/>
{pads}
      <body name="slewing">
        <joint name="slew" type="hinge" axis="0 0 1" damping="0" armature="0"/>
        <inertial pos="{_v(slew_com)}" quat="{_v((qw, qx, qy, qz))}" mass="{_f(slew_mass)}"
                  diaginertia="{_v(slew_diag)}"/>
        <body name="load" pos="{_f(model.pose.tip_r)} 0 {_f(model.pose.tip_z)}">
          <joint name="rope" type="ball" damping="0" armature="0"/>{load_body}
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="drive" joint="slew" gear="1"/>{hoist_motor}
  </actuator>
</mujoco>
"""
