"""What the check of one lift found: each pad's load over the sector (:class:`PadLoad`), the
wind (:class:`WindCheck`), each command's speed limits (:class:`SpeedLimits`), and the whole
checked lift (:class:`Lift`).
"""

from __future__ import annotations

from dataclasses import dataclass

from crane_advisor.core.errors import InputError
from crane_advisor.core.units import parse_quantity
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.result import SlewResult
from crane_advisor.dynamics.side_load import AdviceLimit, SideLoadLimit
from crane_advisor.dynamics.swing import double_pendulum_rope_length
from crane_advisor.lift.request import Finding, LiftRequest, Note
from crane_advisor.shapers import Band, Shaper
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.pads_around import PadsAround
from crane_advisor.statics.rating import Rating

__all__ = ["PadLoad", "PadGround", "WindCheck", "SpeedLimits", "Lift", "MAX_RESETS"]

#: Most shaper re-sets a hoist is planned with: a hoist is at most ten times longer or
#: shorter than the rope (``check_lift``), which takes about 22 re-sets at the 5 % level.
MAX_RESETS = 50


@dataclass(frozen=True)
class PadLoad:
    """One outrigger pad's largest reaction over the sector.

    Attributes
    ----------
    x_m, y_m : float
        Pad centre, m.
    reaction_n : float
        Largest reaction, N.
    slew_angle_deg : float
        Slew angle where it occurs, deg.
    min_reaction_n : float
        Smallest reaction over the sector, N (0: the carrier stands on the other pads).
    min_slew_angle_deg : float
        Slew angle where it occurs, deg.
    pressure_pa : float or None
        Under its mat, Pa (None without a mat).
    ok : bool or None
        Pressure within the soil's allowable (None: not checked).
    """

    x_m: float
    y_m: float
    reaction_n: float
    slew_angle_deg: float
    min_reaction_n: float
    min_slew_angle_deg: float
    pressure_pa: float | None = None
    ok: bool | None = None


@dataclass(frozen=True)
class PadGround:
    """The pad reaction the mats are checked with (:mod:`crane_advisor.lift.ground`).

    Attributes
    ----------
    static_n : float
        The largest static pad reaction over the sector, N.
    dynamic_n : float or None
        The largest pad reaction of the recommended slews, N (None: none simulated).
    dynamic_speed_deg_s : float or None
        The recommended speed of that slew, deg/s.
    dynamic_command : CommandKind or None
        Its command (unshaped or shaped).
    pressure_pa : float or None
        The governing reaction's pressure under the mat, Pa (None: no mat given).
    ok : bool or None
        Within the soil's allowable (None: no mat or no soil given).
    """

    static_n: float
    dynamic_n: float | None
    dynamic_speed_deg_s: float | None
    dynamic_command: CommandKind | None
    pressure_pa: float | None
    ok: bool | None

    @property
    def dynamic_governs(self) -> bool:
        """The dynamic reaction is the larger."""
        return self.dynamic_n is not None and self.dynamic_n > self.static_n

    @property
    def reaction_n(self) -> float:
        """The governing (larger) pad reaction, N."""
        return self.dynamic_n if self.dynamic_governs and self.dynamic_n is not None else self.static_n

    @property
    def governed_by(self) -> str:
        """Which governed, in words: ``"static"`` or ``"dynamic at 5.3 deg/s unshaped"``
        (the speed rounded down to 0.1 deg/s, as advised)."""
        if not self.dynamic_governs or self.dynamic_speed_deg_s is None or self.dynamic_command is None:
            return "static"
        speed = int(self.dynamic_speed_deg_s * 10 + 1e-9) / 10
        return f"dynamic at {speed:.1f} deg/s {self.dynamic_command.value}"

    @property
    def ratio(self) -> float | None:
        """Dynamic over static reaction (None: no dynamic one)."""
        return None if self.dynamic_n is None else self.dynamic_n / self.static_n


@dataclass(frozen=True)
class WindCheck:
    """The wind on this load.

    Attributes
    ----------
    speed_m_s : float or None
        The 3-second gust at boom-tip height, m/s: given, or from the mean at 10 m (None:
        no wind given). It is what the permissible wind is compared with.
    permissible_m_s : float
        The highest gust at the tip for this load, m/s.
    chart_wind_speed_m_s : float
        The chart's, m/s.
    projected_area_m2 : float
        The load's projected area, m^2 (the chart's assumption when none was given).
    resistance_area_m2 : float
        c_w x projected area, m^2.
    area_assumed : bool
        No sail area was given.
    force_n : float
        The steady force of the gust at the load's height on the load, N (0 without wind).
    ok : bool or None
        ``speed_m_s <= permissible_m_s`` (None: no wind given).
    mean_10m_m_s : float or None
        The 10-minute mean at 10 m given (None: the gust was given), m/s.
    tip_height_m, load_height_m : float
        Heights of the boom tip and of the load's centre of mass, m.
    speed_at_load_m_s : float or None
        The gust at the load's height, m/s, from the profile.
    permissible_mean_m_s : float
        The mean wind at 10 m whose gust at the tip is the permissible one, m/s.
    """

    speed_m_s: float | None
    permissible_m_s: float
    chart_wind_speed_m_s: float
    projected_area_m2: float
    resistance_area_m2: float
    area_assumed: bool
    force_n: float
    ok: bool | None
    mean_10m_m_s: float | None = None
    tip_height_m: float = 0.0
    load_height_m: float = 0.0
    speed_at_load_m_s: float | None = None
    permissible_mean_m_s: float = 0.0


@dataclass(frozen=True)
class SpeedLimits:
    """The dynamic check of one command.

    Attributes
    ----------
    command : CommandKind
    max_safe_deg_s : float
        Every scanned speed up to it kept the reserve with no lift-off, deg/s (0: none).
    limited : bool
        No scanned speed up to the scan limit failed the reserve: the true limit is higher.
    limited_by : Outcome, AdviceLimit or None
        What set it: the outcome of the slowest failing slew above ``max_safe_deg_s``, or
        ``side_load`` when that slew ended ok but its boom side load passed the limit
        (:mod:`crane_advisor.dynamics.side_load`); None when ``limited``.
    lift_off_deg_s, tip_over_deg_s : float or None
        Lowest speeds found at which a pad lifted off / the crane tipped, deg/s (None:
        none up to ``scan_limit_deg_s``).
    scan_limit_deg_s : float
        The highest speed scanned, deg/s.
    recommended_deg_s : float
        ``min(max safe, drive max)``, deg/s.
    joystick_percent : int
        The recommended speed as a whole percentage of the drive max, rounded down.
    at_recommended : SlewResult or None
        The simulated slew at the recommended speed (None when it is 0).
    simulations : int
        Slews simulated by the engine (every number reported is one of them).
    side_load_limit : SideLoadLimit or None
        The boom's side-load limit at the tip the scans kept to (None: none).
    screen_slews, screen_misses : int
        Slews the reduced-order engine screened, and scans a verified slew contradicted (run
        again by the engine alone; :mod:`crane_advisor.envelope.screening`).
    """

    command: CommandKind
    max_safe_deg_s: float
    limited: bool
    limited_by: Outcome | AdviceLimit | None
    lift_off_deg_s: float | None
    tip_over_deg_s: float | None
    scan_limit_deg_s: float
    recommended_deg_s: float
    joystick_percent: int
    at_recommended: SlewResult | None
    simulations: int
    side_load_limit: SideLoadLimit | None = None
    screen_slews: int = 0
    screen_misses: int = 0



@dataclass(frozen=True)
class Lift:
    """The checked lift.

    Attributes
    ----------
    request : LiftRequest
    crane : Crane
        The crane with the lift's rope.
    rating : Rating
        The rating the lift is checked against and what it rests on.
    booms_m : tuple of float
        The listed boom lengths the lift was checked on: the boom itself, or the two that
        bracket a boom extended between listed lengths.
    clearance_note : str or None
        Why the load cannot hang clear of the ground here on this rope (None: it can).
    hanging_kg : float
        What hangs on the rope: load + rigging + hook block, kg.
    gross_load_kg : float
        What the chart counts: the hanging load plus the chart's deductions (stowed jib,
        auxiliary head: :attr:`Crane.deductions`), kg.
    utilisation : float or None
        Gross load / rated load (None: the cell is not rated).
    pads : list of PadLoad
        Empty when the crane tips at rest somewhere in the sector.
    needed_mat_area_m2 : float or None
        Mat area that keeps the largest pad within the soil (None: no soil given), m^2.
    wind : WindCheck
    unshaped, shaped : SpeedLimits or None
        The dynamic check (None: not run, see ``reasons``).
    shaper : Shaper
        The shaper for this rope.
    band : Band
        Its insensitivity band.
    reasons : list of Finding
        Why the lift is not permitted; empty when it is.
    notes : list of Note
        What was not checked, and assumptions the reader must know.
    load_given : str or None
        The load as the user wrote it, e.g. ``"5 short_ton"`` (None: the number in kg), so
        that every output can show it beside its reading in kg (:attr:`load_as_given`).
    slope_note : str or None
        How far out of level the crane stands and what chart rates it
        (:func:`~crane_advisor.statics.ceiling.level_statement`; None: level).
    ground : PadGround or None
        The pad reaction the mats are checked with, static or dynamic, whichever is larger
        (:mod:`crane_advisor.lift.ground`; None: no pads).
    pads_360 : PadsAround or None
        Each pad's reaction at rest over a full turn, on the slope, and its mat's pressure with
        the mat's own weight (:mod:`crane_advisor.statics.pads_around`; None: not computed).
    """

    request: LiftRequest
    crane: Crane
    rating: Rating
    booms_m: tuple[float, ...]
    clearance_note: str | None
    hanging_kg: float
    gross_load_kg: float
    utilisation: float | None
    pads: list[PadLoad]
    needed_mat_area_m2: float | None
    wind: WindCheck
    unshaped: SpeedLimits | None
    shaped: SpeedLimits | None
    shaper: Shaper
    band: Band
    reasons: list[Finding]
    notes: list[Note]
    slope_note: str | None = None
    load_given: str | None = None
    ground: PadGround | None = None
    pads_360: PadsAround | None = None

    @property
    def load_as_given(self) -> str:
        """The load as given, its unit included (a bare number is in kg): ``"5 short_ton"``."""
        if self.load_given is None or not self.load_given.strip():
            return f"{self.request.load_kg:g} kg"
        text = " ".join(self.load_given.split())
        try:
            _, factors = parse_quantity(text)
        except InputError:  # not text the grammar reads (then the load would have been refused)
            return text
        return text if factors else f"{text} kg"

    @property
    def permitted(self) -> bool:
        """No reason against the lift."""
        return not self.reasons

    @property
    def rope_band_m(self) -> tuple[float, float] | None:
        """(shortest, longest) rope length, m, in which the shaper keeps the residual swing
        within the band's level (None: no band); with a rigged payload, the rope (tip to
        hook) whose first mode is at the band's ends."""
        crane, band = self.crane, self.band
        if crane.rigging_length is None or band.low is None or band.high is None:
            return band.pendulum_lengths(crane.gravity)
        payload = self.hanging_kg - crane.hook_mass
        ends = [double_pendulum_rope_length(w, crane.rigging_length, crane.hook_mass, payload, crane.gravity)
                for w in (band.high, band.low)]
        return None if ends[0] is None or ends[1] is None else (ends[0], ends[1])

    @property
    def shaper_resets_m(self) -> tuple[tuple[float, float], ...] | None:
        """Where to re-set the shaper on a hoist to ``request.hoist_to_m``: (rope length at
        which the rope leaves the current setting's band, rope to set it for next), m, in the
        order they come (empty: the band covers the hoist; None: no hoist, no band, or a
        rigged payload, whose band does not scale with the rope).

        The band is a range of frequency ratios around the design's, so a setting for a rope
        ``L`` keeps the residual within the level for ``[L k_lo, L k_hi]`` with the same
        ``k`` for every ``L``: each next setting's band starts where the last one's ends."""
        to, band = self.request.hoist_to_m, self.rope_band_m
        if to is None or band is None or self.crane.rigging_length is not None:
            return None
        rope = self.crane.rope_length
        k_lo, k_hi = band[0] / rope, band[1] / rope
        resets: list[tuple[float, float]] = []
        current = rope
        for _ in range(MAX_RESETS):
            if current * k_lo <= to <= current * k_hi:
                return tuple(resets)
            edge = current * k_hi if to > current * k_hi else current * k_lo
            current = edge / k_lo if to > edge else edge / k_hi
            resets.append((edge, current))
        return tuple(resets)

    @property
    def rated_kg(self) -> float | None:
        """The rating the lift is checked against, kg (None: not rated here, on this rope)."""
        return None if self.clearance_note is not None else self.rating.rated_kg

    @property
    def drive_max_deg_s(self) -> float:
        """The drive's max slew speed, deg/s."""
        return self.crane.drive.max_speed_deg_s


def ground_ok(pads: list[PadLoad]) -> bool | None:
    """Whether every pad's pressure is within the ground's allowable (None: not checked).

    Parameters
    ----------
    pads : list of PadLoad
        Each pad's load.

    Returns
    -------
    bool or None
    """
    checks = [p.ok for p in pads]
    return None if not checks or any(c is None for c in checks) else all(c for c in checks if c is not None)
