"""The path from pick to set (crane_advisor.lift.path): the rating along the way by the trade's
rule against the published chart's printed cells and against a brute-force scan, the
utilisation at each end, the hook's places, and a radius out of reach."""

from __future__ import annotations

import numpy as np
import pytest

from crane_advisor import Crane, load_spec
from crane_advisor.core.errors import InputError
from crane_advisor.lift.path import lift_path, path_radii
from crane_advisor.statics.rating import rate

from .conftest import SPECS


@pytest.fixture(scope="module")
def ltm() -> Crane:
    return Crane.from_spec(load_spec(SPECS / "ltm-1050-3.1.yaml"))


def test_a_path_between_listed_radii_is_rated_by_the_smaller_bracketing_cell(ltm: Crane):
    """The published LTM 1050-3.1 chart (9 t, 360 deg) prints 13.4 t at 10 m and 10.1 t at
    12 m on the 22 m boom (crane_specs/published/liebherr-ltm1050-3.1-chart.csv); a path from
    10.1 m to 11.9 m lies between them, so every place on it is rated 10.1 t, the smaller."""
    path = lift_path(ltm, 22.0, (10.1, 0.0, 2.0), (11.9, 90.0, 2.0), 5000.0)
    assert path.governing_rated_kg == 10100.0
    assert path.pick.rated_kg == path.set.rated_kg == 10100.0


def test_the_governing_rating_is_the_smallest_found_by_a_brute_force_scan(ltm: Crane):
    """Independent: rate() every 0.01 m over the path. The path's own radii (listed radii,
    midpoints, every 0.05 m) find the same minimum; tolerance 0.1 % for the model-at-radius
    source, which is continuous in the radius and sampled 5x more coarsely."""
    for boom, r1, r2 in ((22.0, 9.5, 12.5), (27.3, 9.0, 14.0), (16.7, 4.2, 7.7)):
        path = lift_path(ltm, boom, (r1, -90.0, 2.0), (r2, 0.0, 2.0), 3000.0)
        brute = min(rate(ltm, boom, float(r)).rated_kg for r in np.linspace(r1, r2, int(round((r2 - r1) / 0.01)) + 1))
        assert path.governing_rated_kg == pytest.approx(brute, rel=1e-3)
        assert path.governing_rated_kg <= min(path.pick.rated_kg, path.set.rated_kg)


def test_utilisation_at_pick_at_set_and_on_the_path(ltm: Crane):
    """Hand calculation: 2,960 kg gross; the chart prints 12.5 t at 9 m and 7.8 t at 14 m on
    the 27.3 m boom: 23.68 % at the pick, 37.95 % at the set, the set governing."""
    path = lift_path(ltm, 27.3, (9.0, -90.0, 6.5), (14.0, 0.0, 18.5), 2960.0, 20.0)
    assert (path.pick.rated_kg, path.set.rated_kg) == (12500.0, 7800.0)
    assert path.pick.utilisation == pytest.approx(0.2368, rel=1e-12)
    assert path.set.utilisation == pytest.approx(2960 / 7800, rel=1e-12)
    assert path.utilisation == pytest.approx(2960 / 7800, rel=1e-12)
    assert path.governing_radius_m == 14.0


def test_the_hooks_places_hoist_at_the_pick_slew_at_the_travel_height_and_lower_at_the_set(ltm: Crane):
    path = lift_path(ltm, 27.3, (9.0, -90.0, 6.5), (14.0, 0.0, 18.5), 2960.0, 20.0)
    first, last = path.samples[0], path.samples[-1]
    assert (first.radius_m, first.slew_deg, first.low_m, first.high_m) == (9.0, -90.0, 6.5, 20.0)
    assert (last.radius_m, last.slew_deg, last.low_m, last.high_m) == (14.0, 0.0, 18.5, 20.0)
    middle = path.samples[1:-1]
    assert all(s.low_m == s.high_m == 20.0 for s in middle)
    slews = np.array([s.slew_deg for s in middle])
    assert np.diff(slews).max() <= 1.0 + 1e-9 and slews[0] == -90.0 and slews[-1] == 0.0
    radii = np.array([s.radius_m for s in middle])  # linear in the slew angle
    assert radii == pytest.approx(9.0 + (slews + 90.0) / 90.0 * 5.0, abs=1e-12)


def test_path_radii_hold_the_listed_radii_and_the_midpoints_between(ltm: Crane):
    radii = path_radii(ltm, 11.0, 15.0)
    for r in (11.0, 12.0, 13.0, 14.0, 15.0):
        assert r in radii
    assert np.diff(radii).max() <= 0.05 + 1e-12


def test_a_set_radius_out_of_reach_names_the_field(ltm: Crane):
    with pytest.raises(InputError, match=r"^set\.radius: 40 m is out of reach for the 22 m boom"):
        lift_path(ltm, 22.0, (10.0, 0.0, 2.0), (40.0, 90.0, 2.0), 1000.0)
