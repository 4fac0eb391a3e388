"""Outrigger pad reactions over a full turn: each pad's reaction normal to the pad plane at
every slew angle from 0 to 359 deg (1 deg apart), the crane at rest with its load hanging at
the radius, the largest per pad and where it occurs, and the pressure under each pad's mat,
the mat's own weight included, against the ground's allowable.

The carrier is rigid on equal-stiffness pads (:func:`~crane_advisor.statics.stability.pad_reactions`:
reactions linear over the pad positions, Shapiro, *Cranes and Derricks*; a pad that would
pull lifts off). Every weight acts where its gravity line meets the pad plane
(:mod:`crane_advisor.statics.slope`): carrier, superstructure with counterweight, and boom at
``p_xy + p_z tan(b) d``, the hanging load where the plumb line from the boom tip does,
``tip_xy + z_tip tan(b) d``, each with its normal weight ``m g cos b``; ``d`` is the fall
line. With no fall line given, each pad is taken with the fall line that raises its reaction
fastest: the gradient of its all-pads-down linear reaction ``R_i = a + b x + c y`` with
respect to the centre of gravity. A horizontal wind force ``F`` on the load, radially
outward at the boom tip's height ``h``, moves the centre of gravity outward by ``F h / W``
(as in :func:`crane_advisor.lift.static_checks.sector_pad_loads`).

These are the reactions at rest: a slew's start and stop load a pad beyond them (the lift's
dynamic pad reaction, :mod:`crane_advisor.lift.ground`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from crane_advisor.statics.crane import Crane
from crane_advisor.statics.ground import Mat, Soil
from crane_advisor.statics.stability import pad_reactions

__all__ = ["FULL_TURN_STEP_DEG", "PadsAround", "pads_around", "pad_name", "steepest_fall_lines"]

#: Spacing of the slew angles of a full turn, deg.
FULL_TURN_STEP_DEG = 1.0

_DIRECTIONS = ("front", "front-left", "left", "rear-left", "rear", "rear-right", "right", "front-right")


def pad_name(index: int, x_m: float, y_m: float) -> str:
    """A pad's name: its number (1-based, the crane's anticlockwise order) and where it
    stands from the centre of the pads (x forward, y left).

    Parameters
    ----------
    index : int
        0-based position in the crane's pad order.
    x_m, y_m : float
        The pad centre from the centre of the pads, m.

    Returns
    -------
    str

    Examples
    --------
    >>> pad_name(0, 3.9, -3.6), pad_name(2, -3.3, 3.6)
    ('1 front-right', '3 rear-left')
    """
    angle = math.degrees(math.atan2(y_m, x_m)) % 360
    return f"{index + 1} {_DIRECTIONS[int(((angle + 22.5) % 360) // 45)]}"


def steepest_fall_lines(pads: np.ndarray) -> np.ndarray:
    """Per pad, the unit direction in which moving the centre of gravity raises its reaction
    fastest with every pad down: the (x, y) part of row ``i`` of ``B (B^T B)^-1``,
    ``B = [1, x, y]`` over the pads (the linear reactions' gradient).

    Parameters
    ----------
    pads : ndarray, shape (n, 2)
        Pad centres, m.

    Returns
    -------
    ndarray, shape (n, 2)

    Examples
    --------
    >>> square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    >>> (steepest_fall_lines(square) * math.sqrt(2)).round(12).tolist()
    [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]
    """
    basis = np.column_stack([np.ones(len(pads)), np.asarray(pads, dtype=float)])
    gradient = (basis @ np.linalg.inv(basis.T @ basis))[:, 1:]
    return np.asarray(gradient / np.linalg.norm(gradient, axis=1, keepdims=True))


@dataclass(frozen=True, eq=False)
class PadsAround:
    """Each pad's reaction over a full turn (module docstring).

    Attributes
    ----------
    names : tuple of str
        The pads' names (:func:`pad_name`), in the crane's pad order.
    positions_m : ndarray, shape (n_pads, 2)
        Pad centres, m.
    angles_deg : ndarray, shape (n_angles,)
        Slew angles, deg (0 = boom over the front, anticlockwise seen from above).
    forces_n : ndarray, shape (n_angles, n_pads)
        Reactions normal to the pad plane, N; NaN where the crane tips at rest (no reaction
        holds it); the larger of the two bracketing booms for a boom between listed lengths.
    weight_n : float
        The normal weight the pads carry, N: ``(M_crane + m_hanging) g cos b``.
    gravity : float
        m/s^2.
    mat : Mat or None
        The mat under each pad (None: none given).
    soil : Soil or None
        The ground (None: not given).
    slope_deg : float
        The pad plane's inclination, deg.
    """

    names: tuple[str, ...]
    positions_m: np.ndarray
    angles_deg: np.ndarray
    forces_n: np.ndarray
    weight_n: float
    gravity: float
    mat: Mat | None = None
    soil: Soil | None = None
    slope_deg: float = 0.0

    @property
    def tipping_deg(self) -> list[float]:
        """The slew angles (deg) at which the crane tips at rest."""
        return [float(a) for a in self.angles_deg[np.isnan(self.forces_n).any(axis=1)]]

    @property
    def max_n(self) -> np.ndarray:
        """Per pad, the largest reaction over the turn, N (NaN: the crane tips at every angle)."""
        held = np.where(np.isnan(self.forces_n), -np.inf, self.forces_n).max(axis=0)
        return np.asarray(np.where(np.isfinite(held), held, np.nan))

    @property
    def max_at_deg(self) -> np.ndarray:
        """Per pad, the slew angle of its largest reaction, deg (the first where it repeats;
        NaN: the crane tips at every angle)."""
        at = self.angles_deg[np.where(np.isnan(self.forces_n), -np.inf, self.forces_n).argmax(axis=0)]
        return np.asarray(np.where(np.isnan(self.max_n), np.nan, at))

    @property
    def pressures_pa(self) -> np.ndarray | None:
        """Per pad, the ground pressure under its mat at its largest reaction, the mat's own
        weight included, Pa (None: no mat; NaN: no reaction holds the crane)."""
        if self.mat is None:
            return None
        return np.array([self.mat.ground_pressure(float(r), self.gravity) for r in self.max_n])

    @property
    def allowable_reaction_n(self) -> float | None:
        """The largest pad reaction the mat spreads within the soil's allowable, N:
        ``p_allow w l - m_mat g`` (None: no mat or no soil)."""
        if self.mat is None or self.soil is None:
            return None
        return self.soil.allowable_pa * self.mat.area_m2 - self.mat.own_mass_kg * self.gravity

    @property
    def ok(self) -> list[bool] | None:
        """Per pad, its largest pressure within the soil's allowable (None: not checked)."""
        pressures = self.pressures_pa
        if pressures is None or self.soil is None:
            return None
        return [bool(p <= self.soil.allowable_pa * (1 + 1e-12)) for p in pressures]  # NaN: not ok

    def to_dict(self) -> dict[str, Any]:
        """The reactions as plain data for JSON (units in the names; NaN as None).

        Returns
        -------
        dict
        """
        pressures, ok = self.pressures_pa, self.ok
        angles = [float(a) for a in self.angles_deg]
        pads = []
        for i, name in enumerate(self.names):
            column = self.forces_n[:, i]
            pads.append({
                "name": name, "x_m": float(self.positions_m[i, 0]), "y_m": float(self.positions_m[i, 1]),
                "slew_angles_deg": angles,
                "forces_n": [_number(f) for f in column],
                "max_force_n": _number(self.max_n[i]), "max_at_deg": _number(self.max_at_deg[i]),
                "pressure_pa": None if pressures is None else _number(pressures[i]),
                "ok": None if ok is None else ok[i],
            })
        return {
            "basis": "at rest, every 1 deg of a full turn; reactions normal to the pad plane; mat weight in the"
                     " pressure",
            "weight_n": self.weight_n,
            "slope_deg": self.slope_deg,
            "mat_mass_kg": None if self.mat is None else self.mat.own_mass_kg,
            "allowable_pa": None if self.soil is None else self.soil.allowable_pa,
            "tipping_at_deg": self.tipping_deg,
            "pads": pads,
        }


def _number(value: float) -> float | None:
    """``value`` for JSON: None for NaN."""
    return None if math.isnan(value) else float(value)


def _solve(crane: Crane, weight: float, cog: np.ndarray) -> np.ndarray:
    """(n_angles, n_pads) reactions (N) of ``weight`` at each centre of gravity ``cog``; NaN
    where it lies outside the support polygon (the crane tips)."""
    return np.array([pad_reactions(crane.pads, weight, c) if crane.polygon.margin(c) >= 0
                     else np.full(len(crane.pads), np.nan) for c in cog])


def _reactions(crane: Crane, length: float, radius: float, hanging_kg: float, wind_n: float,
               alpha: np.ndarray) -> np.ndarray:
    """(n_angles, n_pads) reactions (N) on one boom, the slope's fall line resolved per pad
    where none is given; NaN where the crane tips."""
    pose = crane.pose(length, radius)
    masses, positions = crane.fixed_masses(pose, alpha)
    u = np.stack([np.cos(alpha), np.sin(alpha)], axis=-1)
    total = masses.sum() + hanging_kg
    slope = crane.slope
    weight = total * crane.gravity * math.cos(math.radians(slope.angle_deg))
    level_moment = np.einsum("k,nkj->nj", masses, positions[..., :2]) + hanging_kg * radius * u
    height_moment = masses @ positions[..., 2].T + hanging_kg * pose.tip_z  # (n_angles,) kg m of height
    wind_shift = (wind_n * pose.tip_z / weight) * u

    def cog(d: np.ndarray) -> np.ndarray:
        return np.asarray((level_moment + slope.tan * height_moment[:, None] * d) / total + wind_shift)

    if slope.level or slope.toward_deg is not None:
        t = math.radians(slope.toward_deg or 0.0)
        return _solve(crane, weight, cog(np.array([math.cos(t), math.sin(t)])))
    lines = steepest_fall_lines(crane.pads)
    return np.column_stack([_solve(crane, weight, cog(d))[:, i] for i, d in enumerate(lines)])


def pads_around(crane: Crane, lengths: tuple[float, ...], radius_m: float, hanging_kg: float, wind_n: float = 0.0,
                mat: Mat | None = None, soil: Soil | None = None,
                step_deg: float = FULL_TURN_STEP_DEG) -> PadsAround:
    """Each pad's reaction over a full turn (module docstring).

    Parameters
    ----------
    crane : Crane
        The crane in its configuration, on its slope.
    lengths : tuple of float
        Listed boom lengths, m: the boom, or the two bracketing a boom between listed lengths
        (the larger reaction at each angle governs).
    radius_m : float
        Working radius, m.
    hanging_kg : float
        Load, rigging and hook block, kg.
    wind_n : float
        Horizontal force on the load, radially outward at the boom tip, N.
    mat : Mat, optional
        The mat under each pad.
    soil : Soil, optional
        The ground's allowable pressure.
    step_deg : float
        Spacing of the slew angles, deg.

    Returns
    -------
    PadsAround

    Examples
    --------
    >>> from crane_advisor.crane_spec.loading import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/at-60t.yaml"))
    >>> around = pads_around(crane, (11.0,), 6.0, 10_000.0)
    >>> around.angles_deg[[0, -1]].tolist(), round(float(around.forces_n[0].sum() / around.weight_n), 12)
    ([0.0, 359.0], 1.0)
    """
    angles = np.arange(0.0, 360.0, step_deg)
    alpha = np.radians(angles)
    per_boom = np.stack([_reactions(crane, length, radius_m, hanging_kg, wind_n, alpha) for length in lengths])
    forces = per_boom.max(axis=0)  # NaN where either boom tips
    pose = crane.pose(lengths[0], radius_m)
    masses, _ = crane.fixed_masses(pose, 0.0)
    weight = (float(masses.sum()) + hanging_kg) * crane.gravity * math.cos(math.radians(crane.slope.angle_deg))
    centre = crane.pads.mean(axis=0)
    names = tuple(pad_name(i, float(x), float(y)) for i, (x, y) in enumerate(crane.pads - centre))
    return PadsAround(names, np.array(crane.pads, dtype=float), angles, forces, weight, crane.gravity, mat, soil,
                      crane.slope.angle_deg)
