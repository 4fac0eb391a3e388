"""The ground under the pads for one lift: the largest pad reaction the mats must carry, the
static one over the sector or the dynamic one of a recommended slew, whichever is larger, and
its pressure against the soil's allowable.

The static reaction is the crane's at rest over the slew sector (:mod:`crane_advisor.lift.static_checks`);
the dynamic one is the largest pad reaction of the recommended slews (shaped and unshaped),
held over the contact time (:func:`crane_advisor.dynamics.steps.peak_pad_reaction`: a rigid
carrier on equal pads, every step). A slew's start and stop move the centre of pressure and so
load a pad beyond its static reaction; the mat check takes the larger and says which governed.
"""

from __future__ import annotations

from crane_advisor.lift.outcome import PadGround, PadLoad, SpeedLimits
from crane_advisor.lift.request import LiftRequest

__all__ = ["pad_ground"]


def pad_ground(pads: list[PadLoad], request: LiftRequest, limits: list[SpeedLimits | None],
               gravity: float) -> PadGround | None:
    """The pad reaction the mats are checked with (module docstring); None without pads.

    Parameters
    ----------
    pads : list of PadLoad
        The static pad loads over the sector.
    request : LiftRequest
        The lift (its mat and soil).
    limits : list of SpeedLimits or None
        Each command's limits (their recommended slews).
    gravity : float
        m/s^2: the mat's own weight adds to the pad's reaction on the ground.

    Returns
    -------
    PadGround or None
    """
    if not pads:
        return None
    static = max(p.reaction_n for p in pads)
    dynamic = speed = command = None
    for each in limits:
        at = None if each is None else each.at_recommended
        if at is None or at.peak_pad_reaction_n is None or each is None:
            continue
        if dynamic is None or at.peak_pad_reaction_n > dynamic:
            dynamic, speed, command = at.peak_pad_reaction_n, each.recommended_deg_s, each.command
    ground = PadGround(static, dynamic, speed, command, None, None)
    if request.mat is None:
        return ground
    pressure = request.mat.ground_pressure(ground.reaction_n, gravity)
    ok = None if request.soil is None else pressure <= request.soil.allowable_pa
    return PadGround(static, dynamic, speed, command, pressure, ok)
