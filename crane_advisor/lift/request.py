"""One planned lift as asked (:class:`LiftRequest`), and the reasons a lift can be refused
(:class:`Reason`, :class:`Finding`: each with the numbers it rests on, in SI).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from crane_advisor.core.errors import InputError
from crane_advisor.dynamics.outcome import DEFAULT_RESERVE
from crane_advisor.engines import Engine
from crane_advisor.envelope.settings import MAX_RESERVE, MIN_RESERVE
from crane_advisor.shapers import ShaperType, default_param_items
from crane_advisor.statics.ground import Mat, Soil
from crane_advisor.statics.wind import DRAG_COEFFICIENT

__all__ = ["DEFAULT_RESERVE", "MIN_RESERVE", "MAX_RESERVE", "SECTOR_STEP_DEG", "LiftRequest", "Reason", "Finding"]





#: Slew-angle sampling of the sector's pad reactions, deg.
SECTOR_STEP_DEG = 1.0


@dataclass(frozen=True)
class LiftRequest:
    """One planned lift.

    Attributes
    ----------
    boom_length_m, radius_m : float
        Where the load is lifted, m; the boom length may lie between listed ones (a
        telescopic boom extended part-way), rated by the bracketing listed booms.
    load_kg : float
        The payload, kg.
    rigging_kg : float
        Slings, spreader and other rigging below the hook, kg.
    rope_m : float or None
        Actual rope length, boom-tip sheave to the payload's centre of mass, m (None: the spec's).
    start_deg, end_deg : float
        The slew sector, deg.
    wind_m_s : float or None
        The 3-second gust at boom-tip height, m/s: the chart's basis (None: see
        ``wind_mean_m_s``; neither: no wind in the check).
    wind_mean_m_s : float or None
        Instead, the 10-minute mean wind at 10 m (anemometer, forecast, Beaufort), m/s,
        turned into the gust at the tip and at the load by the makers' profile
        (:func:`crane_advisor.statics.wind.gust_factor`).
    sail_area_m2 : float or None
        The load's projected area facing the wind, m^2 (None: the chart's assumption,
        1.2 m^2/t of wind resistance area).
    drag_coefficient : float
        c_w of the load.
    mat : Mat or None
        The outrigger mats (None: pressures not computed).
    soil : Soil or None
        The ground's allowable bearing pressure (None: not checked).
    reserve : float
        Stability reserve of the advice, a fraction of the static margin.
    engine : Engine
        Simulation engine of the dynamic check.
    shaper, shaper_params : ShaperType, tuple of (str, float)
        The shaped command's shaper and its design parameters.
    hoist_to_m : float or None
        The rope at the end of a hoist during the lift, m (None: no hoist): where the shaper
        must be re-set on the way, and whether the load clears the ground at the end.
    interpolate : bool
        Also report each chart's rating interpolated between listed values (labelled:
        only where the manufacturer permits it, e.g. through the LMI). The decision uses the
        trade's rule either way.
    uncalibrated : bool
        Check the lift on a spec whose ratings are the model's guess, not the maker's chart
        (refused otherwise); every output then says so.
    """

    boom_length_m: float
    radius_m: float
    load_kg: float
    rigging_kg: float = 0.0
    rope_m: float | None = None
    start_deg: float = 90.0
    end_deg: float = 180.0
    wind_m_s: float | None = None
    wind_mean_m_s: float | None = None
    sail_area_m2: float | None = None
    drag_coefficient: float = DRAG_COEFFICIENT
    mat: Mat | None = None
    soil: Soil | None = None
    reserve: float = DEFAULT_RESERVE
    engine: Engine = Engine.PYBULLET
    shaper: ShaperType = ShaperType.MUMZV
    shaper_params: tuple[tuple[str, float], ...] = field(default_factory=default_param_items)
    hoist_to_m: float | None = None
    interpolate: bool = False
    uncalibrated: bool = False

    def __post_init__(self) -> None:
        if not (math.isfinite(self.load_kg) and self.load_kg > 0):
            raise InputError(f"load: must be a positive mass, got {self.load_kg!r} kg")
        if not (math.isfinite(self.rigging_kg) and self.rigging_kg >= 0):
            raise InputError(f"rigging: must be a mass of at least 0 kg, got {self.rigging_kg!r}")
        if not (math.isfinite(self.reserve) and MIN_RESERVE <= self.reserve <= MAX_RESERVE):
            raise InputError(f"--reserve: must lie in [{MIN_RESERVE:g}, {MAX_RESERVE:g}] of the static margin (below"
                             f" {MIN_RESERVE:g} the engines' own disagreement on the margin would be all the advice"
                             f" keeps), got {self.reserve!r}")
        if self.wind_m_s is not None and self.wind_mean_m_s is not None:
            raise InputError("--wind-mean: give the gust at the tip (--wind) or the mean wind at 10 m, not both")
        if self.sail_area_m2 is not None and not (math.isfinite(self.sail_area_m2) and self.sail_area_m2 > 0):
            raise InputError(f"sail area: must be a positive area, got {self.sail_area_m2!r} m^2")
        if not (math.isfinite(self.drag_coefficient) and 0.1 <= self.drag_coefficient <= 3.0):
            raise InputError(f"drag coefficient: must lie in [0.1, 3], got {self.drag_coefficient!r}")
        if self.hoist_to_m is not None and not (math.isfinite(self.hoist_to_m) and self.hoist_to_m > 0):
            raise InputError(f"--hoist-to: must be a positive rope length, got {self.hoist_to_m!r} m")
        if self.start_deg == self.end_deg:
            raise InputError("slew: --from and --to must differ")


class Reason(StrEnum):
    """Why a lift is not permitted."""

    NOT_RATED = "not_rated"
    ABOVE_CHART = "above_chart"
    TIPS_AT_REST = "tips_at_rest"
    GROUND = "ground"
    WIND = "wind"
    NO_SAFE_SPEED = "no_safe_speed"
    NOT_SIMULATED = "not_simulated"
    # the lift file's checks (:mod:`crane_advisor.lift.plan_check`)
    SLING_ANGLE = "sling_angle"  #: a leg's ``angle_deg`` below ``limit_deg`` from horizontal
    SLING_OVERLOAD = "sling_overload"  #: leg ``leg``'s ``tension_n`` above its ``wll_n``
    REEVING = "reeving"  #: ``parts_needed`` for ``weight_n`` at ``line_pull_n``, more than ``parts_reeved``
    CLEARANCE = "clearance"  #: the ``part`` within ``clearance_m`` of ``obstacle``, less than ``required_m``
    POWER_LINE = "power_line"  #: the ``part`` within ``clearance_m`` of a power line, inside its approach distance


class NoteKind(StrEnum):
    """What a note on a lift says (its numbers in :attr:`Note.values`)."""

    TEXT = "text"  #: words only: ``values["text"]``
    CHART_LABEL = "chart_label"  #: ``given_m``, the imperial chart's label of the listed ``listed_m`` boom
    BETWEEN_BOOMS = "between_booms"  #: a boom ``length_m`` between the listed ``shorter_m`` and ``longer_m``
    HOIST_ROPE = "hoist_rope"  #: slews on the ``rope_m`` rope; the hoist to ``hoist_to_m`` not simulated
    SAIL_AREA = "sail_area"  #: the chart's area per tonne assumed: ``area_m2`` at ``cw``
    MAT_NEEDED = "mat_needed"  #: no mat given; mats of at least ``needed_m2`` needed
    SIDE_LOAD = "side_load"  #: the boom side-load limit ``newtons`` at the tip and its ``source``


@dataclass(frozen=True)
class Note:
    """A remark on the lift (not a reason against it), with its numbers (SI) so that it can
    be said in any units (:func:`crane_advisor.report.render.note_text`).

    Attributes
    ----------
    kind : NoteKind
    values : dict
        The numbers of the remark (m, m^2), or ``text`` for :attr:`NoteKind.TEXT`.
    """

    kind: NoteKind
    values: dict[str, Any]

    @classmethod
    def text(cls, words: str) -> Note:
        """A note in words only.

        Parameters
        ----------
        words : str
            The note.

        Returns
        -------
        Note

        Examples
        --------
        >>> Note.text("no soil given").values
        {'text': 'no soil given'}
        """
        return cls(NoteKind.TEXT, {"text": words})


@dataclass(frozen=True)
class Finding:
    """One reason against the lift, with its numbers (SI) so that it can be said in any units.

    Attributes
    ----------
    code : Reason
    values : dict
        The numbers of the message (kg, m, Pa, m^2, m/s, deg), and for
        ``NOT_RATED`` / ``NOT_SIMULATED`` the cause in words.
    """

    code: Reason
    values: dict[str, Any]

