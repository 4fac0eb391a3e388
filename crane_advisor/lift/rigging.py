"""The rigging of a lift: each sling leg's tension against its working load limit, and the
parts of line the hoist needs.

* **Symmetric legs** (n legs at one angle ``a`` from horizontal): the vertical components
  carry the weight, ``T = W / (n sin a)`` (the sling makers' leg-angle rule, e.g. ASME B30.9
  and the LEEA code of practice). A rigid load on three or four legs may hang on two of
  them (the legs are never exactly as long as the geometry needs): unless the rigging is
  ``equalised``, ``n`` is taken as 2 for more than two legs.
* **A two-leg bridle with the centre of gravity off the middle** (legs of lengths L1, L2
  attached at x1, x2 along the load): the two legs and the line between the attachment
  points are a rigid triangle, so the load and its slings hang as one rigid body from the
  hook, turned until the centre of gravity is straight below the hook. With the legs'
  unit vectors e1, e2 (attachment to hook) in that pose, force balance
  ``T1 e1 + T2 e2 = (0, W)`` gives the tensions; the moment balance holds because every
  force's line passes through the hook or (the weight) straight below it. Equal legs with
  the centre of gravity in the middle give ``W / (2 sin a)`` again.
* **Angles**: a leg below 60 deg from horizontal is warned of (its tension is above
  1.15 W/n: the planning rule of this tool), below 30 deg refused (2 W/n and more: the
  largest included angle of 120 deg, 60 deg from vertical, that the LEEA code of practice
  allows a multi-leg sling).
* **Reeving**: parts of line needed = ``ceil(W_hanging / P)`` for the single-line pull
  ``P`` the maker permits (the makers' reeving tables divide so; the sheave losses are in
  the permitted pull), against the parts reeved.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["LegTension", "SlingCheck", "ReevingCheck", "WARN_ANGLE_DEG", "REFUSE_ANGLE_DEG", "symmetric_legs",
           "two_leg_bridle", "parts_needed", "reeving_check"]

#: Below this leg angle from horizontal a leg is warned of, deg.
WARN_ANGLE_DEG = 60.0
#: Below this leg angle from horizontal the lift is refused, deg.
REFUSE_ANGLE_DEG = 30.0


@dataclass(frozen=True)
class LegTension:
    """One sling leg in the lift.

    Attributes
    ----------
    angle_deg : float
        From horizontal, deg.
    tension_n : float
        N.
    wll_n : float
        Its working load limit as a force, N.
    """

    angle_deg: float
    tension_n: float
    wll_n: float

    @property
    def ok(self) -> bool:
        """Within its working load limit."""
        return self.tension_n <= self.wll_n * (1 + 1e-12)


@dataclass(frozen=True)
class SlingCheck:
    """The legs of the rigging.

    Attributes
    ----------
    legs : tuple of LegTension
    carrying : int
        Legs taken to carry the load.
    tilt_deg : float
        The load's tilt along its length as it hangs, deg (0: level).
    height_m : float or None
        The hook's height above the highest attachment point, m (None: not known from the
        legs' angles alone).
    """

    legs: tuple[LegTension, ...]
    carrying: int
    tilt_deg: float = 0.0
    height_m: float | None = None


@dataclass(frozen=True)
class ReevingCheck:
    """The hoist's parts of line.

    Attributes
    ----------
    line_pull_n : float
        The permitted single-line pull, N.
    parts_needed : int
    parts_reeved : int
    """

    line_pull_n: float
    parts_needed: int
    parts_reeved: int

    @property
    def ok(self) -> bool:
        """Enough parts reeved."""
        return self.parts_needed <= self.parts_reeved


def symmetric_legs(weight_n: float, angle_deg: float, wll_n: list[float], equalised: bool = False) -> SlingCheck:
    """Legs of a symmetric bridle at one angle: ``T = W / (n sin a)`` (module docstring).

    Parameters
    ----------
    weight_n : float
        The weight below the hook the legs carry, N.
    angle_deg : float
        Leg angle from horizontal, deg, in (0, 90].
    wll_n : list of float
        Each leg's working load limit, N.
    equalised : bool
        Every leg of a 3- or 4-leg bridle shares the load (otherwise 2 carry it).

    Returns
    -------
    SlingCheck

    Examples
    --------
    >>> check = symmetric_legs(100e3, 60.0, [60e3, 60e3])
    >>> round(check.legs[0].tension_n, 1), check.legs[0].ok
    (57735.0, True)
    """
    n = len(wll_n)
    carrying = n if equalised or n <= 2 else 2
    tension = weight_n / (carrying * math.sin(math.radians(angle_deg)))
    return SlingCheck(tuple(LegTension(angle_deg, tension, w) for w in wll_n), carrying)


def two_leg_bridle(weight_n: float, attach_m: tuple[float, float], length_m: tuple[float, float],
                   wll_n: tuple[float, float], cog_m: tuple[float, float] = (0.0, 0.0)) -> SlingCheck:
    """A two-leg bridle with the centre of gravity anywhere (module docstring): the pose in
    which the centre of gravity hangs below the hook, then the force balance.

    Parameters
    ----------
    weight_n : float
        N.
    attach_m : (float, float)
        The attachment points along the load from its middle, m (distinct).
    length_m : (float, float)
        The legs' lengths, hook to attachment, m (they must meet over the span).
    wll_n : (float, float)
        Working load limits, N.
    cog_m : (float, float)
        The centre of gravity along the load from its middle and its height above the
        attachment points, m.

    Returns
    -------
    SlingCheck
        Legs in the order given.

    Raises
    ------
    ValueError
        For legs that cannot meet over the span, or a pose in which a leg would pull
        downward (the centre of gravity far outside the attachment points).

    Examples
    --------
    >>> check = two_leg_bridle(100e3, (-2.0, 2.0), (4.0, 4.0), (60e3, 60e3))
    >>> [round(leg.angle_deg, 3) for leg in check.legs], round(check.legs[0].tension_n, 1)
    ([60.0, 60.0], 57735.0)
    """
    a1, a2 = (np.array([x, 0.0]) for x in attach_m)
    l1, l2 = length_m
    span = float(np.linalg.norm(a2 - a1))
    if not (span > 0 and abs(l1 - l2) < span < l1 + l2):
        raise ValueError(f"legs of {l1:g} m and {l2:g} m cannot meet over attach points {span:g} m apart")
    along = (a2 - a1) / span
    up = np.array([-along[1], along[0]]) if along[0] > 0 else np.array([along[1], -along[0]])
    s = (l1**2 - l2**2 + span**2) / (2 * span)
    hook = a1 + s * along + math.sqrt(l1**2 - s**2) * up
    cog = np.array(cog_m)
    hang = cog - hook
    turn = -math.pi / 2 - math.atan2(hang[1], hang[0])  # the centre of gravity straight below the hook
    c, sn = math.cos(turn), math.sin(turn)
    rotate = np.array([[c, -sn], [sn, c]])
    units = [rotate @ (hook - a) / length for a, length in ((a1, l1), (a2, l2))]
    if min(u[1] for u in units) <= 0:
        raise ValueError("the centre of gravity is so far outside the attachment points that a leg would hang below"
                         " horizontal")
    tensions = np.linalg.solve(np.column_stack(units), np.array([0.0, weight_n]))
    angles = [math.degrees(math.atan2(u[1], abs(u[0]))) for u in units]
    tilt = math.degrees(math.remainder(turn, 2 * math.pi))
    height = min(float((rotate @ (hook - a))[1]) for a in (a1, a2))
    return SlingCheck(tuple(LegTension(angle, float(t), w) for angle, t, w in zip(angles, tensions, wll_n)), 2,
                      tilt, height)


def parts_needed(weight_n: float, line_pull_n: float) -> int:
    """Parts of line that carry ``weight_n`` at no more than ``line_pull_n`` each:
    ``ceil(W / P)`` (a quotient within 1e-9 of a whole number is that number).

    Parameters
    ----------
    weight_n, line_pull_n : float
        N.

    Returns
    -------
    int

    Examples
    --------
    >>> parts_needed(9.81 * 20000, 55e3), parts_needed(110e3, 55e3)
    (4, 2)
    """
    return max(1, math.ceil(weight_n / line_pull_n - 1e-9))


def reeving_check(weight_n: float, line_pull_n: float, parts_reeved: int) -> ReevingCheck:
    """The parts of line needed for ``weight_n`` against those reeved.

    Parameters
    ----------
    weight_n : float
        Everything on the hoist rope: load, rigging and hook block, N.
    line_pull_n : float
        The permitted single-line pull, N.
    parts_reeved : int
        Parts of line reeved.

    Returns
    -------
    ReevingCheck
    """
    return ReevingCheck(line_pull_n, parts_needed(weight_n, line_pull_n), parts_reeved)
