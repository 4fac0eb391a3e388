"""The static checks of one lift: the pad reactions over the slew sector (a rigid carrier on
equal-stiffness pads, lift-off re-solved, the wind's force at the boom tip), the pads' loads
and pressures against the ground, and the wind on the load against the chart's.
"""

from __future__ import annotations

import math

import numpy as np

from crane_advisor.lift.outcome import PadLoad, WindCheck
from crane_advisor.lift.request import SECTOR_STEP_DEG, LiftRequest
from crane_advisor.statics.crane import GROUND_CLEARANCE, Crane
from crane_advisor.statics.stability import pad_reactions
from crane_advisor.statics.wind import (
    chart_projected_area,
    chart_wind_speed,
    gust_at_height,
    gust_factor,
    permissible_wind_speed,
    wind_force,
)

__all__ = ["sector_angles", "sector_pad_loads", "pad_loads", "wind_check"]


def sector_angles(start_deg: float, end_deg: float, step_deg: float = SECTOR_STEP_DEG) -> np.ndarray:
    """Slew angles (deg) from ``start_deg`` to ``end_deg``, both ends included, at most
    ``step_deg`` apart.

    Parameters
    ----------
    start_deg, end_deg : float
        The sector, deg (either order).
    step_deg : float
        Largest spacing, deg.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> sector_angles(90.0, 92.0).tolist()
    [90.0, 91.0, 92.0]
    """
    n = max(2, int(math.ceil(abs(end_deg - start_deg) / step_deg)) + 1)
    return np.linspace(start_deg, end_deg, n)


def sector_pad_loads(crane: Crane, boom_length_m: float, radius_m: float, gross_kg: float, start_deg: float,
                     end_deg: float, wind_n: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Pad reactions (N) at each slew angle of the sector, the crane at rest with
    ``gross_kg`` hanging at the radius and the wind's ``wind_n`` (N) pulling the rope
    outward at the boom tip.

    The hanging load acts at the boom tip: its weight at the radius, and the wind's
    horizontal force at the tip height (it shifts the ground reaction outward by
    ``F h_tip / W``).

    Parameters
    ----------
    crane : Crane
        The crane, built once from its spec.
    boom_length_m, radius_m : float
        The chart cell, m.
    gross_kg : float
        Load, rigging and hook block, kg.
    start_deg, end_deg : float
        The sector, deg.
    wind_n : float
        Horizontal force on the load, N.

    Returns
    -------
    angles : ndarray, shape (n,)
        deg.
    reactions : ndarray, shape (n, n_pads)
        N, in the crane's pad order; NaN at the angles where the centre of gravity is
        outside the support polygon (the crane tips at rest: no reactions hold it).
    """
    pose = crane.pose(boom_length_m, radius_m)
    angles = sector_angles(start_deg, end_deg)
    alpha = np.radians(angles)
    masses, positions = crane.fixed_masses(pose, alpha)
    u = np.stack([np.cos(alpha), np.sin(alpha)], axis=-1)
    total = masses.sum() + gross_kg
    moment = np.einsum("k,nkj->nj", masses, positions[..., :2]) + gross_kg * radius_m * u
    cog = moment / total + (wind_n * pose.tip_z / (total * crane.gravity)) * u
    weight = total * crane.gravity
    inside = crane.polygon.margin(cog) >= 0
    reactions = np.array([pad_reactions(crane.pads, weight, c) if ok else np.full(len(crane.pads), np.nan)
                          for c, ok in zip(cog, inside)])
    return angles, reactions


def wind_check(crane: Crane, request: LiftRequest, hanging: float) -> WindCheck:
    """The wind on this load against the chart's (makers' method, EN 13000): the 3-s gust
    at boom-tip height (given, or from the mean at 10 m by the makers' profile) against the
    permissible one for this load, and the force of the gust at the load's height.

    Parameters
    ----------
    crane : Crane
        The crane with the lift's rope (its chart wind speed for the boom, its tip height).
    request : LiftRequest
        The lift (wind, sail area, drag coefficient, boom and radius).
    hanging : float
        The hoist load: load, rigging and hook block, kg.

    Returns
    -------
    WindCheck
    """
    cw = request.drag_coefficient
    assumed = request.sail_area_m2 is None
    area = chart_projected_area(hanging, cw) if request.sail_area_m2 is None else request.sail_area_m2
    chart_v = chart_wind_speed(crane, request.boom_length_m)
    permissible = permissible_wind_speed(chart_v, hanging, cw * area)
    tip = crane.tip_height(request.boom_length_m, request.radius_m)
    # the load's height; where it would rest on the ground (refused), the clearance a load needs
    load = max(tip - crane.hanging_length, GROUND_CLEARANCE * crane.hanging_length)
    mean = request.wind_mean_m_s
    gust = request.wind_m_s if mean is None else gust_at_height(tip, mean_10m_m_s=mean)
    at_load = None if gust is None else gust_at_height(load, gust_m_s=gust, gust_height_m=tip)
    force = 0.0 if at_load is None else wind_force(at_load, area, cw)
    ok = None if gust is None else gust <= permissible * (1 + 1e-12)
    return WindCheck(gust, permissible, chart_v, area, cw * area, assumed, force, ok, mean, tip, load, at_load,
                     permissible / gust_factor(tip))


def pad_loads(crane: Crane, request: LiftRequest, lengths: tuple[float, ...], hanging: float,
              wind_n: float) -> tuple[list[PadLoad], float | None]:
    """Each pad's largest reaction over the sector, on the worst of the listed boom
    ``lengths`` (the boom, or the two bracketing a boom between listed lengths), or no pads
    and the first slew angle (deg) at which the crane tips at rest.

    Parameters
    ----------
    crane : Crane
        The crane with the lift's rope.
    request : LiftRequest
        The lift (radius, sector, mat, soil).
    lengths : tuple of float
        Listed boom lengths, m.
    hanging : float
        Load, rigging and hook block, kg.
    wind_n : float
        Horizontal force on the load, N.

    Returns
    -------
    pads : list of PadLoad
    tips_at : float or None
        deg.
    """
    per_boom = [sector_pad_loads(crane, length, request.radius_m, hanging, request.start_deg, request.end_deg,
                                 wind_n) for length in lengths]
    angles = per_boom[0][0]
    reactions = np.stack([r for _, r in per_boom])  # (boom, angle, pad)
    tipping = np.isnan(reactions[:, :, 0]).any(axis=0)
    if tipping.any():
        return [], float(angles[np.argmax(tipping)])
    high, low = reactions.max(axis=0), reactions.min(axis=0)
    pads = []
    for i, (x, y) in enumerate(crane.pads):
        k = int(np.argmax(high[:, i]))
        reaction = float(high[k, i])
        pressure = None if request.mat is None else request.mat.ground_pressure(reaction, crane.gravity)
        ok = None if pressure is None or request.soil is None else pressure <= request.soil.allowable_pa
        m = int(np.argmin(low[:, i]))
        pads.append(PadLoad(float(x), float(y), reaction, float(angles[k]), float(low[m, i]),
                            float(angles[m]), pressure, ok))
    return pads, None
