"""Outrigger pad forces over a full turn: against the rectangle's hand formula at 0 and 90 deg,
force and moment balance at every angle, the 3-D equilibrium of the crane on a slope (cross
products of the gravity vector, an independent formulation of the shifted points of action),
the least favourable fall line, the mat's own weight in the pressure, and the lift's JSON,
text and figure."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from crane_advisor import Crane, load_spec
from crane_advisor.core.formatting import UnitSystem
from crane_advisor.engines import Engine
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.lift.check import check_lift
from crane_advisor.lift.request import LiftRequest
from crane_advisor.report.pad_forces import pad_forces_figure, pad_rows
from crane_advisor.report.render import lift_json
from crane_advisor.statics.ground import MAT_AREAL_MASS, Mat, Soil
from crane_advisor.statics.pads_around import pads_around
from crane_advisor.statics.slope import Slope, gravity_in_carrier_frame

from .conftest import FULL, SPECS

LTM = SPECS / "ltm-1050-3.1.yaml"
COARSE = EnvelopeSettings(scan_step=0.25, resolution=0.25, scan_limit=1.0)

#: Both sides solve the same small linear systems in floating point: agreement to 1e-9 of the
#: weight is float round-off with a wide margin (the sums are of order 1e6 N, eps 2e-16).
REL = 1e-9


@pytest.fixture(scope="module")
def at60() -> Crane:
    return Crane.from_spec(load_spec(FULL))


@pytest.fixture(scope="module")
def ltm() -> Crane:
    return Crane.from_spec(load_spec(LTM))


def _parts(crane: Crane, boom: float, radius: float, load: float, slew_deg: float) -> list[tuple[float, np.ndarray]]:
    """Each mass and its (x, y, z) as the spec gives them, the pose by hand: cos(beta) =
    (R - r_foot) / L, the boom's centre of mass at c L from the foot; the load at the tip."""
    spec = crane.spec
    a = math.radians(slew_deg)
    u = np.array([math.cos(a), math.sin(a), 0.0])
    foot_r, foot_z = spec.boom.foot
    cos_b = (radius - foot_r) / boom
    sin_b = math.sqrt(1 - cos_b**2)
    c = spec.boom.com_fraction_for(boom)
    s_r, s_z = spec.superstructure.center_of_mass
    w_r, w_z = spec.counterweight.center_of_mass
    z = np.array([0.0, 0.0, 1.0])
    return [(spec.carrier.mass, np.array(spec.carrier.center_of_mass)),
            (spec.superstructure.mass, s_r * u + s_z * z),
            (crane.counterweight_mass, w_r * u + w_z * z),
            (spec.boom.mass_for(boom), (foot_r + c * boom * cos_b) * u + (foot_z + c * boom * sin_b) * z),
            (load, radius * u + (foot_z + boom * sin_b) * z)]


def test_hand_calculation_of_the_rectangle_at_0_and_90_deg(at60: Crane):
    """The AT-60's pads are a 7.2 m x 7.2 m rectangle: R_i = W/4 + W e_x d_x,i / sum d_x^2 +
    W e_y d_y,i / sum d_y^2 about its centroid (Shapiro), with the centre of gravity summed by
    hand from the spec's masses. At 0 deg the two front pads carry the same; at 90 deg the load
    moves as much from each right pad to its left neighbour at the front as at the rear."""
    boom, radius, load = 23.0, 12.0, 8_000.0
    around = pads_around(at60, (boom,), radius, load)
    g = at60.gravity
    pads = np.asarray(at60.spec.carrier.outriggers, dtype=float)  # the spec's order
    order = [int(np.argmin(np.linalg.norm(pads - p, axis=1))) for p in around.positions_m]
    for slew in (0.0, 90.0):
        parts = _parts(at60, boom, radius, load, slew)
        mass = sum(m for m, _ in parts)
        cog = sum(m * p[:2] for m, p in parts) / mass
        d = pads - pads.mean(axis=0)
        e = cog - pads.mean(axis=0)
        w = mass * g
        hand = w / 4 + w * e[0] * d[:, 0] / (d[:, 0] ** 2).sum() + w * e[1] * d[:, 1] / (d[:, 1] ** 2).sum()
        assert hand.min() > 0  # every pad down: the formula holds
        got = around.forces_n[int(slew)]
        np.testing.assert_allclose(got, hand[order], rtol=REL)
    front = [i for i, (x, _) in enumerate(around.positions_m) if x > 0]
    left = [i for i, (_, y) in enumerate(around.positions_m) if y > 0]
    assert around.forces_n[0, front[0]] == pytest.approx(around.forces_n[0, front[1]], rel=REL)
    right = [i for i in range(4) if i not in left]
    by_x = sorted(left, key=lambda i: around.positions_m[i, 0]), sorted(right, key=lambda i: around.positions_m[i, 0])
    shifts = [around.forces_n[90, a] - around.forces_n[90, b] for a, b in zip(*by_x)]
    assert shifts[0] == pytest.approx(shifts[1], rel=REL) and shifts[0] > 0
    assert around.forces_n[0, front[0]] > around.forces_n[0, [i for i in range(4) if i not in front][0]]


def test_every_angle_carries_the_weight_and_its_moment(ltm: Crane):
    """At each of the 360 angles the reactions sum to the weight and their moment about the slew
    axis is the weight's, with the wind's F h_tip outward (moment balance about the centre)."""
    boom, radius, load, wind = 22.0, 10.0, 5_500.0, 3_000.0
    around = pads_around(ltm, (boom,), radius, load, wind)
    assert around.angles_deg.tolist() == list(range(360))
    tip_z = ltm.tip_height(boom, radius)
    for k, slew in enumerate(around.angles_deg):
        parts = _parts(ltm, boom, radius, load, float(slew))
        w = ltm.gravity * sum(m for m, _ in parts)
        u = np.array([math.cos(math.radians(slew)), math.sin(math.radians(slew))])
        moment = ltm.gravity * sum(m * p[:2] for m, p in parts) + wind * tip_z * u
        forces = around.forces_n[k]
        assert forces.sum() == pytest.approx(w, rel=REL)
        np.testing.assert_allclose(forces @ around.positions_m, moment, rtol=0, atol=REL * w * 10)
    assert around.weight_n == pytest.approx(ltm.gravity * sum(m for m, _ in _parts(ltm, boom, radius, load, 0)),
                                            rel=REL)


def test_on_a_slope_the_crane_is_in_3d_equilibrium(ltm: Crane):
    """On a 2 deg slope falling toward 30 deg the normal reactions balance every weight ``m g``
    (g the carrier-frame gravity vector) at its 3-D point: sum N = M g cos b and the moments
    about the in-plane axes through the slew axis vanish, ``sum N (y, -x) + sum (p x m g)_xy = 0``
    (pad friction acts in the pad plane and has no moment about them)."""
    slope = Slope(2.0, 30.0)
    boom, radius, load = 22.0, 10.0, 5_500.0
    around = pads_around(ltm.with_slope(slope), (boom,), radius, load)
    gvec = gravity_in_carrier_frame(slope, ltm.gravity)
    for k in (0, 77, 150, 210, 333):
        parts = _parts(ltm, boom, radius, load, float(around.angles_deg[k]))
        forces = around.forces_n[k]
        torque = sum(np.cross(p, m * gvec) for m, p in parts)
        total = sum(m for m, _ in parts) * ltm.gravity
        assert forces.sum() == pytest.approx(total * math.cos(math.radians(2.0)), rel=REL)
        assert forces @ around.positions_m[:, 1] + torque[0] == pytest.approx(0.0, abs=REL * total * 10)
        assert -(forces @ around.positions_m[:, 0]) + torque[1] == pytest.approx(0.0, abs=REL * total * 10)
    level = pads_around(ltm, (boom,), radius, load)
    assert not np.allclose(around.forces_n, level.forces_n, rtol=1e-3)  # the slope is in them


def test_no_fall_line_takes_the_least_favourable_for_each_pad(ltm: Crane):
    """With no fall line given each pad's largest force is at least that of every fall line
    every 15 deg (all pads down, the reactions are linear in the centre of gravity: the
    gradient direction is the maximum), and equal to the best of them within 0.5 %
    (15 deg apart, cos 7.5 deg = 0.991 of the gradient's shift)."""
    boom, radius, load = 22.0, 10.0, 5_500.0
    worst = pads_around(ltm.with_slope(Slope(3.0)), (boom,), radius, load).max_n
    each = np.array([pads_around(ltm.with_slope(Slope(3.0, t)), (boom,), radius, load).max_n
                     for t in range(0, 360, 15)])
    assert np.all(worst >= each.max(axis=0) * (1 - REL))
    np.testing.assert_allclose(worst, each.max(axis=0), rtol=5e-3)


def test_mat_pressure_includes_the_mats_own_weight(ltm: Crane):
    mat, soil = Mat(1.2, 1.5), Soil(150e3)
    around = pads_around(ltm, (22.0,), 10.0, 5_500.0, mat=mat, soil=soil)
    own = MAT_AREAL_MASS * 1.2 * 1.5
    assert mat.own_mass_kg == pytest.approx(own)
    hand = (around.max_n + own * ltm.gravity) / (1.2 * 1.5)
    assert around.pressures_pa is not None
    np.testing.assert_allclose(around.pressures_pa, hand, rtol=1e-12)
    assert around.ok == [bool(p <= 150e3) for p in hand]
    heavy = pads_around(ltm, (22.0,), 10.0, 5_500.0, mat=Mat(1.2, 1.5, 2_000.0), soil=soil)
    assert heavy.pressures_pa is not None and np.all(heavy.pressures_pa > around.pressures_pa)
    assert around.allowable_reaction_n == pytest.approx(150e3 * 1.8 - own * ltm.gravity)
    # the largest force per pad and its angle are read off the curve
    for i in range(4):
        assert around.max_n[i] == np.max(around.forces_n[:, i])
        assert around.forces_n[int(around.max_at_deg[i]), i] == around.max_n[i]


def test_a_crane_that_tips_somewhere_in_the_turn_says_where(at60: Crane):
    """Beyond its rating over the side the crane tips at rest at some angles: those forces are
    NaN, listed in ``tipping_deg``, and None in the JSON; a load that tips it at every angle
    leaves no largest force (None, "tips at rest"), and nothing breaks."""
    around = pads_around(at60, (11.0,), 9.0, 60_000.0)
    assert around.tipping_deg and len(around.tipping_deg) < 360
    data = around.to_dict()
    assert data["tipping_at_deg"] == around.tipping_deg
    assert data["pads"][0]["forces_n"][int(around.tipping_deg[0])] is None
    json.dumps(data, allow_nan=False)
    everywhere = pads_around(at60, (11.0,), 9.0, 500_000.0, mat=Mat(1.5, 1.5), soil=Soil(150e3))
    assert len(everywhere.tipping_deg) == 360
    data = everywhere.to_dict()
    assert {p["max_force_n"] for p in data["pads"]} == {None} and everywhere.ok == [False] * 4
    json.dumps(data, allow_nan=False)
    assert [r[1] for r in pad_rows(everywhere, UnitSystem("si"))] == ["tips at rest"] * 4
    assert pad_forces_figure(everywhere, UnitSystem("si")).axes[0].get_lines()  # drawn, empty curves


@pytest.fixture(scope="module")
def ltm_lift(ltm: Crane):
    request = LiftRequest(22.0, 10.0, 5_000.0, mat=Mat(1.2, 1.2), soil=Soil(150e3), engine=Engine.PENDULUM)
    return check_lift(ltm, request, settings=COARSE)


def test_the_lift_reports_pads_360_in_json_text_and_figure(ltm_lift, ltm: Crane):
    around = ltm_lift.pads_360
    assert around is not None
    expected = pads_around(ltm, (22.0,), 10.0, ltm_lift.hanging_kg, 0.0, Mat(1.2, 1.2), Soil(150e3))
    np.testing.assert_array_equal(around.forces_n, expected.forces_n)
    data = json.loads(json.dumps(lift_json(ltm_lift), allow_nan=False))["pads_360"]
    assert [p["name"] for p in data["pads"]] == ["1 front-left", "2 rear-left", "3 rear-right", "4 front-right"]
    for pad in data["pads"]:
        assert len(pad["slew_angles_deg"]) == len(pad["forces_n"]) == 360
        assert pad["max_force_n"] == max(pad["forces_n"])
        assert pad["forces_n"][pad["slew_angles_deg"].index(pad["max_at_deg"])] == pad["max_force_n"]
    rows = pad_rows(around, UnitSystem("si"))
    g = ltm.gravity
    for row, peak in zip(rows, around.max_n):
        assert row[1] == f"{peak / g / 1e3:.3g} t = {peak / 1e3:.3g} kN"
    imperial = pad_rows(around, UnitSystem("imperial"))
    assert all(" lb = " in r[1] and r[1].endswith(" kip") for r in imperial)
    fig = pad_forces_figure(around, UnitSystem("si"), (90.0, 180.0))
    ax = fig.axes[0]
    for i in range(4):
        line = next(a for a in ax.get_lines() if a.get_gid() == f"pad-{i + 1}")
        np.testing.assert_allclose(line.get_ydata(), around.forces_n[:, i] / g / 1e3)
        dot = next(a for a in ax.get_lines() if a.get_gid() == f"pad-{i + 1}-max")
        assert (float(dot.get_xdata()[0]), float(dot.get_ydata()[0])) == pytest.approx(
            (around.max_at_deg[i], around.max_n[i] / g / 1e3))
    assert ax.get_ylabel() == "pad force (t)"
