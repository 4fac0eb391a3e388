"""The rigid-body model of one slew, derived once from the crane and the case and shared by
the engines (:class:`SlewModel`), and what it implies: the command to follow, the number of
steps, the record interval, the hoisting limits, and a case with a lift planner's defaults
(:func:`resolve_case`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from crane_advisor.core.errors import InputError
from crane_advisor.core.geometry import BoomPose
from crane_advisor.core.numerics import TimeScales, check_steps, check_time_step
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.commands import CommandKind, SlewCommand
from crane_advisor.dynamics.drive_loop import drive_torque, position_gain
from crane_advisor.dynamics.fall_line import fall_line_deg
from crane_advisor.dynamics.swing import double_pendulum_frequencies, natural_frequency
from crane_advisor.statics.crane import GROUND_CLEARANCE, Crane, clears_ground
from crane_advisor.statics.slope import gravity_in_carrier_frame
from crane_advisor.statics.stability import governing_tipping_load

__all__ = [
    "MIN_ROPE_FRACTION", "SlewModel", "slew_model", "simulated_steps", "record_interval", "SAMPLES_PER_PERIOD",
    "rope_limits", "CONTACT_TIME_STEPS", "drive_acceleration",
]


#: The pad contacts' time constant, in time steps (MuJoCo's safe minimum, 2 dt): no contact
#: model resolves an event shorter than it (:attr:`SlewModel.contact_time`).
CONTACT_TIME_STEPS = 2.0


#: Shortest rope hoisting may reach, as a fraction of the initial rope (``--hoist-rate``).
MIN_ROPE_FRACTION = 0.1


#: Samples an engine records per swing period (:func:`record_interval`).
SAMPLES_PER_PERIOD = 64


@dataclass(frozen=True)
class SlewModel:
    """Rigid-body quantities of one case, SI units.

    The slewing body is superstructure + boom (one rigid link); the hanging load is a
    point mass on a massless rope, or, with a rigging length, the hook block (a point mass)
    on the rope and the payload (a point mass) on massless rigging below it. Inertias are
    about the slew axis.

    Attributes
    ----------
    crane : Crane
        The crane, built once from its spec.
    pose : BoomPose
        The boom's length, radius and elevation.
    load : float
        kg, the hook block included.
    rope_length : float
        m, boom tip to the load (with rigging: to the hook block).
    omega_n : float
        Swing natural frequency sqrt(g / l), rad/s; with rigging, the double pendulum's
        first mode.
    slew_inertia : float
        Slewing body without the load, kg m^2.
    equivalent_inertia : float
        J_eq = slewing body + load at the radius, kg m^2.
    eta : float
        The drive's max acceleration, rad/s^2: tau_max / J_eq (seed eq. 6), or the slew
        controls' ramp where that is lower.
    max_torque : float
        The drive's torque limit, N m (:func:`~crane_advisor.dynamics.drive_loop.drive_torque`).
    dt : float
        Time step, s.
    settle_time : float
        Time simulated after the slew stops, s.
    wind_force : float
        Steady wind force on the payload, N, radially outward (0: no wind).
    rigging_length : float or None
        Hook block to payload centre of mass, m (None: one pendulum).
    hook_mass : float
        The hook block at the end of the rope, kg, with rigging (0 without: then the hook
        block is part of the one pendulum's load).
    omega_2 : float or None
        The double pendulum's second swing mode, rad/s (None: one pendulum).
    hoist_rate : float
        m/s, the rope's rate of lengthening from the slew's start (0: a fixed rope).
    fall_line_deg : float or None
        Out of level (the crane's slope): the fall line gravity is tilted toward, deg
        anticlockwise from +x in the carrier frame (:mod:`crane_advisor.dynamics.fall_line`);
        None: level.
    """

    crane: Crane
    pose: BoomPose
    load: float
    rope_length: float
    omega_n: float
    slew_inertia: float
    equivalent_inertia: float
    eta: float
    max_torque: float
    dt: float
    settle_time: float
    wind_force: float = 0.0
    rigging_length: float | None = None
    hook_mass: float = 0.0
    omega_2: float | None = None
    hoist_rate: float = 0.0
    fall_line_deg: float | None = None

    def rope_at(self, time: Any) -> Any:
        """The rope's length (m) at ``time`` (s, from the slew's start; a float or an array):
        ``rope_length + hoist_rate x time``.

        Parameters
        ----------
        time : float or array_like
            s, from the slew's start.

        Returns
        -------
        float or numpy.ndarray
            m.
        """
        return self.rope_length + self.hoist_rate * np.asarray(time, dtype=float)

    @property
    def payload(self) -> float:
        """The mass at the lowest point, kg: the load less the hook block with rigging, else
        the whole load."""
        return self.load - self.hook_mass

    @property
    def payload_wind_deflection(self) -> float:
        """Inclination (rad) of the rigging (hook to payload) at rest in the wind, outward:
        ``atan(F / (m_p g))``; without rigging, :attr:`wind_deflection`."""
        return math.atan2(self.wind_force, self.payload * self.crane.gravity)

    @property
    def position_gain(self) -> float:
        """The drive's position-loop gain, 1/s: ``eta / w_max``
        (:func:`crane_advisor.dynamics.drive_loop.position_gain`)."""
        return position_gain(self.eta, math.radians(self.crane.drive.max_speed_deg_s))

    @property
    def ramp(self) -> float:
        """The slew controls' ramp, rad/s^2 (``inf``: the torque limit alone)."""
        a = self.crane.drive.max_acceleration_deg_s2
        return math.inf if a is None else math.radians(a)

    @property
    def gravity(self) -> tuple[float, float, float]:
        """Gravity in the carrier frame, m/s^2: ``(0, 0, -g)`` level, else tilted by the
        crane's slope toward :attr:`fall_line_deg`
        (:func:`~crane_advisor.statics.slope.gravity_in_carrier_frame`)."""
        g = self.crane.gravity
        if self.fall_line_deg is None:
            return 0.0, 0.0, -g
        gx, gy, gz = gravity_in_carrier_frame(self.crane.slope, g, math.radians(self.fall_line_deg)).tolist()
        return gx, gy, gz

    @property
    def lean(self) -> np.ndarray:
        """How far (m, in the pad plane) a weight's point of action moves per m of height:
        ``tan(b) (cos t, sin t)`` toward the fall line; zero level.

        Returns
        -------
        numpy.ndarray
            (2,), m per m.
        """
        gx, gy, gz = self.gravity
        return np.array([gx / -gz, gy / -gz])

    @property
    def wind_deflection(self) -> float:
        """Rope inclination (rad) of the load at rest in the wind: ``atan(F / (m g))``,
        outward (with rigging the rope carries hook block and payload, m their sum)."""
        return math.atan2(self.wind_force, self.load * self.crane.gravity)

    def static_cog(self, alpha: np.ndarray) -> np.ndarray:
        """Combined CoG (x, y), m, of the crane at rest with the load hanging plumb, at
        slew angle(s) ``alpha`` rad: fixed carrier moment plus the slewing parts' radial
        moment along the boom. Out of level, where its gravity line meets the pad plane: each
        weight moved by its height times :attr:`lean`, the load by the boom tip's (it hangs
        along gravity from the tip; :mod:`crane_advisor.statics.slope`).

        Parameters
        ----------
        alpha : float or numpy.ndarray
            Slew angle(s), rad.

        Returns
        -------
        numpy.ndarray
            Shape (..., 2), m.
        """
        alpha = np.asarray(alpha, dtype=float)
        masses, positions = self.crane.fixed_masses(self.pose, 0.0)
        carrier = masses[0] * positions[0, :2]
        radial = masses[1] * positions[1, 0] + masses[2] * positions[2, 0] + self.load * self.pose.radius
        u = np.stack([np.cos(alpha), np.sin(alpha)], axis=-1)
        if self.fall_line_deg is not None:
            heights = masses @ positions[:, 2] + self.load * self.pose.tip_z
            carrier = carrier + heights * self.lean
        return np.asarray((carrier + radial * u) / (masses.sum() + self.load))

    @property
    def total_mass(self) -> float:
        """Carrier, slewing parts and load, kg."""
        return float(self.crane.fixed_masses(self.pose, 0.0)[0].sum() + self.load)

    @property
    def contact_time(self) -> float:
        """The pad contacts' time constant, s: :data:`CONTACT_TIME_STEPS` x the spec's time
        step, or the case's where coarser, so that a refined run (a finer step) meets the same
        contact. MuJoCo's pads have it as their ``solref`` time constant; every engine takes
        an event of the ground reaction counts when it lasts that long (:func:`crane_advisor.dynamics.steps.held`).
        (2 x 0.01 s = 20 ms on the shipped full-size cranes, 8.3 ms on the lab crane).
        """
        return CONTACT_TIME_STEPS * max(self.dt, self.crane.simulation.time_step)

    def static_margin(self, alpha: np.ndarray) -> np.ndarray:
        """Distance (m) of the static CoG to the nearest tipping line at slew angle(s) ``alpha`` rad.

        Parameters
        ----------
        alpha : float or numpy.ndarray
            Slew angle(s), rad.

        Returns
        -------
        numpy.ndarray
            m.
        """
        return self.crane.polygon.margin(self.static_cog(alpha))


def slew_model(crane: Crane, case: SlewCase, fall_line: float | None = None) -> SlewModel:
    """The rigid-body model of ``case`` on ``crane``.

    Parameters
    ----------
    crane : Crane
        The crane, built once from its spec (on its slope).
    case : SlewCase
        The slew.
    fall_line : float, optional
        Out of level: the fall line gravity is tilted toward, deg (the engines':
        :func:`crane_advisor.engines.pendulum.simulated_fall_line`); default the slope's own,
        or with none the static rule of :func:`crane_advisor.dynamics.fall_line.fall_line_deg`.
        Ignored on level ground.

    Returns
    -------
    SlewModel

    Raises
    ------
    InputError
        For an impossible case: radius out of reach, a load below the hook block (with
        rigging: not above it) or above twice the static tipping load, a load resting on
        the ground, elastic ground out of level, a speed
        that is not positive, no slew, a time step that does not resolve the model's
        time scales (:mod:`crane_advisor.core.numerics`), or a run too long to finish.
    """
    if crane.ground is not None and not crane.slope.level:
        raise InputError("--ground: elastic ground out of level is not modelled (the springs' rest pose and the"
                         " tilted gravity are not combined): give --slope or --ground, not both")
    pose = crane.pose(case.boom_length_m, case.radius_m)
    load = case.load_kg
    if not (math.isfinite(load) and load > 0):
        raise InputError(f"load: must be a positive mass in kg, got {load!r}")
    rigging = crane.rigging_length
    if load < crane.hook_mass:
        raise InputError(
            f"load: {load:g} kg is less than the hook block ({crane.hook_mass:g} kg), which counts as load"
        )
    if rigging is not None and not load > crane.hook_mass:
        raise InputError(
            f"load: {load:g} kg leaves no payload below the hook block ({crane.hook_mass:g} kg) on its"
            f" {rigging:g} m rigging"
        )
    hook = 0.0 if rigging is None else crane.hook_mass
    tipping = governing_tipping_load(crane, pose)
    if not tipping.backward_unstable and math.isfinite(tipping.load_kg) and load > 2 * tipping.load_kg:
        raise InputError(
            f"load: {load:g} kg is more than twice the static tipping load"
            f" ({tipping.load_kg:.4g} kg) at this radius: the crane tips at rest"
        )
    rope = crane.rope_length
    if not clears_ground(crane, pose):
        hanging = f"rope {rope:g} m" if rigging is None else f"rope {rope:g} m + rigging {rigging:g} m"
        raise InputError(
            f"{hanging} is longer than the boom-tip height {pose.tip_z:.3g} m allows at"
            f" radius {case.radius_m:g} m on the {case.boom_length_m:g} m boom: the load would rest on the ground"
        )
    if not (math.isfinite(case.speed_deg_s) and case.speed_deg_s > 0):
        raise InputError(f"speed: must be a positive slew speed in deg/s, got {case.speed_deg_s!r}")
    if case.end_deg == case.start_deg:
        raise InputError("slew: --from and --to must differ")
    weight = (load - hook) * crane.gravity
    if not (math.isfinite(case.wind_force_n) and 0 <= case.wind_force_n <= weight):
        raise InputError(
            f"wind: the force on the {'payload' if hook else 'load'} must lie in [0, its weight {weight:.4g} N], got"
            f" {case.wind_force_n!r} N"
        )
    for name, value in (("start", case.start_deg), ("end", case.end_deg)):
        if not (math.isfinite(value) and abs(value) <= 3600):
            raise InputError(f"slew: the {name} angle must be a finite angle within +-3600 deg, got {value!r}")
    j_rigid = crane.slewing_inertia(pose)
    j_eq = j_rigid + load * case.radius_m**2
    max_torque = drive_torque(crane)
    eta = drive_acceleration(crane, j_eq)
    rise = math.radians(crane.drive.max_speed_deg_s) / eta
    hoist = case.hoist_rate_m_s
    if not math.isfinite(hoist):
        raise InputError(f"--hoist-rate: must be a finite rate in m/s, got {hoist!r}")
    if hoist and rigging is not None:
        raise InputError(
            f"--hoist-rate: hoisting while slewing is simulated for one pendulum only; this load hangs on"
            f" {rigging:g} m of rigging below the hook block (hoist.rigging_length or --rigging)"
        )
    omega_2 = None
    if rigging is None:
        omega_n = natural_frequency(rope, crane.gravity)
        scales = TimeScales.of(rope, crane.gravity, drive_rise_s=rise, rocking_s=crane.rocking_time_s)
    else:
        omega_n, omega_2 = double_pendulum_frequencies(rope, rigging, hook, load - hook, crane.gravity)
        scales = TimeScales(2 * math.pi / omega_n, rise, crane.rocking_time_s, 2 * math.pi / omega_2)
    dt = check_time_step(case.time_step_s or crane.simulation.time_step, scales)
    settle = (case.settle_periods or crane.simulation.settle_periods) * 2 * math.pi / omega_n
    check_steps(_least_duration(case) + settle, dt, "slew")
    return SlewModel(
        crane=crane,
        pose=pose,
        load=load,
        rope_length=rope,
        omega_n=omega_n,
        slew_inertia=j_rigid,
        equivalent_inertia=j_eq,
        eta=eta,
        max_torque=max_torque,
        dt=dt,
        settle_time=settle,
        wind_force=case.wind_force_n,
        rigging_length=rigging,
        hook_mass=hook,
        omega_2=omega_2,
        hoist_rate=hoist,
        fall_line_deg=(None if crane.slope.level else fall_line if fall_line is not None
                       else fall_line_deg(crane, pose, load, case.start_deg, case.end_deg)),
    )


def drive_acceleration(crane: Crane, equivalent_inertia: float) -> float:
    """The drive's nominal acceleration ``eta``, rad/s^2: ``tau_max / J_eq`` (seed eq. 6), or
    the slew controls' ramp (``slew.acceleration``) where that is lower.

    Parameters
    ----------
    crane : Crane
        The crane.
    equivalent_inertia : float
        ``J_eq``: the slewing body and the load at its radius, kg m^2.

    Returns
    -------
    float

    Examples
    --------
    >>> from crane_advisor.crane_spec.loading import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> round(drive_acceleration(crane, 4.0), 3)  # the lab drive's 2 N m on 4 kg m^2
    0.5
    """
    eta = drive_torque(crane) / equivalent_inertia
    if crane.drive.max_acceleration_deg_s2 is not None:
        eta = min(eta, math.radians(crane.drive.max_acceleration_deg_s2))
    return eta


def simulated_steps(command: SlewCommand, model: SlewModel) -> int:
    """The steps an engine simulates: the command's samples and the settling after it.

    Parameters
    ----------
    command : SlewCommand
        The slew-rate reference.
    model : SlewModel
        The case's rigid-body model (time step and settling time).

    Returns
    -------
    int
    """
    return len(command.rate) + int(math.ceil(model.settle_time / model.dt))


def record_interval(model: SlewModel, steps: int) -> int:
    """Steps between an engine's recorded samples for ``model``: at least
    :data:`SAMPLES_PER_PERIOD` per swing period (peak swing and margin minima resolved to
    1 - cos(pi / 64) = 0.12 %; with rigging, per period of the faster second mode; while
    hoisting, of the shortest rope over the ``steps`` simulated). The whole-crane engines
    record so with or without a kept trace, the ground reaction of a sample being the mean
    over its interval; the reduced-order engine computes a result without a kept trace from
    these samples.

    Parameters
    ----------
    model : SlewModel
        The case's model.
    steps : int
        Steps simulated.

    Returns
    -------
    int

    Examples
    --------
    >>> from crane_advisor import Crane, load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/at-60t.yaml"))
    >>> record_interval(slew_model(crane, SlewCase(41.0, 24.0, 9000.0, 6.6)), 3000)  # 6.95 s / 64 / 0.01 s
    10
    """
    period = 2 * math.pi / (model.omega_n if model.omega_2 is None else model.omega_2)
    period *= math.sqrt(min(1.0, float(model.rope_at(steps * model.dt)) / model.rope_length))
    return max(1, int(period / (SAMPLES_PER_PERIOD * model.dt)))


def rope_limits(model: SlewModel) -> tuple[float, float]:
    """The shortest and the longest rope (m) hoisting may reach on ``model``: a
    :data:`MIN_ROPE_FRACTION` of the initial rope, and the rope whose load clears the ground
    by :data:`GROUND_CLEARANCE` of it below the boom tip.

    Parameters
    ----------
    model : SlewModel
        The case's rigid-body model (initial rope and boom-tip height).

    Returns
    -------
    tuple of float
    """
    return MIN_ROPE_FRACTION * model.rope_length, model.pose.tip_z / (1 + GROUND_CLEARANCE)


def _least_duration(case: SlewCase) -> float:
    """The shortest time (s) the command of ``case`` can take: its profile's span, or the
    slew angle at the commanded peak speed."""
    if case.command == CommandKind.PROFILE and case.profile:
        times = [t for t, _ in case.profile]
        return max(times) - min(times)
    return abs(case.end_deg - case.start_deg) / case.speed_deg_s
