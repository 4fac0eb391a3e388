"""The boom's side-load limit: the largest horizontal force across the boom's plane at the
tip (:mod:`crane_advisor.dynamics.steps`, ``peak_side_load_n``) an advised slew may put on it,
and its name beside the slew outcomes (:class:`AdviceLimit`).

**The limit.** The spec's ``boom.side_load`` (N at the tip; one value, or one per boom length,
the smaller of the two bracketing lengths' for a boom between them). Where the spec gives
none (no data sheet in the repository gives one), the side load of the boom's own design case
for the slew drive: the drive's torque limit starting a slew from rest with the rated load of
the cell hanging plumb, by rigid-body kinetics (the way EN 13001-2 has loads from drive
forces computed, "with rigid body kinetic models", before its dynamic factor phi_5, taken
here as 1). The drive then accelerates the crane at ``eta = tau_max / J`` (the slewing inertia
with the rated load) and, with the load plumb at rest, the side force at the tip peaks at
(:mod:`crane_advisor.dynamics.steps`)::

    F_limit = eta (m_b k_b + 2 m_rated R)

(``m_b k_b`` the boom's tip-equivalent, ``k_b`` :func:`~crane_advisor.dynamics.steps.boom_side_factor`;
the load's pull doubles by its own swing). A boom whose drive can do this must be built for
it; a slew that bends the boom more (a hard stop into a swing, a lighter load accelerated
harder) is past what the drive's design case covers. An engineering default, said so in every
output that uses it.

Not used: the 2 % of the rated load's weight that SAE J1093 (analytical procedure for
latticed booms) applies as a side load at the tip (tnlab.org, "SAE J1093-2020: analytical
procedure for latticed crane boom systems"). It is a structural check's load (a rope 1.15 deg
out of plumb across the boom), not a slewing limit: measured, every unshaped slew of the lab
crane (0.45 kg at 0.7 m, 3-30 deg/s: 2.83-2.85 N against 0.096 N) and of the AT-60 (12 t at
23 m / 12 m, 0.66-6.6 deg/s: 13.4-15.4 kN against 3.41 kN) would exceed it, where makers let
such slews be made.

**Beside the outcomes.** The side load is not an outcome of the slew
(:class:`~crane_advisor.dynamics.outcome.Outcome`): a slew whose side load passes the limit
may have ended ``ok`` for the crane. An advised speed needs both: an ``ok`` slew that kept
the reserve, and a peak side load within the limit. The speed the side load limits is
labelled ``side_load`` (:data:`AdviceLimit.SIDE_LOAD`) where a limit says what set it
(``limited_by``); a slew that failed as a slew names its outcome there instead (what
happened to the crane comes first).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from crane_advisor.dynamics.model import drive_acceleration
from crane_advisor.dynamics.steps import boom_side_factor
from crane_advisor.statics.crane import Crane

__all__ = ["DEFAULT_SOURCE", "AdviceLimit", "SideLoadLimit", "side_load_limit", "design_side_load", "within"]

#: How outputs state the default.
DEFAULT_SOURCE = ("the spec gives no boom.side_load: the drive's design case assumed, its torque limit starting"
                  " the rated load from rest, eta (m_b k_b + 2 m R); an engineering default, not the maker's limit")


class AdviceLimit(StrEnum):
    """A limit on an advised speed that is not an outcome of the slew (module docstring); it
    reads like an :class:`~crane_advisor.dynamics.outcome.Outcome` (``value``, ``words``,
    ``failure``, ``is_tip_over``).

    >>> AdviceLimit("side_load").words, AdviceLimit.SIDE_LOAD.failure, AdviceLimit.SIDE_LOAD.is_tip_over
    ('boom side load over its limit', True, False)
    """

    SIDE_LOAD = "side_load"

    @property
    def failure(self) -> bool:
        """A speed past the limit cannot be advised."""
        return True

    @property
    def is_tip_over(self) -> bool:
        """Never a tip-over."""
        return False

    @property
    def words(self) -> str:
        """The limit in words."""
        return "boom side load over its limit"


@dataclass(frozen=True)
class SideLoadLimit:
    """The side-load limit of one lift or chart cell.

    Attributes
    ----------
    newtons : float
        N at the tip (``inf``: none, the cell is not rated and the spec gives none).
    default : bool
        The spec gives none: the drive's design case (:func:`design_side_load`).
    """

    newtons: float
    default: bool


def design_side_load(crane: Crane, boom_length: float, radius: float, rated_kg: float) -> float:
    """The default limit (module docstring): the side force at the tip when the drive's torque
    limit starts the crane from rest with ``rated_kg`` hanging plumb at ``radius``, N,
    ``eta (m_b k_b + 2 m R)``.

    Parameters
    ----------
    crane : Crane
        The crane.
    boom_length : float
        A listed boom length, m.
    radius : float
        m.
    rated_kg : float
        The cell's rated load, kg.

    Returns
    -------
    float

    Examples
    --------
    >>> from crane_advisor import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> round(design_side_load(crane, 0.9144, 0.7, 0.488), 3)
    3.783
    """
    pose = crane.pose(boom_length, radius)
    eta = drive_acceleration(crane, crane.slewing_inertia(pose) + rated_kg * radius**2)
    boom = pose.mass * boom_side_factor(pose, crane.spec.boom.foot[0])
    return eta * (boom + 2.0 * rated_kg * pose.tip_r)


def side_load_limit(crane: Crane, booms: tuple[float, ...], length: float, radius: float,
                    rated_kg: float | None) -> SideLoadLimit:
    """The side-load limit at the tip of a ``length`` m boom at ``radius`` rated ``rated_kg``
    (module docstring): the spec's at ``length``, else the drive's design case, the smaller
    over the listed ``booms`` the lift is checked on.

    Parameters
    ----------
    crane : Crane
        The crane.
    booms : tuple of float
        The listed boom lengths checked: ``length`` itself, or the two that bracket it, m.
    length : float
        The boom's length, m, within the listed lengths.
    radius : float
        m.
    rated_kg : float or None
        The cell's rated load, kg (None: not rated).

    Returns
    -------
    SideLoadLimit

    Examples
    --------
    >>> from crane_advisor import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> limit = side_load_limit(crane, (0.9144,), 0.9144, 0.7, 0.488)
    >>> round(limit.newtons, 3), limit.default
    (3.783, True)
    """
    given = crane.spec.boom.side_load_for(length)
    if given is not None:
        return SideLoadLimit(given, False)
    if rated_kg is None:
        return SideLoadLimit(math.inf, True)
    return SideLoadLimit(min(design_side_load(crane, boom, radius, rated_kg) for boom in booms), True)


def within(peak_side_load_n: float, limit: SideLoadLimit) -> bool:
    """Whether a slew's peak side load (N) is within ``limit`` (at it counts as within).

    Parameters
    ----------
    peak_side_load_n : float
        The slew's ``peak_side_load_n``, N.
    limit : SideLoadLimit
        The limit.

    Returns
    -------
    bool

    Examples
    --------
    >>> within(99.0, SideLoadLimit(100.0, False)), within(101.0, SideLoadLimit(100.0, False))
    (True, False)
    """
    return peak_side_load_n <= limit.newtons
