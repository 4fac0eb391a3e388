"""Clearances (crane_advisor.lift.clearance) against hand geometry: the distance functions on
cases worked by hand and against brute-force sampling, OSHA 1926.1408 Table A, and the
clearances of a lift on the LTM 1050-3.1 to a roof and a power line worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from crane_advisor import Crane, load_spec
from crane_advisor.core.errors import InputError
from crane_advisor.lift.clearance import (
    LoadShape,
    approach_distance,
    check_hook_heights,
    clearances,
    cylinder_box_distance,
    segment_box_distance,
    segment_segment_distance,
)
from crane_advisor.lift.path import lift_path
from crane_advisor.lift.plan_file import BoxObstacle, PowerLine

from .conftest import SPECS

UNIT_BOX = (np.zeros(3), np.ones(3))


@pytest.fixture(scope="module")
def ltm() -> Crane:
    return Crane.from_spec(load_spec(SPECS / "ltm-1050-3.1.yaml"))


def test_segment_to_box_by_hand():
    """A horizontal segment 1 m beside the unit box: 1 m. The segment (3, 0, 3)-(0, 3, 3):
    2 m above the box, and in plan the box's corner (1, 1) is 1/sqrt(2) from the line
    x + y = 3: sqrt(4 + 1/2) = 2.12132 m. A segment through the box: 0."""
    assert segment_box_distance(np.array([2.0, 2, 0.5]), np.array([2.0, -2, 0.5]), *UNIT_BOX) == pytest.approx(1.0)
    assert segment_box_distance(np.array([3.0, 0, 3]), np.array([0.0, 3, 3]), *UNIT_BOX) == pytest.approx(
        math.sqrt(4.5), abs=1e-9)
    assert segment_box_distance(np.array([-1.0, 0.5, 0.5]), np.array([2.0, 0.5, 0.5]), *UNIT_BOX) == 0.0


def test_segment_to_box_degenerate_by_hand():
    """A segment along an axis (no knot on the other two): the vertical rope from (3, 0, 5) down
    to (3, 0, -5) passes the box's face x = 1 at 2 m. A point (both ends the same): its distance
    to the nearest corner, (2, 2, 2) - (1, 1, 1): sqrt(3). A segment ending on a face: 0."""
    assert segment_box_distance(np.array([3.0, 0, 5]), np.array([3.0, 0, -5]), *UNIT_BOX) == 2.0
    point = np.array([2.0, 2, 2])
    assert segment_box_distance(point, point, *UNIT_BOX) == pytest.approx(math.sqrt(3), abs=1e-15)
    assert segment_box_distance(np.array([4.0, 0, 0]), np.array([1.0, 0, 0]), *UNIT_BOX) == 0.0


@pytest.mark.parametrize("seed", range(5))
def test_segment_to_box_matches_dense_sampling(seed):
    """Independent: the smallest distance of 200,001 points along the segment (spacing under
    5e-5 of its length: the sampled minimum is within that of the true one)."""
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-4, 4, 3), rng.uniform(-4, 4, 3)
    lo = rng.uniform(-1, 0, 3)
    hi = lo + rng.uniform(0.5, 2, 3)
    t = np.linspace(0, 1, 200_001)[:, None]
    points = a + t * (b - a)
    gap = np.maximum(np.maximum(lo - points, points - hi), 0.0)
    brute = np.sqrt((gap**2).sum(axis=1)).min()
    assert segment_box_distance(a, b, lo, hi) == pytest.approx(brute, abs=5e-5 * np.linalg.norm(b - a) + 1e-12)
    assert segment_box_distance(a, b, lo, hi) <= brute + 1e-12  # exact: never above a sampled point


@pytest.mark.parametrize("seed", range(20))
def test_segment_to_box_matches_a_bounded_minimiser(seed):
    """Independent: scipy's bounded scalar minimiser of the (convex) distance along the segment,
    to 1e-10 of the parameter, on random segments and boxes; the exact answer is never above it
    and within 1e-9 m of it (the minimiser's step times the segment's length, 8 m at most, and
    the square root's slope)."""
    rng = np.random.default_rng(100 + seed)
    a, b = rng.uniform(-4, 4, 3), rng.uniform(-4, 4, 3)
    lo = rng.uniform(-1, 0, 3)
    hi = lo + rng.uniform(0.5, 2, 3)

    def distance(t: float) -> float:
        point = a + t * (b - a)
        return float(np.linalg.norm(point - np.clip(point, lo, hi)))

    found = minimize_scalar(distance, bounds=(0.0, 1.0), method="bounded", options={"xatol": 1e-10})
    reference = min(found.fun, distance(0.0), distance(1.0))
    assert segment_box_distance(a, b, lo, hi) == pytest.approx(reference, abs=1e-9)
    assert segment_box_distance(a, b, lo, hi) <= reference + 1e-12


def test_segment_to_segment_by_hand():
    """Perpendicular skew segments 5 m apart; parallel ones 2 m apart and overlapping; a
    segment pointing at another's end, 1 m short of it."""
    z = np.zeros(3)
    assert segment_segment_distance(z, np.array([2.0, 0, 0]), np.array([1.0, -1, 5]), np.array([1.0, 1, 5])) == 5.0
    assert segment_segment_distance(z, np.array([4.0, 0, 0]), np.array([1.0, 2, 0]),
                                    np.array([3.0, 2, 0])) == pytest.approx(2.0)
    assert segment_segment_distance(z, np.array([1.0, 0, 0]), np.array([2.0, 0, 0]),
                                    np.array([5.0, 0, 0])) == pytest.approx(1.0)


def test_upright_cylinder_to_box_by_hand():
    """Cylinder radius 1 at the origin, 5-6 m high; box x 2-3, y -1-1, 0-2 m: plan gap 2 - 1
    = 1 m, height gap 5 - 2 = 3 m: sqrt(10). Over the box's top inside its plan: the height gap."""
    box = (np.array([2.0, -1, 0]), np.array([3.0, 1, 2]))
    assert cylinder_box_distance(np.zeros(2), 1.0, 5.0, 6.0, *box) == pytest.approx(math.sqrt(10))
    assert cylinder_box_distance(np.array([2.5, 0]), 1.0, 2.7, 4.0, *box) == pytest.approx(0.7)


def test_osha_table_a():
    """OSHA 29 CFR 1926.1408 Table A: up to 50 kV 10 ft, to 200 kV 15 ft, to 350 kV 20 ft, to
    500 kV 25 ft, to 750 kV 35 ft, to 1,000 kV 45 ft; above, the utility's figure."""
    feet = [(11e3, 10), (50e3, 10), (132e3, 15), (275e3, 20), (400e3, 25), (735e3, 35), (1000e3, 45)]
    for volts, ft in feet:
        assert approach_distance(volts) == pytest.approx(ft * 0.3048, rel=1e-12)
    with pytest.raises(InputError, match="utility"):
        approach_distance(1.2e6)


def _roof_and_line(line_x: float) -> tuple[BoxObstacle, PowerLine]:
    roof = BoxObstacle(name="roof", footprint=((10.3, -12.0), (30.0, 12.0)), top=12.0)
    line = PowerLine(name="11 kV", start=(line_x, -30.0), end=(line_x, 30.0), height=10.0, voltage=11e3)
    return roof, line


def test_a_lifts_clearances_by_hand(ltm: Crane):
    """The LTM on the 27.3 m boom slews the hook at 8 m from slew 0 to 10 deg at 14 m; the load
    (radius 1 m, 1 m high, hanging right at the hook) is 7-8 m up. A power line along y at
    x = 18 m, 10 m up: at slew 0 the load's axis is 4 m away in plan and its top 2 m below:
    hypot(4, 2) - 1 = 3.472 m, the rope 4 m, the boom farther (11.9 m): the load governs, at
    slew 0 (slewing away only adds distance); more than OSHA's 10 ft (3.048 m) for 11 kV. A
    building 12 m high from x = 10.3 m: the hook at 8 m over x = 14 m is inside it: 0."""
    path = lift_path(ltm, 27.3, (14.0, 0.0, 8.0), (14.0, 10.0, 8.0), 2000.0)
    building, power = _roof_and_line(18.0)
    roof, line = clearances(ltm, 27.3, path, LoadShape(1.0, 1.0, 0.0), [building], [power], 1.0)
    assert line.clearance_m == pytest.approx(math.hypot(4.0, 2.0) - 1.0, abs=1e-9)
    assert (line.part, line.slew_deg, line.ok) == ("load", 0.0, True)
    assert line.required_m == pytest.approx(3.048)
    assert roof.clearance_m == 0.0 and not roof.ok and roof.part in ("rope", "load")  # inside the building
    closer = clearances(ltm, 27.3, path, LoadShape(1.0, 1.0, 0.0), [], [_roof_and_line(17.5)[1]], 1.0)[0]
    assert closer.clearance_m == pytest.approx(math.hypot(3.5, 2.0) - 1.0, abs=1e-9)  # 3.031 m < 3.048 m
    assert not closer.ok


def test_the_load_over_a_roof_by_hand(ltm: Crane):
    """The rooftop unit of examples/lifts at its set: hook 18.5 m, four legs at 60 deg from
    horizontal to the ends of a 4.2 m unit: rigging 2.1 tan 60 = 3.637 m, the unit 1.6 m high:
    its bottom 18.5 - 3.637 - 1.6 = 13.263 m, 1.263 m over the 12 m roof."""
    rigging = 2.1 * math.tan(math.radians(60))
    path = lift_path(ltm, 27.3, (9.0, -90.0, 6.5), (14.0, 0.0, 18.5), 2960.0, 20.0)
    roof = _roof_and_line(18.0)[0]
    found = clearances(ltm, 27.3, path, LoadShape(math.hypot(4.2, 2.2) / 2, 1.6, rigging), [roof], [], 1.0)[0]
    assert found.clearance_m == pytest.approx(18.5 - rigging - 1.6 - 12.0, abs=1e-9)
    assert (found.part, found.slew_deg, found.ok) == ("load", 0.0, True)


def test_a_hook_above_the_boom_tip_names_the_field(ltm: Crane):
    tip = ltm.tip_height(27.3, 14.0)
    path = lift_path(ltm, 27.3, (9.0, -90.0, 6.5), (14.0, 0.0, tip + 0.1), 2960.0)
    with pytest.raises(InputError, match=r"^set\.hook_height: the hook at .* would be at or above the boom tip"):
        check_hook_heights(ltm, 27.3, path)
