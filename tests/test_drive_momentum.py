"""The reduced-order engine's slew drive against a conservation law: with the drive at its
torque limit, the angular momentum about the slew axis of the slewing body and the hanging
load changes by the drive's torque alone (gravity is parallel to the axis, the rope's force
is internal), ``H(t) = J w + sum m (p x p')_z = integral of tau dt`` from rest.

The drive meets the load through the rope: as the tip accelerates at ``R alpha''`` along
``e_t``, a rope leaning by ``r_t = r . e_t`` across the boom pulls harder by
``(m / l) R alpha'' r_t`` and its torque on the tip changes by ``-m (R r_t / l)^2 alpha''``:
the load's share of the inertia the drive meets. A drive that took the rope's torque at zero
acceleration (as this engine's did) gained or lost that torque every step: on the AT-60 at
41 m / 24 m, rated load, 11 deg/s unshaped (the drive saturated for the first 3.4 s, the rope
leaning up to 11 deg), the momentum was 2.8 % off the impulse, and 2.9-3.0 % at 1/2 and 1/4
of the step: a modelling error, not a discretisation one. It set the engine's lift-off speed
there at 12.07 deg/s where PyBullet and MuJoCo give 11.48 and 11.56 (now 11.56).

What is left is the explicit step's: the drive takes the rope's torque at the step's start
while the load's RK4 sees it change over the step, first order in the step (0.62, 0.31,
0.16 % at 0.01, 0.005, 0.0025 s), so that the errors at dt and dt / 2 extrapolate to zero
(Richardson: ``2 e(dt / 2) - e(dt)``, measured 2e-5 of the impulse).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from crane_advisor import Crane, load_spec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.model import slew_model
from crane_advisor.engines import pendulum_double, simulate
from crane_advisor.engines.pendulum import simulate_pendulum

from .conftest import ENGINES, FULL

#: The explicit step's error at the spec's 0.01 s, relative to the impulse (measured 0.63 %
#: single, 0.56 % double; the zero-acceleration torque gave 2.8 and 2.7 %).
STEP_ERROR = 0.008

#: The first-order error extrapolated to a zero step, relative to the impulse: what is left
#: is second order and the trace's central differences (measured 2e-5 single, 1.5e-5 double).
EXTRAPOLATED = 5e-4


def _momentum_error(crane: Crane, case: SlewCase) -> tuple[np.ndarray, np.ndarray]:
    """Times (s) and ``(H - impulse) / (tau_max t)`` of the slew ``case`` from rest while the
    drive stays at its torque limit, H from the kept trace: the load's position from the
    rope's swing angles and length, its velocity by central differences."""
    model = slew_model(crane, case)
    trace = simulate_pendulum(crane, case, keep_trace=True).trace
    alpha, time = trace.slew_angle, trace.time
    tan_t, tan_r = np.tan(trace.swing_tangential), np.tan(trace.swing_radial)
    down = model.rope_length / np.sqrt(1.0 + tan_t**2 + tan_r**2)
    across, out = down * tan_t, model.pose.radius + down * tan_r
    px, py = out * np.cos(alpha) - across * np.sin(alpha), out * np.sin(alpha) + across * np.cos(alpha)
    momentum = model.slew_inertia * trace.slew_rate + model.load * (px * np.gradient(py, time)
                                                                     - py * np.gradient(px, time))
    impulse = np.cumsum(trace.drive_torque) * model.dt
    saturated = int(np.argmin(np.abs(trace.drive_torque) >= model.max_torque))
    assert saturated * model.dt > 3.0  # the case keeps the drive at its limit
    rows = slice(1, saturated - 1)  # central differences inside the saturated stretch
    return time[rows], (momentum[rows] - impulse[rows]) / (model.max_torque * time[rows])


def test_a_saturated_drive_changes_the_slew_momentum_by_its_torque_alone():
    crane = Crane.from_spec(load_spec(FULL))
    case = SlewCase(41.0, 24.0, 9000.0, 11.0)
    time, coarse = _momentum_error(crane, case)
    fine_time, fine = _momentum_error(crane, case.with_(time_step_s=0.005))
    assert np.abs(coarse).max() <= STEP_ERROR
    common = np.isin(np.round(fine_time, 6), np.round(time, 6))
    assert np.abs(2.0 * fine[common] - coarse[: common.sum()]).max() <= EXTRAPOLATED


def _double_error(dt: float) -> np.ndarray:
    """``(H - impulse) / (tau_max t)`` of the rigged load's step (hook block and payload on the
    AT-60 at 41 m / 24 m: 12 m rope, 450 kg hook block, 3 m rigging, 8,550 kg payload), the
    drive asked for far more than it gives for 3 s from rest; H from the steps' own
    velocities."""
    inertia, radius, height = 1190125.8, 24.0, 34.905295513357295  # AT-60, 41 m boom at 24 m
    rope, rigging, hook, payload, tau_max = 12.0, 3.0, 450.0, 8550.0, 250e3
    y = np.array([0.0, radius, height - rope, 0, 0, 0, 0.0, radius, height - rope - rigging, 0, 0, 0])
    alpha, omega = math.pi / 2, 0.0
    errors = []
    for k in range(1, int(round(3.0 / dt)) + 1):
        alpha, omega, tau, _ = pendulum_double._advance_double(
            y, alpha, omega, 10.0, dt, radius, height, rope, rigging, hook, payload, (0.0, 0.0, -9.81), 0.0, inertia,
            tau_max, 0.0, math.inf, (0.0,) * 6, 0.0)  # level: gravity down, no torque of the slewing parts'
        # weight; standing: no rocking
        assert tau == tau_max
        momentum = inertia * omega + hook * (y[0] * y[4] - y[1] * y[3]) + payload * (y[6] * y[10] - y[7] * y[9])
        errors.append(momentum / (tau_max * k * dt) - 1.0)
    return np.array(errors)


def test_a_saturated_drive_changes_the_rigged_loads_momentum_by_its_torque_alone():
    coarse, fine = _double_error(0.01), _double_error(0.005)
    assert np.abs(coarse).max() <= STEP_ERROR
    assert np.abs(2.0 * fine[1::2] - coarse).max() <= EXTRAPOLATED


@pytest.mark.parametrize("engine", [e for e in ENGINES if e.values[0].value == "mujoco"])
def test_the_saturated_slew_meets_mujocos(engine):
    """The AT-60 slew above at 11 deg/s, the drive at its limit 12-13 s of it, the load
    dragging the superstructure: the reduced-order engine's least stability margin and peak
    radial swing are MuJoCo's (0.0144 and 0.0142, 9.31 and 9.36 deg; with the torque at zero
    acceleration they were 0.063 and 9.09 deg). Within 0.01 of margin (a scan's resolution
    near the lift-off at 0.001) and 1 % of swing: the explicit step's momentum error is 0.6 %."""
    crane = Crane.from_spec(load_spec(FULL))
    case = SlewCase(41.0, 24.0, 9000.0, 11.0)
    pendulum = simulate(crane, case, "pendulum", refine=False)
    mujoco = simulate(crane, case, engine, refine=False)
    assert pendulum.min_stability_margin == pytest.approx(mujoco.min_stability_margin, abs=0.01)
    assert pendulum.min_margin_time_s == pytest.approx(mujoco.min_margin_time_s, abs=0.1)
    assert pendulum.peak_swing_radial_deg == pytest.approx(mujoco.peak_swing_radial_deg, rel=0.01)
