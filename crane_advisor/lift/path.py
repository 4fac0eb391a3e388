"""The path of a lift from the pick to the set, and its rating along the way.

The hook is hoisted at the pick from its pick height to the travel height, slewed from the
pick's slew angle to the set's with the radius changing linearly with the slew angle (the
boom luffed or telescoped on the way), and lowered at the set. The rating is read at every
radius the path passes, by the trade's rule (:func:`crane_advisor.statics.rating.rate`:
between listed radii, the smallest bracketing listed rating): at both ends, at every listed
radius of the model and published charts between them, half-way between each two of those
(where the rule gives the bracket's smaller rating), and every
:data:`RADIUS_STEP_M` (the model at this radius is continuous in the radius). The smallest
rating governs; the utilisation is given at the pick, at the set and where it governs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from crane_advisor.core.errors import InputError
from crane_advisor.lift.static_checks import sector_angles
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.rating import rate

__all__ = ["RADIUS_STEP_M", "PathEnd", "PathSample", "LiftPath", "boom_angle_deg", "path_radii", "lift_path"]

#: Largest spacing of the radii at which the path is rated, m.
RADIUS_STEP_M = 0.05


@dataclass(frozen=True)
class PathEnd:
    """The hook at the pick or the set.

    Attributes
    ----------
    radius_m, slew_deg, hook_height_m : float
        m, deg, m.
    rated_kg : float or None
        The rating there, kg (None: not rated).
    utilisation : float or None
        Gross load / rating there.
    boom_angle_deg : float
        The boom's elevation, deg: ``acos((R - r_foot) / L)``.
    tip_height_m : float
        The boom tip's height, m: ``z_foot + L sin(beta)``.
    """

    radius_m: float
    slew_deg: float
    hook_height_m: float
    rated_kg: float | None
    utilisation: float | None
    boom_angle_deg: float
    tip_height_m: float


@dataclass(frozen=True)
class PathSample:
    """One place of the hook on the path: its radius, slew angle, and the heights it passes
    there (the hoist at the pick and the lowering at the set span a range).

    Attributes
    ----------
    radius_m, slew_deg : float
        m, deg.
    low_m, high_m : float
        The hook's lowest and highest height there, m.
    """

    radius_m: float
    slew_deg: float
    low_m: float
    high_m: float


@dataclass(frozen=True)
class LiftPath:
    """The lift's path and its rating.

    Attributes
    ----------
    pick, set : PathEnd
    travel_height_m : float
        The hook's height during the slew, m.
    governing_radius_m : float
        Where the smallest rating is (the larger radius of equal ones), m.
    governing_rated_kg : float or None
        The smallest rating on the path, kg (None: somewhere not rated).
    samples : tuple of PathSample
        The hook's places, pick to set.
    gross_kg : float
        The gross load the chart counts, kg.
    """

    pick: PathEnd
    set: PathEnd
    travel_height_m: float
    governing_radius_m: float
    governing_rated_kg: float | None
    samples: tuple[PathSample, ...]
    gross_kg: float

    @property
    def utilisation(self) -> float | None:
        """The largest utilisation on the path: gross / the governing rating (None: somewhere
        not rated)."""
        return None if self.governing_rated_kg is None else self.gross_kg / self.governing_rated_kg


def boom_angle_deg(crane: Crane, boom_length_m: float, radius_m: float) -> float:
    """The boom's elevation above horizontal at ``radius_m``, deg: ``acos((R - r_foot) / L)``
    for a boom of any length (listed or between listed ones).

    Parameters
    ----------
    crane : Crane
        The crane (its boom foot).
    boom_length_m, radius_m : float
        m.

    Returns
    -------
    float

    Examples
    --------
    >>> from crane_advisor.crane_spec import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/ltm-1050-3.1.yaml"))  # foot pin 1.2 m behind the axis
    >>> round(boom_angle_deg(crane, 27.3, 14.0), 2)
    56.17
    """
    foot_r = crane.spec.boom.foot[0]
    return math.degrees(math.acos(min(1.0, max(-1.0, (radius_m - foot_r) / boom_length_m))))


def path_radii(crane: Crane, start_m: float, end_m: float) -> np.ndarray:
    """The radii between ``start_m`` and ``end_m`` (either order) at which the path is rated
    (module docstring), increasing.

    Parameters
    ----------
    crane : Crane
        The crane (its model chart's and published chart's radii).
    start_m, end_m : float
        m.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> from crane_advisor.crane_spec import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/ltm-1050-3.1.yaml"))
    >>> radii = path_radii(crane, 9.5, 10.5)
    >>> len(radii), 10.0 in radii, 9.75 in radii
    (21, True, True)
    """
    low, high = sorted((start_m, end_m))
    listed = set(crane.chart_radii)
    chart = crane.published_chart
    if chart is not None:
        listed |= set(chart.radii_m)
    inside = sorted({low, high} | {r for r in listed if low < r < high})
    halves = [(a + b) / 2 for a, b in zip(inside, inside[1:])]
    steps = max(1, math.ceil((high - low) / RADIUS_STEP_M))
    return np.unique(np.concatenate([inside, halves, np.linspace(low, high, steps + 1)]))


def lift_path(crane: Crane, boom_length_m: float, pick: tuple[float, float, float], set_: tuple[float, float, float],
              gross_kg: float, travel_height_m: float | None = None) -> LiftPath:
    """Rate the path from ``pick`` to ``set_`` (module docstring).

    Parameters
    ----------
    crane : Crane
        The crane in its configuration, on its slope.
    boom_length_m : float
        m.
    pick, set_ : (float, float, float)
        Radius (m), slew angle (deg) and hook height (m) at the pick and at the set.
    gross_kg : float
        The gross load the chart counts, kg.
    travel_height_m : float, optional
        The hook's height during the slew (default: the higher of pick and set), m.

    Returns
    -------
    LiftPath

    Raises
    ------
    InputError
        For a radius the boom does not reach (naming ``pick.radius`` or ``set.radius``).
    """
    for (radius, _, _), name in ((pick, "pick.radius"), (set_, "set.radius")):
        if not crane.reaches(boom_length_m, radius):
            low, high = crane.radius_range(boom_length_m)
            raise InputError(f"{name}: {radius:g} m is out of reach for the {boom_length_m:g} m boom: it reaches"
                             f" {low:.3g} m to {high:.3g} m within the elevation limits")
    travel = max(pick[2], set_[2]) if travel_height_m is None else travel_height_m
    ratings = [(float(r), rate(crane, boom_length_m, float(r)).rated_kg) for r in path_radii(crane, pick[0], set_[0])]
    unrated = [r for r, kg in ratings if kg is None]
    if unrated:
        governing_r, governing_kg = unrated[0], None
    else:
        governing_r, governing_kg = min(ratings, key=lambda x: (x[1], -x[0]))

    def end(where: tuple[float, float, float]) -> PathEnd:
        rated = rate(crane, boom_length_m, where[0]).rated_kg
        return PathEnd(where[0], where[1], where[2], rated, None if rated is None else gross_kg / rated,
                       boom_angle_deg(crane, boom_length_m, where[0]), crane.tip_height(boom_length_m, where[0]))

    angles = sector_angles(pick[1], set_[1])
    fraction = (angles - pick[1]) / (set_[1] - pick[1])
    steps = max(1, math.ceil(abs(set_[0] - pick[0]) / (5 * RADIUS_STEP_M)))  # the clearance: every 0.25 m too
    fraction = np.unique(np.concatenate([fraction, np.linspace(0.0, 1.0, steps + 1)]))
    samples = [PathSample(pick[0], pick[1], min(pick[2], travel), max(pick[2], travel))]
    samples += [PathSample(pick[0] + f * (set_[0] - pick[0]), pick[1] + f * (set_[1] - pick[1]), travel, travel)
                for f in fraction]
    samples.append(PathSample(set_[0], set_[1], min(set_[2], travel), max(set_[2], travel)))
    return LiftPath(end(pick), end(set_), travel, governing_r, governing_kg, tuple(samples), gross_kg)
