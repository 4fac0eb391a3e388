"""Reduced-order engine: a nonlinear spherical pendulum on the moving boom tip (with
rigging, a double one: hook block and payload).

The slewing body (superstructure + boom) turns on a torque-limited speed drive that
sees the rope's reaction torque; the load hangs from the boom tip on a massless
rope, of fixed length or hoisted at a constant rate (``L(t) = L0 + V t``); the carrier
stands on the ground until the ground reaction's centre of pressure would leave the
support polygon, then rocks about that tipping line; on elastic ground (``Crane.ground``) it
stands on pad springs and tilts under the reaction's moment, which moves every weight's lever
(the P-delta shift, physics below). Integrated at the PyBullet time step with the same drive law as
PyBullet's VELOCITY_CONTROL motor (target velocity reached each step unless that
needs more than ``tau_max``), so the two engines are comparable case by case.

Physics, per step dt:

* drive: tau = clip(J' (w_tgt - w)/dt - tau_rope, -tau_max, tau_max),
  alpha'' = (tau + tau_rope)/J', with tau_rope the z-moment of the rope tension at the
  tip for zero drive acceleration, w_tgt the reference w_ref limited to w +- a dt by the
  slew controls' ramp a (``slew.acceleration``), and J' = J + m (R r_t / l)^2 the
  inertia the drive meets: J the slewing inertia without the load, and the load's share
  through the rope (the tip's acceleration R alpha'' e_t raises the tension by
  (m/l) R alpha'' r_t, r_t = r . e_t, and so changes tau_rope by -m (R r_t / l)^2 alpha'',
  linear in alpha'': solved for, not lagged), so that with the drive at its limit the
  angular momentum about the slew axis changes by tau alone (tests/test_drive_momentum.py).
  With rigging the same share from the 2 x 2 tensions at a unit drive acceleration.
* load (Cartesian, r = p - q the rope vector, ``|r|`` = l): p'' = g + f - lambda r/(m l),
  lambda = (m/l)(r . (g + f - q'') + ``|r'|^2``) (rope tension, N), with f = F_w/m e_r the
  wind's acceleration (radially outward along the boom), RK4 with the tip q(t)
  following the step's constant alpha''; the constraint is re-projected after
  each step. Hoisting (``SlewCase.hoist_rate_m_s``, one pendulum only): the constraint
  is ``|r|`` = L(t), so r . r'' + ``|r'|^2`` = L L'' + L'^2 = V^2 and lambda = (m/L)(r . (g + f
  - q'') + ``|r'|^2`` - V^2); the projection uses L at the step's end and sets the rope's
  stretching rate to V. With V = 0 every added term is an exact zero: the same numbers.
* with rigging (``hoist.rigging_length``: hook block m_h on the rope r_1 = p_1 - q,
  ``|r_1|`` = L, payload m_p on the rigging r_2 = p_2 - p_1, ``|r_2|`` = l; a Cartesian double
  spherical pendulum): m_h p_1'' = m_h g - mu_1 r_1 + mu_2 r_2 and
  m_p p_2'' = m_p (g + f) - mu_2 r_2, the wind on the payload. The multipliers
  mu_i (tension / length, N/m) solve, at every RK4 stage, the 2 x 2 system of the two
  constraints' accelerations r_i . r_i'' + ``|r_i'|^2`` = 0:
  [[L^2/m_h, -r_1.r_2/m_h], [-r_1.r_2/m_h, l^2 (1/m_h + 1/m_p)]] mu
  = [r_1.(g - q'') + ``|r_1'|^2``, r_2.f + ``|r_2'|^2``]. After the step the hook is projected
  back onto its rope, then the payload onto its rigging. The crane feels the rope's
  tension mu_1 L at the tip: the drive's reaction torque and the ground reaction use it,
  and the load counts at the tip for the rocking. Its own integrator
  (:func:`integrate_double`), so the one-pendulum path is untouched.
* out of level (the crane's slope) g is the tilted gravity ``(g_x, g_y, g_z)`` of
  :attr:`~crane_advisor.dynamics.model.SlewModel.gravity` everywhere above: the load's
  acceleration and tension, its rest along g (and the wind), the rigid parts' weights in the
  ground reaction at their heights; the drive also meets gravity's torque on the slewing parts
  about the tilted slew axis, ``(m_s r_s + m_b r_b)(cos(alpha) g_y - sin(alpha) g_x)``, and the
  rocking loses ``m g_n h`` of restoring moment per rad of tilt for each weight ``h`` inside
  the tipping line (``g_n`` gravity's component out across it). Level, ``g_x = g_y = 0``
  adds exact zeros: the same numbers.
* stability (quasi-static, physics notes on the seed's eq. 1 generalised): the
  ground reaction balances gravity and d'Alembert forces of carrier, slewing body
  and the rope tension at the tip; its centre of pressure gives the margin. When
  it would lie outside a tipping line the crane rotates about that line,
  I_e phi'' = -(net restoring moment), until it lands again or passes the tip-over
  tilt. The rocking moves the boom tip, ``height`` up, out across the line by height x phi:
  the load (one pendulum or two) is integrated below the moving tip (its offset, velocity and
  acceleration at the step's start carried through the step), so the rope's lean towards
  the moved tip is in its force on the crane; the load counts in I_e at d_u, its rope's
  distance from the tipping line (the tip's acceleration along the rope, d_u phi'', changes
  the tension by m d_u phi'', its moment by m d_u^2 phi''; the tension the ground reaction
  uses is without that share); and the drive meets gravity's component g phi out across the
  line and the rocking's d'Alembert force -m z phi'' on the slewing parts, torque
  (sum m r (g phi - z phi''))(cos(alpha) n_y - sin(alpha) n_x)
  (:func:`~crane_advisor.engines.pendulum_single.rocking`). Standing, every added term is an
  exact zero: the same numbers. (Before, with the tip standing still and the load counted at
  the tip's height inside the line, the LTM 1050-3.1's tip-over at 11.4 m / 7 m came 5.7 %
  below PyBullet's and MuJoCo's; now 0.8 % above.)
* elastic ground (:mod:`crane_advisor.statics.subgrade`: each pad a damped spring k = k_s A):
  the crane's rigid body (carrier, superstructure, boom) heaves, rolls and pitches on the pads'
  springs (:mod:`~crane_advisor.engines.pendulum_springs`), driven by the ground reaction the
  rigid crane would need, with the weights' P-delta; the pads' forces are the reaction (a pad
  that would pull lifts), the tilt recorded is the rocking beyond the springs (the lifted pads'
  clearance, as on rigid ground), the boom tip moves with the tilt (the load hangs below it)
  and the drive meets the weights' torque about the tilted slew axis and the carrier's
  reaction through the slewing body's products of inertia. Started at rest on the springs
  (the closed form of a rigid carrier on linear springs). Quasi-static springs missed the
  carrier's rocking (some 2-3 Hz on the AT-60 on soft clay, its tall boom's inertia about the
  pads): lift-off on soft clay 10.29 deg/s against the whole-crane engines' 2.59 (docs/models.md).
  On rigid ground (no springs) every added term is skipped: the same numbers.
"""

from __future__ import annotations

import math
import weakref

import numba
import numpy as np

from crane_advisor.core.errors import InputError
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.drive_loop import reference_angles, speed_cap
from crane_advisor.dynamics.fall_line import from_plumb, normal_deg
from crane_advisor.dynamics.model import SlewModel, record_interval, simulated_steps, slew_model
from crane_advisor.dynamics.outcome import TIP_TILT_DEG
from crane_advisor.dynamics.reference import build_command
from crane_advisor.dynamics.result import SlewResult, Trace, summarize, swing_components
from crane_advisor.dynamics.steps import Steps
from crane_advisor.engines.pendulum_double import integrate_double
from crane_advisor.engines.pendulum_single import integrate_single
from crane_advisor.engines.pendulum_springs import carrier_body
from crane_advisor.statics.crane import Crane

__all__ = ["PendulumModel", "open_simulator", "simulate_pendulum", "pad_springs", "simulated_fall_line"]


#: :func:`_tipping_lines` of the cranes in use, dropped with them.
_TIPPING_LINES: "weakref.WeakKeyDictionary[Crane, np.ndarray]" = weakref.WeakKeyDictionary()


class PendulumModel:
    """The reduced-order engine as a :class:`~crane_advisor.engines.Simulator` (it holds
    no resources: ``close`` does nothing)."""

    def run(self, crane: Crane, case: SlewCase, keep_trace: bool = False) -> SlewResult:
        """Simulate one slew with the reduced-order model.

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
        return simulate_pendulum(crane, case, keep_trace)

    def close(self) -> None:
        """Nothing to release."""

    def __enter__(self) -> "PendulumModel":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_simulator(gui: bool = False) -> PendulumModel:
    """The engine registry's entry point (``gui`` is refused: this model has no view).

    Parameters
    ----------
    gui : bool
        Must be False.

    Returns
    -------
    PendulumModel
    """
    if gui:
        raise InputError("--gui: only the pybullet engine has a GUI")
    return PendulumModel()


def simulate_pendulum(crane: Crane, case: SlewCase, keep_trace: bool = False) -> SlewResult:
    """Simulate one slew with the reduced-order model.

    Parameters
    ----------
    crane : Crane
        The crane, built once from its spec.
    case : SlewCase
        The slew.
    keep_trace : bool
        Keep the time histories in the result, every step. Without them the trace's metrics
        (swings, tilt, rate and progress) are computed from the steps :func:`_select` keeps:
        :data:`~crane_advisor.dynamics.model.SAMPLES_PER_PERIOD` samples per period of the
        fastest swing mode, and the steps at which the tilt, the rate, its change and the slew's
        progress take the values the metrics report; the margins, the lift-off, the pad
        reactions, the drive's torque and the side load come from every step either way.

    Returns
    -------
    SlewResult
    """
    model = slew_model(crane, case, simulated_fall_line(crane, case))
    command = build_command(case, model)
    n_total = simulated_steps(command, model)
    rates = np.zeros(n_total)
    rates[: len(command.rate)] = command.rate
    start = math.radians(case.start_deg)
    angle_ref = reference_angles(rates, model.dt, start)
    gain = model.position_gain
    cap = speed_cap(math.radians(crane.drive.max_speed_deg_s), command.peak_rate, command.kind)
    parts = _rigid_parts(model)
    static = _static_moments(parts, model)
    edges = _tipping_lines(crane)
    springs = pad_springs(model)
    body = carrier_body(model, start, springs)
    pose = model.pose
    # boom rod's product of inertia in the slewing frame (x along the boom, z up)
    product_xz = -pose.mass * pose.length**2 / 12.0 * math.cos(pose.elevation) * math.sin(pose.elevation)
    if model.rigging_length is None:
        out = np.empty((n_total, 14))
        n, tip_index = integrate_single(
            rates, angle_ref, gain, cap, model.dt, start, pose.radius, pose.tip_z, model.rope_length,
            model.load, model.gravity, model.slew_inertia, model.max_torque, edges, parts, static,
            product_xz, math.radians(TIP_TILT_DEG), case.stop_on_tip, model.wind_force / model.load,
            model.ramp * model.dt, pose.mass * pose.length**2 / 12.0, math.cos(pose.elevation),
            0.5 * crane.drive.inertia_kg_m2, model.hoist_rate, springs, body, out,
        )
    else:
        out = np.empty((n_total, 17))
        n, tip_index = integrate_double(
            rates, angle_ref, gain, cap, model.dt, start, pose.radius, pose.tip_z, model.rope_length,
            model.rigging_length, model.hook_mass, model.payload, model.gravity, model.slew_inertia,
            model.max_torque, edges, parts, static, product_xz, math.radians(TIP_TILT_DEG),
            case.stop_on_tip, model.wind_force / model.payload, model.ramp * model.dt,
            pose.mass * pose.length**2 / 12.0, math.cos(pose.elevation), 0.5 * crane.drive.inertia_kg_m2, springs,
            body, out,
        )
    steps = _steps(out[:n])
    if not keep_trace:
        n, tip_index = _select(out, n, tip_index, record_interval(model, n_total))
    trace = _trace(out[:n], model)
    return summarize(trace, steps, command, model, case, "pendulum", tip_index if tip_index >= 0 else None,
                     keep_trace)


def simulated_fall_line(crane: Crane, case: SlewCase) -> float | None:
    """The fall line (deg anticlockwise from +x, in [0, 360)) every engine tilts gravity
    toward for ``case`` on ``crane``: None level, the slope's own where given, and with none
    (the least favourable) the outward normal of the tipping line the same slew comes closest
    to on level ground (this engine's run, the centre of pressure of every step).

    Why that line: on the slope every weight's point of action on the pad plane moves
    ``z tan b`` toward the fall line ``d`` (:mod:`crane_advisor.statics.slope`), so the margin
    of line ``e`` is about its level one less ``Z tan(b) (n_e . d)`` throughout the slew, ``Z``
    the crane's mean height of weight (the load's from the boom tip). Its least value over the
    lines is then least for ``d = n_e`` of the line with the least level margin: statics' least
    favourable fall line per tipping line, applied to the slew's closest line.

    Parameters
    ----------
    crane : Crane
        The crane on its slope.
    case : SlewCase
        The slew.

    Returns
    -------
    float or None

    Examples
    --------
    The lab crane's slew to the rear at 20 deg/s comes closest to its rear line:

    >>> from crane_advisor import load_spec
    >>> from crane_advisor.statics.slope import Slope
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml")).with_slope(Slope(1.0))
    >>> simulated_fall_line(crane, SlewCase(0.9144, 0.7, 0.4, 20.0))
    180.0
    """
    slope = crane.slope
    if slope.level:
        return None
    if slope.toward_deg is not None:
        return slope.toward_deg
    level = simulate_pendulum(crane.level, case, keep_trace=True)
    assert level.trace is not None
    closest = np.nanmin(crane.polygon.distances(level.trace.cop), axis=0)
    return normal_deg(crane, int(np.argmin(closest)))


def _steps(out: np.ndarray) -> Steps:
    """Every step's record (copies: :func:`_select` compacts ``out`` in place)."""
    columns = np.array(out.T)
    return Steps(time=columns[0], slew_rate=columns[2], drive_torque=columns[9], vertical_force=columns[10],
                 cop=columns[11:13].T, margin_m=columns[7], stability_margin=columns[8],
                 rope_side_force=columns[13])


@numba.njit(cache=True)
def _select(out: np.ndarray, n: int, tip_index: int, every: int) -> tuple[int, int]:
    """The ``n`` rows of ``out`` (an integrator's, one per step, tip-over at row
    ``tip_index``, -1: none) compacted in place, in time order, to the rows the trace's
    metrics need: every ``every``-th step, the last and the tip-over; and the steps at which
    the metrics that are a step's extreme take it (:func:`~crane_advisor.dynamics.result.summarize`'s
    first occurrence): the largest slew rate and tilt, and the largest slew acceleration with
    the step before it. With a value that is not finite every row stays, so that the result
    names the first. Returns the rows and the tip-over's row."""
    keep = np.zeros(n, dtype=np.bool_)
    top_rate = top_tilt = top_acceleration = -math.inf
    at_rate = at_tilt = at_acceleration = -1
    rate_before = time_before = 0.0  # at rest at the start, as summarize takes it
    for i in range(n):
        for j in range(out.shape[1]):
            if not math.isfinite(out[i, j]):
                return n, tip_index
        time, rate, tilt = out[i, 0], out[i, 2], out[i, 6]
        acceleration = abs(rate - rate_before) / (time - time_before)
        rate_before, time_before = rate, time
        if abs(rate) > top_rate:
            top_rate, at_rate = abs(rate), i
        if tilt > top_tilt:
            top_tilt, at_tilt = tilt, i
        if acceleration > top_acceleration:
            top_acceleration, at_acceleration = acceleration, i
    keep[every - 1::every] = True
    keep[n - 1] = True
    # the acceleration is the change from the step before
    for i in (tip_index, at_rate, at_tilt, at_acceleration, at_acceleration - 1):
        if i >= 0:
            keep[i] = True
    rows = 0
    for i in range(n):
        if keep[i]:
            if i == tip_index:
                tip_index = rows
            out[rows] = out[i]
            rows += 1
    return rows, tip_index


def pad_springs(model: SlewModel) -> np.ndarray:
    """The pads' springs of ``model``'s crane as the ground reaction reads them, one row each:
    x, y (m), k (N/m, :attr:`~crane_advisor.statics.subgrade.PadGround.stiffness_n_m`) and c
    (N s/m, :meth:`~crane_advisor.statics.subgrade.PadGround.damping_n_s_m` for the crane's
    mass over its pads, as the whole-crane engines take it); no rows on rigid ground
    (``crane.ground`` None).

    Parameters
    ----------
    model : SlewModel
        The slew's model.

    Returns
    -------
    numpy.ndarray
        (n, 4): x, y m, k N/m, c N s/m.

    Examples
    --------
    >>> from crane_advisor.crane_spec.loading import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> pad_springs(slew_model(crane, SlewCase(0.9144, 0.7, 0.5, 10.0))).shape
    (0, 4)
    """
    ground, pads = model.crane.ground, model.crane.pads
    if ground is None:
        return np.empty((0, 4))
    return np.column_stack([pads, np.full(len(pads), ground.stiffness_n_m),
                            np.full(len(pads), ground.damping_n_s_m(model.total_mass / len(pads)))])


def _tipping_lines(crane: Crane) -> np.ndarray:
    """The tipping lines of ``crane`` as the ground reaction reads them, one row each: outward
    normal (x, y), offset (m) and the carrier's own inertia about the line (kg m^2); built
    once per crane, since a scan runs many slews on one."""
    lines = _TIPPING_LINES.get(crane)
    if lines is None:
        lines = np.column_stack([crane.polygon.normals, crane.polygon.offsets, crane.tipping_inertia()])
        _TIPPING_LINES[crane] = lines
    return lines


def _rigid_parts(model: SlewModel) -> tuple[tuple[float, float, float, float], ...]:
    """Point masses of carrier, superstructure and boom as (kg, m, m, m): the carrier at
    (x, y, z) in the fixed frame, the slewing parts at (r, 0, z) in the slewing frame. The
    rocking inertia adds their parallel-axis terms to the carrier's own inertia; the
    slewing parts' own inertia about horizontal axes is neglected. A tuple, not an
    array: the integrators hand it to the step's ground reaction without reference
    counting."""
    crane, pose = model.crane, model.pose
    s_r, s_z = crane.superstructure_com
    cx, cy, cz = (float(c) for c in crane.carrier_com)
    return ((crane.carrier_mass, cx, cy, cz), (crane.superstructure_mass, s_r, 0.0, s_z),
            (pose.mass, pose.com_r, 0.0, pose.com_z))


def _static_moments(parts: tuple[tuple[float, float, float, float], ...],
                    model: SlewModel) -> tuple[float, float, float, float]:
    """The crane of :meth:`~crane_advisor.dynamics.model.SlewModel.static_cog`, at rest with the
    load plumb below the tip, from its rigid ``parts`` (:func:`_rigid_parts`): the carrier's
    moment (x, y), the slewing parts' and the load's moment along the boom (kg m) and the
    total mass (kg). At slew angle alpha its CoG is (carrier + along (cos, sin)) / total.
    Out of level the carrier's moment carries every weight's move to where its gravity line
    meets the pad plane (:attr:`~crane_advisor.dynamics.model.SlewModel.lean` x its height,
    the load's from the boom tip), the same at every slew angle."""
    (carrier, cx, cy, cz), (superstructure, s_r, _, s_z), (boom, b_r, _, b_z) = parts
    along = superstructure * s_r + boom * b_r + model.load * model.pose.radius
    total = carrier + superstructure + boom + model.load
    moment_x, moment_y = carrier * cx, carrier * cy
    if model.fall_line_deg is not None:
        heights = carrier * cz + superstructure * s_z + boom * b_z + model.load * model.pose.tip_z
        lean_x, lean_y = model.lean
        moment_x, moment_y = moment_x + heights * float(lean_x), moment_y + heights * float(lean_y)
    return moment_x, moment_y, along, total


def _trace(out: np.ndarray, model: SlewModel) -> Trace:
    """The trace of the integrator's rows ``out`` for ``model`` (with rigging, the payload's
    swing from the rigging's columns), each quantity's history contiguous."""
    columns = np.ascontiguousarray(out.T)
    alpha = columns[1]
    # the swings from the plumb line (out of level: from gravity's direction)
    tangential, radial, total = swing_components(from_plumb(columns[3:6].T, model.gravity), alpha)
    payload = (None if model.rigging_length is None
               else swing_components(from_plumb(columns[14:17].T, model.gravity), alpha)[2])
    return Trace(
        time=columns[0], slew_angle=alpha, slew_rate=columns[2], swing_tangential=tangential, swing_radial=radial,
        swing=total, carrier_tilt=columns[6], margin_m=columns[7], stability_margin=columns[8],
        drive_torque=columns[9], vertical_force=columns[10], cop=columns[11:13].T, payload_swing=payload,
    )
