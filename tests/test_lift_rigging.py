"""Sling legs and parts of line (crane_advisor.lift.rigging) against hand calculations, and the
two-leg bridle with its centre of gravity off the middle against an independent equilibrium
check: the sum of the forces on the load and of their moments about points other than the
hook, from the solved tensions and the pose, is zero."""

from __future__ import annotations

import math

import numpy as np
import pytest

from crane_advisor.lift.rigging import parts_needed, reeving_check, symmetric_legs, two_leg_bridle

G = 9.81


def test_two_legs_at_60_deg_carry_the_weight_over_2_sin_60():
    """Hand calculation: 5,000 kg on two legs at 60 deg from horizontal.
    W = 5000 x 9.81 = 49,050 N; T = W / (2 sin 60) = 49,050 / 1.7320508 = 28,319.0 N each.
    Tolerance 0.1 N: the hand figure is rounded to 0.1 N."""
    check = symmetric_legs(5000 * G, 60.0, [3200 * G, 3200 * G])
    assert [leg.tension_n for leg in check.legs] == pytest.approx([28319.0, 28319.0], abs=0.1)
    assert all(leg.ok for leg in check.legs)  # WLL 3.2 t = 31,392 N > 28,319 N


def test_a_leg_above_its_wll_is_not_ok_and_a_flat_leg_pulls_harder():
    """Hand calculation: 5,000 kg on two legs at 30 deg: T = 49,050 / (2 x 0.5) = 49,050 N,
    above a 3.2 t (31,392 N) WLL. A single vertical leg: T = W."""
    flat = symmetric_legs(5000 * G, 30.0, [3200 * G, 3200 * G])
    assert flat.legs[0].tension_n == pytest.approx(49050.0, rel=1e-12)
    assert not flat.legs[0].ok
    assert symmetric_legs(5000 * G, 90.0, [6000 * G]).legs[0].tension_n == pytest.approx(49050.0, rel=1e-12)


def test_four_legs_on_a_rigid_load_hang_on_two_unless_equalised():
    """Hand calculation: 2,460 kg on four legs at 60 deg. On two legs: T = 24,132.6 / (2 x
    0.8660254) = 13,932.96 N; equalised over four: half that, 6,966.48 N."""
    w = 2460 * G
    assert symmetric_legs(w, 60.0, [2000 * G] * 4).legs[0].tension_n == pytest.approx(13932.96, abs=0.01)
    assert symmetric_legs(w, 60.0, [2000 * G] * 4, equalised=True).legs[0].tension_n == pytest.approx(6966.48,
                                                                                                     abs=0.01)


def test_an_equal_bridle_with_the_cog_in_the_middle_is_the_symmetric_case():
    """Legs 4 m, attach points 4 m apart: an equilateral triangle, 60 deg legs, W / (2 sin 60)."""
    check = two_leg_bridle(100e3, (-2.0, 2.0), (4.0, 4.0), (60e3, 60e3))
    assert [leg.angle_deg for leg in check.legs] == pytest.approx([60.0, 60.0], abs=1e-9)
    assert [leg.tension_n for leg in check.legs] == pytest.approx([100e3 / (2 * math.sin(math.radians(60)))] * 2,
                                                                 rel=1e-12)
    assert check.tilt_deg == pytest.approx(0.0, abs=1e-9)
    assert check.height_m == pytest.approx(2 * math.sqrt(3), rel=1e-12)


def _pose(attach, lengths, cog):
    """The hook, attachment points and centre of gravity in the hanging pose, rebuilt here
    from the tilt the bridle reports: body frame, hook from the two circles, turned by the tilt."""
    (x1, x2), (l1, l2) = attach, lengths
    span = x2 - x1
    s = (l1**2 - l2**2 + span**2) / (2 * span)
    hook = np.array([x1 + s, math.sqrt(l1**2 - s**2)])
    return hook, np.array([x1, 0.0]), np.array([x2, 0.0]), np.array(cog)


@pytest.mark.parametrize("attach, lengths, cog", [
    ((-3.0, 2.0), (4.5, 4.0), (0.3, -0.5)),  # unequal legs, the centre of gravity off the middle and below
    ((-4.5, 5.0), (7.0, 7.3), (0.4, -0.3)),  # the steel beam of examples/lifts
    ((-2.0, 2.0), (3.0, 5.0), (0.0, 0.0)),  # equal attach points, unequal legs: the load tilts
])
def test_the_bridles_tensions_balance_the_load(attach, lengths, cog):
    """Independent check: rotate the body by the reported tilt; then the centre of gravity must
    be straight below the hook, and the tensions along the legs with the weight must sum to
    zero force and zero moment about the centre of gravity and about each attachment point.
    Tolerance 1e-9 of W (and W x 1 m): the solution is exact up to rounding."""
    w = 80e3
    check = two_leg_bridle(w, attach, lengths, (1e6, 1e6), cog)
    hook, a1, a2, c = _pose(attach, lengths, cog)
    t = math.radians(check.tilt_deg)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    hook, a1, a2, c = (rot @ p for p in (hook, a1, a2, c))
    assert c[0] == pytest.approx(hook[0], abs=1e-9)  # hangs below the hook
    forces = [(check.legs[0].tension_n * (hook - a1) / lengths[0], a1),
              (check.legs[1].tension_n * (hook - a2) / lengths[1], a2), (np.array([0.0, -w]), c)]
    total = sum(f for f, _ in forces)
    assert np.abs(total).max() <= 1e-9 * w
    for point in (c, a1, a2, np.array([10.0, -3.0])):
        moment = sum((p - point)[0] * f[1] - (p - point)[1] * f[0] for f, p in forces)
        assert abs(moment) <= 1e-9 * w
    for leg, a in zip(check.legs, (a1, a2)):  # the reported angles are the pose's
        d = hook - a
        assert leg.angle_deg == pytest.approx(math.degrees(math.atan2(d[1], abs(d[0]))), abs=1e-9)


def test_the_shorter_legs_side_carries_more():
    """With the centre of gravity nearer attach point 2, leg 2 is steeper and carries more."""
    check = two_leg_bridle(100e3, (-3.0, 2.0), (4.5, 4.0), (1e6, 1e6), (0.3, -0.5))
    assert check.legs[1].tension_n > check.legs[0].tension_n
    assert check.legs[1].angle_deg > check.legs[0].angle_deg


def test_legs_that_cannot_meet_are_refused():
    with pytest.raises(ValueError, match="cannot meet"):
        two_leg_bridle(1e3, (-2.0, 2.0), (1.0, 1.0), (1e3, 1e3))


def test_parts_of_line_against_hand_calculations():
    """Hand calculations: 20 t x 9.81 = 196.2 kN at 55 kN a line: 3.57 -> 4 parts; exactly
    110 kN at 55 kN: 2 parts (no part added for a whole quotient); 2,960 kg (29.04 kN) at
    50 kN: 1 part."""
    assert parts_needed(20000 * G, 55e3) == 4
    assert parts_needed(110e3, 55e3) == 2
    assert parts_needed(2960 * G, 50e3) == 1
    few = reeving_check(20000 * G, 55e3, 3)
    assert (few.parts_needed, few.parts_reeved, few.ok) == (4, 3, False)
    assert reeving_check(20000 * G, 55e3, 4).ok
