"""The engines agree on cranes nobody tuned them for: random plausible cranes
(:mod:`tests.crane_factory`, lab and full scale), unshaped slews at 50, 100 and 150 % of
each crane's drive max at the rated load of a stability-governed radius.

Measured with ``benchmarks/engine_agreement.py 40`` (117 slews): the reduced-order engine
and PyBullet agree on 116 tip verdicts (99.1 %); where both slews finish, peak swing
differs by 0.27 % (median), 3.3 % (95th percentile). The test takes the first 16 cranes
and asks for what a model of this kind must give: at least 95 % of verdicts, and a 95th
percentile swing difference within 5 %."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

from engine_agreement import compare  # noqa: E402

from .conftest import ENGINES  # noqa: E402


def test_pendulum_and_pybullet_agree_on_random_cranes():
    out = compare(range(16), ("pendulum", "pybullet"))
    assert out["total"] >= 30  # enough cranes have a stability-governed radius with the load clear
    assert out["agree"] >= 0.95 * out["total"], out["disagreements"]
    assert np.percentile(out["swing"], 95) <= 0.05
    # PyBullet once reported "not tipped" with a margin of -1 (no ground contact at a sample):
    # the ground reaction is now averaged over each sample interval
    assert out["airborne_not_tipped"] == 0


@pytest.mark.parametrize("engine", [e for e in ENGINES if e.values[0].value == "mujoco"])
def test_mujoco_and_pybullet_agree_on_random_cranes(engine):
    """The two whole-crane engines, built separately, on the same random cranes."""
    out = compare(range(8), ("mujoco", "pybullet"))
    assert out["agree"] >= 0.95 * out["total"], out["disagreements"]
    assert np.percentile(out["swing"], 95) <= 0.02


RT30 = Path(__file__).resolve().parent / "data" / "rt-30t.yaml"


@pytest.mark.parametrize("radius", [7.0, 8.0, 10.0])
def test_the_tall_rough_terrain_crane_rocks_and_lands_in_both_engines(radius):
    """The 31 m boom of the RT-30 on its 6 m rope at 11 deg/s (half its drive max), rated
    load: PyBullet and MuJoCo rock the carrier (0.06-0.19 deg) and land; the reduced-order
    engine tipped until its rocking carrier counted the rope's line of action pivoting about
    the inertial load, the load at the tip and the boom's own inertia (the pivot now comes from
    the load integrated below the tip the rocking moves: with the tip held still it tips at
    7 m again, a mutant of tests/mutants.py)."""
    from crane_advisor import Crane, load_spec
    from crane_advisor.dynamics.case import SlewCase
    from crane_advisor.engines import simulate
    from crane_advisor.statics.chart import chart_cell

    crane = Crane.from_spec(load_spec(RT30))
    case = SlewCase(31.0, radius, chart_cell(crane, 31.0, radius).rated_load_kg, 11.0)
    pendulum, pybullet = simulate(crane, case, "pendulum"), simulate(crane, case, "pybullet")
    assert not pybullet.tipped and pybullet.lift_off_time_s is not None  # it does rock
    assert pendulum.tipped == pybullet.tipped


LTM = Path(__file__).resolve().parents[1] / "crane_specs" / "ltm-1050-3.1.yaml"


@pytest.mark.parametrize("rigging", [None, 2.0], ids=["one-pendulum", "hook-and-rigging"])
@pytest.mark.parametrize("speed, tipped", [(24.5, False), (27.0, True)])
def test_the_rocking_carrier_moves_the_boom_tip_under_the_load(speed, tipped, rigging):
    """The LTM 1050-3.1 at 11.4 m / 7 m with its rated 21.5 t, unshaped at about three times
    its drive max: the carrier lifts and rocks with the load's rope leaning 10 deg out, and the
    load drags the braking slew drive. PyBullet and MuJoCo tip from 25.84 deg/s (bisected to
    0.5 %). The reduced-order engine tipped from 24.36 deg/s while its rocking carrier left the
    boom tip where it stood under the load and counted the load at the tip's height inside the
    tipping line (a plumb rope); with the tip moving out by height x tilt under the load and
    the load at its rope's distance from the line it tips from 26.05 deg/s (+0.8 %). At 24.5
    deg/s (0.6 % above the old threshold) the peak tilts are 0.2105 (reduced-order) and 0.2140
    deg (PyBullet), against the 0.25 deg of a tip-over; 27.0 deg/s is above every engine's
    threshold. The same with a 500 kg hook block on 4 m of rope and the payload 2 m below it
    (the double pendulum, at 4 ms to resolve its second mode): 0.2103 and 0.2104 deg. The
    tilts must agree within 3 % (measured 1.6 %; before 21 % apart at 24 deg/s)."""
    from crane_advisor import Crane, load_spec
    from crane_advisor.dynamics.case import SlewCase
    from crane_advisor.engines import simulate

    crane = Crane.from_spec(load_spec(LTM))
    case = SlewCase(11.4, 7.0, 21500.0, speed)
    if rigging is not None:
        crane = crane.with_hoist(rope_length=crane.rope_length - rigging, rigging_length=rigging, hook_mass=500.0)
        case = case.with_(time_step_s=0.004)
    pendulum, pybullet = simulate(crane, case, "pendulum"), simulate(crane, case, "pybullet")
    assert pendulum.lift_off_time_s is not None and pybullet.lift_off_time_s is not None
    assert (pendulum.outcome.value, pybullet.outcome.value) == (("tipped",) * 2 if tipped else ("lifted",) * 2)
    if not tipped:  # a tipped slew stops at the tip-over tilt
        assert pendulum.max_carrier_tilt_deg == pytest.approx(pybullet.max_carrier_tilt_deg, rel=0.03)
