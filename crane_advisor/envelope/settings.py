"""What an envelope sweep computes (its settings) and what it returns (its rows), as
pydantic models: validated once, serialised to JSON by the models themselves."""

from __future__ import annotations

import csv
import io
import math
from enum import StrEnum

from pydantic import BaseModel, ConfigDict, Field, field_serializer, model_validator

from crane_advisor.core.units import rpm_from_deg_s
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.side_load import AdviceLimit
from crane_advisor.engines import Engine
from crane_advisor.shapers import ShaperType, default_param_items
from crane_advisor.statics.slope import Slope

__all__ = [
    "MIN_RESERVE", "MAX_RESERVE", "ENGINE_ALLOWANCE", "SCREEN_MARGIN", "SCREEN_TOLERANCE", "SCREEN_SIDE_LOAD_FRACTION",
    "EnvelopeSettings", "NotSimulated", "FailurePoint", "ScanResult",
    "EnvelopeRow", "Envelope", "slope_data",
]


def slope_data(slope: Slope) -> dict | None:
    """A crane's slope as the JSON of ``simulate`` and ``envelope`` give it: its inclination
    (deg), the fall line asked for (deg, None: the least favourable) and both in words; None
    level (a level run's JSON is as it was).

    Parameters
    ----------
    slope : Slope
        The crane's.

    Returns
    -------
    dict or None

    Examples
    --------
    >>> slope_data(Slope(1.0, 90.0))["statement"]
    'a 1.0 deg slope (1.7 % grade), downhill toward 90 deg'
    >>> print(slope_data(Slope(0.0)))
    None
    """
    if slope.level:
        return None
    return {"slope_deg": slope.angle_deg, "slope_toward_deg": slope.toward_deg, "statement": slope.describe()}


#: The smallest reserve an advice may keep, a fraction of the static margin: below the
#: engines' disagreement on the margin (0.08 on the lab crane) a reserve protects nothing,
#: and at 0 the advice would be the seed's criterion (acceptable up to the edge of lift-off),
#: which is never advice.
MIN_RESERVE = 0.1
#: The largest: 1 is as stable as at rest, which no slew keeps.
MAX_RESERVE = 0.9
#: What the advice adds to its reserve for the engines' disagreement on the stability margin:
#: an advised slew (lift's, and the envelope's with a reserve) keeps ``reserve +
#: ENGINE_ALLOWANCE`` in the engine that scanned it, so that the two others keep the reserve.
#: Measured on the recommended slews of lifts (PyBullet's lift on the lab crane, the
#: reduced-order engine's on the AT-60; shaped and unshaped, each slew re-simulated in
#: PyBullet, MuJoCo and the reduced-order engine): the three engines' minimum margins spread by
#: at most 0.0139 on the lab crane (10 slews of 5 lifts; 0.0016 or less but for 0.23 kg at
#: 0.8 m unshaped, PyBullet 0.270, MuJoCo 0.279, reduced-order 0.284) and 0.0039 on the AT-60
#: (8 slews of 4 lifts); an independent model ended 2 of 18 recommended slews 0.002 below a
#: 0.25 reserve (issue 23). 0.02 covers the largest spread 1.4 times.
ENGINE_ALLOWANCE = 0.02
#: The screen's stated margin of failure: a scanned speed whose screened slew (the reduced-order
#: engine's) kept less than ``threshold + SCREEN_MARGIN`` of the static margin (the threshold: 0,
#: or the reserve with its allowance) is verified by the reference engine; above it the screen's
#: verdict (safe) stands. Measured on the lab crane (boom 0.9144 m, its 7 radii, unshaped and
#: shaped, 5-200 % of the drive max in 5 % steps up to the first tip-over: 458 slews, whole, in
#: both engines): the reduced-order engine's minimum margin was above PyBullet's by at most 0.174
#: (0.8 m, unshaped, 10 %: 0.912 against 0.738; PyBullet's servo at low speed), and by at most
#: 0.035 where either was below 0.35 (0.8 m, unshaped, 70 %: 0.136 against 0.101); below it by at
#: most 0.008. 0.35 covers the largest 2.0 times.
SCREEN_MARGIN = 0.35
#: The screen's stated tolerance: a verified slew whose margin differs from the screen's by more
#: than this (either way), or whose verdict differs, contradicts the screen, and its cell's scan is
#: run again with the reference engine alone (a screen miss). Below :data:`SCREEN_MARGIN`, so that
#: a cell whose verified slews all keep within it leaves the unverified ones (the screen's margin
#: above the threshold by SCREEN_MARGIN or more) above the threshold by SCREEN_MARGIN -
#: SCREEN_TOLERANCE = 0.25; 2.9 times the 0.035 measured below 0.35 (lab crane, as above).
SCREEN_TOLERANCE = 0.1
#: With a side-load limit: a screened slew whose peak side load reached this fraction of the limit
#: is verified (the engines' peak side loads agreed within 0.7 %: 2.870 N PyBullet, 2.851 N
#: reduced-order on a lab lift, :mod:`crane_advisor.dynamics.side_load`).
SCREEN_SIDE_LOAD_FRACTION = 0.9
#: Bounds on the work of one sweep: the scan's top speed (x the drive max) and the scan
#: speeds per cell (a scan to 1e9 x the max speed would run for ever).
MAX_SCAN_LIMIT = 10.0
MAX_SCAN_STEPS = 200
MAX_SPEED_FRACTIONS = 20
#: Most scan steps below the first failure the walk goes over again at half the step.
MAX_FINE_BAND = 10


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class EnvelopeSettings(_Model):
    """What to sweep. Speeds are fractions of the drive's max slew speed.

    Attributes
    ----------
    engine : Engine
        The simulation engine.
    shaper, shaper_params : ShaperType, tuple of (str, float)
        The shaped scan's shaper and its design parameters.
    start_deg, end_deg : float
        Every slew's start and end angle, deg.

    Examples
    --------
    >>> EnvelopeSettings(scan_step=0.05, resolution=0.1)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    pydantic_core._pydantic_core.ValidationError: 1 validation error for EnvelopeSettings
    ...
    """

    engine: Engine = Engine.PYBULLET
    boom_lengths_m: tuple[float, ...] | None = Field(default=None, description="None: every boom length")
    load_fraction: float | None = Field(default=None, description="None: rated load; else x tipping load")
    speed_fractions: tuple[float, ...] = Field(default=(0.5, 0.75, 1.0), min_length=1, description="failure map")
    scan_step: float = Field(default=0.05, description="fraction of the max speed")
    resolution: float = Field(default=0.005, description="fraction of the max speed")
    fine_band: int = Field(default=2, description="scan steps below the first failure walked again at half the"
                           " step (0: none)")
    scan_limit: float = Field(default=2.0, description="scan up to this multiple of the max speed")
    shaper: ShaperType = ShaperType.MUMZV
    shaper_params: tuple[tuple[str, float], ...] = Field(default_factory=default_param_items)
    start_deg: float = 90.0
    end_deg: float = 180.0
    early_stop: bool = Field(default=True, description="end each scanned slew once its verdict is decided")
    reserve: float | None = Field(
        default=None, description="None: the seed's criterion (no tip-over); else the advice's: the stability"
        " margin keeps this fraction of the static margin (and no pad lifts off)")
    screen: bool = Field(
        default=True, description="the reduced-order engine screens every scan, the engine verifies the slews that"
        " decide it (no effect with engine pendulum)")
    screen_margin: float = Field(default=SCREEN_MARGIN, description="margin of failure below which a screened slew"
                                 " is verified, fraction of the static margin above the threshold")
    screen_tolerance: float = Field(default=SCREEN_TOLERANCE, description="largest difference between a verified"
                                    " slew's margin and the screen's before the cell is rescanned")

    @model_validator(mode="after")
    def _ranges(self) -> "EnvelopeSettings":
        if not 0 < self.scan_step <= 1:
            raise ValueError(f"scan step: must lie in (0, 1] of the max speed, got {self.scan_step:g}")
        if not 0 < self.resolution <= self.scan_step:
            raise ValueError(f"resolution: must lie in (0, scan step = {self.scan_step:g}], got {self.resolution:g}")
        if not 1 <= self.scan_limit <= MAX_SCAN_LIMIT:
            raise ValueError(
                f"scan limit: must lie in [1, {MAX_SCAN_LIMIT:g}] x the max speed, got {self.scan_limit:g}")
        if self.scan_limit / self.scan_step > MAX_SCAN_STEPS:
            raise ValueError(
                f"scan step: {self.scan_step:g} up to {self.scan_limit:g} x the max speed is"
                f" {self.scan_limit / self.scan_step:.0f} scan speeds per cell; at most {MAX_SCAN_STEPS}"
            )
        if not 0 <= self.fine_band <= MAX_FINE_BAND:
            raise ValueError(f"fine band: must lie in [0, {MAX_FINE_BAND}] scan steps, got {self.fine_band}")
        if self.scan_step / self.resolution > MAX_SCAN_STEPS:
            raise ValueError(f"resolution: at least scan step / {MAX_SCAN_STEPS}, got {self.resolution:g}")
        if self.load_fraction is not None and not 0 < self.load_fraction <= 1.5:
            raise ValueError(f"load fraction: must lie in (0, 1.5] of the tipping load, got {self.load_fraction:g}")
        if self.reserve is not None and not MIN_RESERVE <= self.reserve <= MAX_RESERVE:
            raise ValueError(f"reserve: must lie in [{MIN_RESERVE:g}, {MAX_RESERVE:g}] of the static margin, got"
                             f" {self.reserve:g}")
        if not 0 < self.screen_margin < 1:
            raise ValueError(f"screen margin: must lie in (0, 1) of the static margin, got {self.screen_margin:g}")
        if not 0 < self.screen_tolerance < self.screen_margin:
            raise ValueError(f"screen tolerance: must lie in (0, screen margin = {self.screen_margin:g}), got"
                             f" {self.screen_tolerance:g}")
        if len(self.speed_fractions) > MAX_SPEED_FRACTIONS:
            raise ValueError(f"speed fractions: at most {MAX_SPEED_FRACTIONS}, got {len(self.speed_fractions)}")
        if any(not 0 < f <= self.scan_limit for f in self.speed_fractions):
            raise ValueError(f"speed fractions: each must lie in (0, {self.scan_limit:g}]")
        return self

    @field_serializer("shaper_params")
    def _params_as_mapping(self, params: tuple[tuple[str, float], ...]) -> dict[str, float]:
        return dict(params)

    @property
    def full_speed_key(self) -> str | None:
        """The failure-map key of the drive max (fraction 1), if the map has it."""
        return next((f"{f:g}" for f in self.speed_fractions if math.isclose(f, 1.0)), None)

    @property
    def thresholds(self) -> tuple[float, ...]:
        """The stability margins at which a scanned slew's verdict changes (its refinement and
        early stop): 0, and the reserve with its allowance for the engines (:data:`ENGINE_ALLOWANCE`)
        when there is one."""
        return (0.0,) if self.reserve is None else (0.0, self.reserve + ENGINE_ALLOWANCE)

    @property
    def scan_words(self) -> str:
        """The scan's steps in words, in percent of the drive max.

        Examples
        --------
        >>> EnvelopeSettings().scan_words
        'steps of 5 %, 2.5 % over the last 10 % below the first failure, refined to 0.5 %'
        """
        fine = (f", {50 * self.scan_step:g} % over the last {100 * self.fine_band * self.scan_step:g} % below the"
                " first failure" if self.fine_band else "")
        return f"steps of {100 * self.scan_step:g} %{fine}, refined to {100 * self.resolution:g} %"

    @property
    def screen_engine(self) -> Engine | None:
        """The engine that screens the scans: the reduced-order one when ``screen`` and the engine
        is another (None: every slew is the engine's own)."""
        return Engine.PENDULUM if self.screen and self.engine is not Engine.PENDULUM else None

    @property
    def slew_deg(self) -> float:
        """The slewed angle, deg."""
        return self.end_deg - self.start_deg


class NotSimulated(StrEnum):
    """Why an envelope row has no simulations."""

    LOAD_ON_GROUND = "load_on_ground"
    NO_TIPPING_LOAD = "no_tipping_load"

    def describe(self) -> str:
        """The reason in words.

        Returns
        -------
        str
        """
        return {
            NotSimulated.LOAD_ON_GROUND: "not simulated: the load would rest on the ground",
            NotSimulated.NO_TIPPING_LOAD: "no tipping load within reach",
        }[self]


class FailurePoint(_Model):
    """One unshaped slew of the failure map.

    Attributes
    ----------
    speed_deg_s : float
        The slew speed.
    tipped : bool
        Whether the crane tipped.
    min_stability_margin : float
        Least stability margin.
    outcome : Outcome
        How the slew ended.
    """

    speed_deg_s: float
    tipped: bool
    min_stability_margin: float
    outcome: Outcome


class ScanResult(_Model):
    """The max safe speed of one cell and command, and the slew at that speed.

    Attributes
    ----------
    limited_by : Outcome, AdviceLimit or None
        The outcome of the slowest failing slew above the max safe speed: what set it, or
        ``side_load`` when that slew ended ok and only its boom side load passed the limit
        (:mod:`crane_advisor.dynamics.side_load`; None: no failure up to the scan limit).
    peak_swing_deg, completion_time_s, residual_swing_deg, min_stability_margin : float or None
        The slew at the max safe speed (None: no safe speed).
    """

    max_safe_speed_deg_s: float = Field(description="every scanned speed up to it was safe")
    scan_limited: bool = Field(description="no failure up to the scan limit: the true limit is higher")
    limited_by: Outcome | AdviceLimit | None = Field(
        default=None, description="the outcome of the slowest failure above it, or side_load when that slew ended ok"
        " and only its boom side load passed the limit")
    peak_swing_deg: float | None = None
    completion_time_s: float | None = None
    residual_swing_deg: float | None = None
    min_stability_margin: float | None = None

    @property
    def max_safe_speed_rpm(self) -> float:
        """The max safe speed, rpm."""
        return rpm_from_deg_s(self.max_safe_speed_deg_s)


class EnvelopeRow(_Model):
    """One chart cell of the envelope.

    Attributes
    ----------
    boom_length_m, radius_m : float
        The chart cell.
    load_kg : float or None
        The load simulated: the rated load, or ``load_fraction`` x the tipping load (None: not simulated).
    rated_load_kg : float or None
        The cell's rated load.
    reason, note : NotSimulated or None, str or None
        Why the cell was not simulated, and in words.
    failure_map : dict of str to FailurePoint or None
        The unshaped slews at each speed fraction (``f"{fraction:g}"``).
    unshaped, shaped : ScanResult or None
        The two scans.
    side_load_limit_n : float or None
        The boom's side-load limit at the tip the advice's scans keep to, N (None: not
        simulated; :mod:`crane_advisor.dynamics.side_load`).
    """

    boom_length_m: float
    radius_m: float
    load_kg: float | None
    rated_load_kg: float | None
    reason: NotSimulated | None = None
    note: str | None = None
    failure_map: dict[str, FailurePoint] | None = None
    unshaped: ScanResult | None = None
    shaped: ScanResult | None = None
    side_load_limit_n: float | None = None

    @property
    def simulated(self) -> bool:
        """Whether both scans ran."""
        return self.unshaped is not None and self.shaped is not None

    @property
    def completion_time_reduction(self) -> float | None:
        """1 - shaped / unshaped 90 deg completion time, each at its max safe speed."""
        if self.unshaped is None or self.shaped is None:
            return None
        a, b = self.unshaped.completion_time_s, self.shaped.completion_time_s
        return 1.0 - b / a if a and b else None


class Envelope(_Model):
    """Envelope rows, one per chart cell, and the settings that made them.

    Attributes
    ----------
    crane : str
        The crane's name.
    spec_digest : str
        The spec's digest.
    max_speed_deg_s : float
        The drive's max slew speed.
    settings : EnvelopeSettings
        What was swept.
    rows : list of EnvelopeRow
        One per chart cell.
    slope : dict or None
        Out of level, the crane's slope (:func:`slope_data`); None level.
    reference_slews, screen_slews : int
        The slews the scans asked of the engine and of the screen's (cached ones too: the same
        for any cache, ``jobs`` or cluster).
    screen_misses : int
        Scans (a cell's unshaped or shaped) whose verified slews contradicted the screen, and
        were run again by the engine alone (:mod:`crane_advisor.envelope.screening`).
    """

    crane: str
    spec_digest: str
    slope: dict | None = None
    max_speed_deg_s: float
    settings: EnvelopeSettings
    rows: list[EnvelopeRow]
    reference_slews: int = Field(default=0, description="slews the scans asked of the engine (every reported"
                                 " number is one of them)")
    screen_slews: int = Field(default=0, description="slews the scans asked of the screen's engine")
    screen_misses: int = Field(default=0, description="scans a verified slew contradicted: run again by the engine"
                               " alone")
    simulations: int = Field(default=0, exclude=True, description="simulations run in this call")
    cached: int = Field(default=0, exclude=True, description="simulations read from the cache")
    repeated: int = Field(default=0, exclude=True, description="repeats of a simulation within this call")
    ended_early: int = Field(default=0, exclude=True, description="scanned slews that ended with their verdict decided")

    def to_dict(self) -> dict:
        """Plain data for JSON, SI units; every row with its derived speeds in rpm.

        Returns
        -------
        dict
        """
        data = self.model_dump(mode="json")
        if data["slope"] is None:  # a level envelope's JSON as it was
            del data["slope"]
        for row, out in zip(self.rows, data["rows"]):
            out["completion_time_reduction"] = row.completion_time_reduction
            for kind in ("unshaped", "shaped"):
                scan = getattr(row, kind)
                if scan is not None:
                    out[kind]["max_safe_speed_rpm"] = scan.max_safe_speed_rpm
        return data

    def to_csv(self) -> str:
        """One CSV row per chart cell (SI units, speeds deg/s): per failure-map fraction whether
        it tipped and its outcome's name, and per scan what set its limit (``limited_by``).

        Returns
        -------
        str
        """
        fractions = [f"{f:g}" for f in self.settings.speed_fractions]
        metrics = ("max_safe_speed_deg_s", "scan_limited", "limited_by", "peak_swing_deg", "completion_time_s",
                   "residual_swing_deg")
        fields = ["boom_length_m", "radius_m", "load_kg", "rated_load_kg"]
        fields += [f"tipped_at_{f}" for f in fractions] + [f"outcome_at_{f}" for f in fractions]
        fields += [f"{kind}_{m}" for kind in ("unshaped", "shaped") for m in metrics]
        fields += ["completion_time_reduction", "note"]
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        for row in self.rows:
            line: dict[str, object] = {
                "boom_length_m": row.boom_length_m, "radius_m": row.radius_m, "load_kg": row.load_kg,
                "rated_load_kg": row.rated_load_kg, "completion_time_reduction": row.completion_time_reduction,
                "note": row.note,
            }
            for f in fractions:
                point = None if row.failure_map is None else row.failure_map[f]
                line[f"tipped_at_{f}"] = None if point is None else point.tipped
                line[f"outcome_at_{f}"] = None if point is None else point.outcome.value
            for kind in ("unshaped", "shaped"):
                scan = getattr(row, kind)
                for m in metrics:
                    value = None if scan is None else getattr(scan, m)
                    line[f"{kind}_{m}"] = value.value if isinstance(value, (Outcome, AdviceLimit)) else value
            writer.writerow({k: "" if v is None else v for k, v in line.items()})
        return out.getvalue()

    def row(self, boom_length: float, radius: float) -> EnvelopeRow:
        """The row of boom ``boom_length`` m at ``radius`` m; KeyError if none.

        Parameters
        ----------
        boom_length, radius : float
            m.

        Returns
        -------
        EnvelopeRow
        """
        for row in self.rows:
            if math.isclose(row.boom_length_m, boom_length) and math.isclose(row.radius_m, radius):
                return row
        raise KeyError((boom_length, radius))

    def column(self, boom_length: float) -> list[EnvelopeRow]:
        """The simulated rows of one boom length, by radius.

        Parameters
        ----------
        boom_length : float
            m.

        Returns
        -------
        list of EnvelopeRow
        """
        rows = [r for r in self.rows if math.isclose(r.boom_length_m, boom_length) and r.simulated]
        return sorted(rows, key=lambda r: r.radius_m)

    @property
    def simulated_lengths(self) -> list[float]:
        """Boom lengths (m) with at least one simulated row."""
        return sorted({r.boom_length_m for r in self.rows if r.simulated})
