"""The check of one planned lift: this load, this rope, this slew sector, this wind, this
ground. What a lift planner signs and what the operator's cab card says.

* **Static.** The gross load (load + rigging + hook block) against the chart's rated load
  at the cell; the outrigger pad reactions of a rigid carrier on equal-stiffness pads
  (:func:`crane_advisor.statics.stability.pad_reactions`, lift-off re-solved), the largest of each
  pad over the slew sector, with the wind's horizontal force on the load acting at the boom
  tip, radially outward; the pressure under each mat against the soil's allowable, and
  the mat area that would be needed.
* **Dynamic.** For each command (unshaped, shaped), the scan of
  :func:`crane_advisor.envelope.scan_max_safe_speed` with the *advice* criterion: a slew
  is acceptable when it reached its target, no pad lifted off and the stability margin
  (:mod:`crane_advisor.dynamics.result`: 1 = as stable as at rest without wind, 0 = on a tipping
  line) stayed at or above the reserve. The reported max safe speed V has every scanned
  speed up to V acceptable. The lowest lift-off and tip-over speeds are scanned the same
  way, for information: tip-over on carrier tilt is the model's event, never advice.
  Recommended = ``min(V, drive max)``, also as a joystick percentage of the drive max,
  rounded down.
* **Wind** (:mod:`crane_advisor.statics.wind`): the permissible wind for this load, and the dynamic
  check run with the steady wind force on the load, radially outward along the boom.
* **Shaper** for this rope, and the rope-length band in which it keeps the residual swing
  within :data:`~crane_advisor.shapers.INSENSITIVITY_LEVEL` of the unshaped.
* **Slope** (:attr:`Crane.slope <crane_advisor.statics.crane.Crane.slope>`): beyond the spec's
  level tolerance the lift is rated from the slope's chart, within it from the level chart
  (:mod:`crane_advisor.statics.ceiling`); either way the lift says how far out of level the
  crane stands. The slews are simulated on the slope (every engine tilts gravity toward the
  fall line: ``--slope-toward``, or out across the tipping line the slew comes closest to on
  level ground, :func:`crane_advisor.engines.pendulum.simulated_fall_line`); the static pad
  reactions are those of the level crane, and the lift says so.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

from crane_advisor.core.errors import InputError
from crane_advisor.core.formatting import Units, UnitSystem
from crane_advisor.core.units import MIN_LOAD_KG
from crane_advisor.crane_spec.provenance import RatingsSource
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.dynamics.result import SlewResult
from crane_advisor.dynamics.side_load import DEFAULT_SOURCE, side_load_limit
from crane_advisor.dynamics.swing import double_pendulum_frequencies, natural_frequency
from crane_advisor.engines import Engine, open_simulator
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.envelope.scan import scan_budget, walk_budget
from crane_advisor.envelope.slew_store import SlewStore
from crane_advisor.lift.ground import pad_ground
from crane_advisor.lift.outcome import Lift
from crane_advisor.lift.request import Finding, LiftRequest, Note, NoteKind, Reason
from crane_advisor.lift.speeds import SlewCounter, speed_limits
from crane_advisor.lift.static_checks import pad_loads, wind_check
from crane_advisor.shapers import INSENSITIVITY_LEVEL, design
from crane_advisor.statics.ceiling import level_statement
from crane_advisor.statics.chart_reading import bracket
from crane_advisor.statics.crane import GROUND_CLEARANCE, Crane
from crane_advisor.statics.ground import needed_mat_area
from crane_advisor.statics.pads_around import pads_around
from crane_advisor.statics.rating import rate

#: A gross load this close above its rating (kg) is at the rating: the published chart's
#: ratings are kept to the gram (:data:`~crane_advisor.crane_spec.published.KG_DECIMALS`), so
#: a load at a printed pound rating can land up to half a gram above its conversion.
RATING_TOL_KG = 1e-3

#: The widest slew sector a lift is checked over, deg: one full turn covers every slew angle.
MAX_SECTOR_DEG = 360.0

__all__ = ["check_lift", "RATING_TOL_KG", "MAX_SECTOR_DEG", "check_request", "check_provenance", "checked_booms",
           "clearance_problem"]


def check_lift(crane: Crane, request: LiftRequest, progress: Callable[[int, int], None] | None = None,
               settings: EnvelopeSettings | None = None, cache_dir: Path | None = None,
               warn: Callable[[str], None] | None = None) -> Lift:
    """Check one lift (module docstring).

    Parameters
    ----------
    crane : Crane
        The crane in its configuration, on its slope (its rope is replaced by ``request.rope_m``).
    request : LiftRequest
        The lift.
    progress : callable, optional
        ``progress(done, total)`` as slews finish; ``total`` is an upper bound, fixed.
    settings : EnvelopeSettings, optional
        Scan step, resolution and limit (default: the envelope's), and whether the reduced-order
        engine screens the scans (by default it does, for PyBullet and MuJoCo).
    cache_dir : Path, optional
        The result cache's folder: each slew is read from it or kept in it (None: no cache).
    warn : callable, optional
        Called once with each problem of the cache (default: a warning).

    Returns
    -------
    Lift
    """
    check_request(request)
    if request.rope_m is not None:
        crane = crane.with_rope(request.rope_m, "--rope")
    check_provenance(crane, request.uncalibrated)
    if request.hoist_to_m is not None and not 0.1 <= request.hoist_to_m / crane.rope_length <= 10:
        raise InputError(f"--hoist-to: {request.hoist_to_m:g} m is more than ten times longer or shorter than the"
                         f" {crane.rope_length:g} m rope: plan the hoist in steps")
    length, radius = request.boom_length_m, request.radius_m
    label = imperial_label_boom(crane, length)
    if label is not None and label != length:
        length = label
    booms = checked_booms(crane, length, radius)
    hanging = request.load_kg + request.rigging_kg + crane.hook_mass
    gross = hanging + crane.deductions_kg
    rating = rate(crane, length, radius, request.interpolate)
    clearance = clearance_problem(crane, length, radius)
    if clearance is None and request.hoist_to_m is not None:
        end = clearance_problem(crane.with_rope(request.hoist_to_m, "--hoist-to"), length, radius)
        clearance = None if end is None else f"at the end of the hoist to {request.hoist_to_m:g} m, {end}"
    reasons: list[Finding] = []
    notes: list[Note] = []
    if crane.provenance.kind.banner is not None:
        notes.append(Note.text(crane.provenance.kind.banner))
    if label is not None and label != request.boom_length_m:
        notes.append(Note(NoteKind.CHART_LABEL, {"given_m": request.boom_length_m, "listed_m": label}))
    if len(booms) > 1:
        notes.append(Note(NoteKind.BETWEEN_BOOMS, {"length_m": length, "shorter_m": booms[0], "longer_m": booms[1]}))
    if request.hoist_to_m is not None:
        notes.append(Note(NoteKind.HOIST_ROPE, {"rope_m": crane.rope_length, "hoist_to_m": request.hoist_to_m}))
    if not crane.slope.level:
        notes.append(Note.text("the pad reactions and mat pressures are those of the crane standing level: the slope is"
                               " not in them"))
    utilisation = None
    rated = None if clearance is not None else rating.rated_kg
    if rated is None:
        reasons.append(Finding(Reason.NOT_RATED, {"radius_m": radius, "boom_m": length,
                                                  "note": clearance or rating.note}))
    else:
        utilisation = gross / rated
        if gross > rated + RATING_TOL_KG:
            reasons.append(Finding(Reason.ABOVE_CHART, {"gross_kg": gross, "rated_kg": rated, "radius_m": radius}))

    wind = wind_check(crane, request, hanging)
    if wind.ok is False:
        reasons.append(Finding(Reason.WIND, {"speed_m_s": wind.speed_m_s, "permissible_m_s": wind.permissible_m_s,
                                             "resistance_area_m2": wind.resistance_area_m2}))
    if request.wind_m_s is None and request.wind_mean_m_s is None:
        notes.append(Note.text("no wind speed given: the check is for still air; the wind limit applies on site"))
    if wind.area_assumed:
        notes.append(Note(NoteKind.SAIL_AREA, {"area_m2": wind.projected_area_m2, "cw": request.drag_coefficient}))

    pads, tips_at = pad_loads(crane, request, booms, hanging, wind.force_n)
    if tips_at is not None:
        reasons.append(Finding(Reason.TIPS_AT_REST, {"gross_kg": hanging, "wind": wind.force_n > 0,
                                                     "slew_angle_deg": tips_at}))
    needed = None
    if request.soil is not None and pads:
        needed = needed_mat_area(max(p.reaction_n for p in pads), request.soil, crane.gravity)
        if request.mat is None:
            notes.append(Note(NoteKind.MAT_NEEDED, {"needed_m2": needed}))
    elif request.mat is not None:
        notes.append(Note.text("no soil given: the mat pressures are not checked against the ground"))
    over = [i + 1 for i, p in enumerate(pads) if p.ok is False]
    if over:
        worst = max(p.pressure_pa or 0.0 for p in pads)
        assert request.soil is not None and needed is not None
        reasons.append(Finding(Reason.GROUND, {"pads": over, "pressure_pa": worst,
                                               "allowable_pa": request.soil.allowable_pa, "needed_m2": needed}))
    for i, p in enumerate(pads, 1):
        if p.min_reaction_n <= 0:
            notes.append(Note.text(f"pad {i} carries no load at rest at slew angle {p.min_slew_angle_deg:g} deg: the"
                                   " rigid carrier stands on the other pads there"))

    omega = _swing_mode(crane, hanging)
    shaper = design(request.shaper, omega, 0.0, **dict(request.shaper_params))
    band = shaper.insensitivity(INSENSITIVITY_LEVEL)

    unshaped = shaped = None
    if any(f.code in (Reason.NOT_RATED, Reason.ABOVE_CHART, Reason.TIPS_AT_REST) for f in reasons):
        notes.append(Note.text("dynamic check not run: the lift is not within the chart"))
    else:
        settings = settings or EnvelopeSettings()
        engine = Engine(request.engine)
        screen = Engine.PENDULUM if settings.screen and engine is not Engine.PENDULUM else None
        budget = 3 * scan_budget(settings, False) + (0 if screen is None else walk_budget(settings, False))
        counter = SlewCounter(progress, 2 * budget * len(booms))
        store = SlewStore(crane, cache_dir, opener=lambda e: open_simulator(e), warn=warn)

        def by_engine(case: SlewCase) -> SlewResult:
            return store.simulate(case, engine)

        def by_screen(case: SlewCase) -> SlewResult:
            assert screen is not None
            return store.simulate(case, screen)
        try:
            # a boom between listed lengths: the spec's limit at its length (the smaller bracketing value)
            side_limit = side_load_limit(crane.level, booms, length, radius, rated)
            if side_limit.default:
                notes.append(Note(NoteKind.SIDE_LOAD, {"newtons": side_limit.newtons, "source": DEFAULT_SOURCE}))
            per_boom = []
            for boom in booms:
                base = SlewCase(boom, radius, hanging, crane.drive.max_speed_deg_s, shaper=request.shaper,
                                shaper_params=request.shaper_params, start_deg=request.start_deg,
                                end_deg=request.end_deg, wind_force_n=wind.force_n)
                per_boom.append([speed_limits(crane, base.with_(command=kind), None, request.reserve, settings,
                                              counter, side_limit, simulate=by_engine,
                                              screen=None if screen is None else by_screen)
                                 for kind in (CommandKind.UNSHAPED, CommandKind.SHAPED)])
            # per command, the boom that allows the lower speed governs
            unshaped, shaped = (min((limits[k] for limits in per_boom), key=lambda x: x.recommended_deg_s)
                                for k in (0, 1))
        except InputError as error:
            reasons.append(Finding(Reason.NOT_SIMULATED, {"error": str(error)}))
        finally:
            store.close()
        counter.finish()
        if shaped is not None and unshaped is not None and max(shaped.recommended_deg_s,
                                                               unshaped.recommended_deg_s) <= 0:
            reasons.append(Finding(Reason.NO_SAFE_SPEED, {"reserve": request.reserve}))
    ground = pad_ground(pads, request, [unshaped, shaped], crane.gravity)
    if ground is not None and ground.dynamic_governs and request.soil is not None:
        needed = needed_mat_area(ground.reaction_n, request.soil, crane.gravity)
        if ground.ok is False and not over:
            reasons.append(Finding(Reason.GROUND, {"pads": [], "pressure_pa": ground.pressure_pa,
                                                   "allowable_pa": request.soil.allowable_pa, "needed_m2": needed,
                                                   "governed_by": ground.governed_by}))
    return Lift(request=request, crane=crane, rating=rating, booms_m=booms, clearance_note=clearance,
                hanging_kg=hanging, gross_load_kg=gross, utilisation=utilisation, pads=pads,
                needed_mat_area_m2=needed, wind=wind, unshaped=unshaped, shaped=shaped, shaper=shaper, band=band,
                reasons=reasons, notes=notes, slope_note=level_statement(crane), ground=ground,
                pads_360=pads_around(crane, booms, radius, hanging, wind.force_n, request.mat, request.soil))


def check_request(request: LiftRequest) -> None:
    """Refuse what a :class:`LiftRequest` lets through but no lift is: a load below
    :data:`~crane_advisor.core.units.MIN_LOAD_KG` (1 g), a slew sector wider than
    :data:`MAX_SECTOR_DEG`.

    Parameters
    ----------
    request : LiftRequest
        The lift.

    Raises
    ------
    InputError
        Naming the option (``--load``, ``--from/--to``) and what is allowed.
    """
    if request.load_kg < MIN_LOAD_KG:
        raise InputError(f"--load: {request.load_kg:.3g} kg is below 1 g ({MIN_LOAD_KG:g} kg), the lightest load"
                         " a lift is checked with: a lighter one is a slip (a unit left out or wrong), not a payload")
    span = abs(request.end_deg - request.start_deg)
    if not span <= MAX_SECTOR_DEG:
        raise InputError(f"--from/--to: the slew sector {request.start_deg:g} -> {request.end_deg:g} deg spans"
                         f" {span:g} deg; a sector spans at most {MAX_SECTOR_DEG:g} deg (one full turn covers"
                         " every slew angle): give --from and --to at most 360 deg apart")


def check_provenance(crane: Crane, uncalibrated: bool) -> None:
    """Refuse a decision on a spec whose ratings are a guess, unless asked for.

    Parameters
    ----------
    crane : Crane
        The crane.
    uncalibrated : bool
        The user said ``--uncalibrated``: the model's ratings are used, marked as such.

    Raises
    ------
    InputError
        For an uncalibrated spec without ``uncalibrated``.
    """
    if crane.provenance.kind is RatingsSource.UNCALIBRATED and not uncalibrated:
        raise InputError(
            f"{crane.name}: the spec is not calibrated (provenance.kind: uncalibrated): its ratings are a model's"
            " guess, not the manufacturer's chart. Calibrate it to the maker's chart (crane-advisor calibrate),"
            " or give --uncalibrated to check against the model's ratings, marked NOT CALIBRATED in every output"
        )


def checked_booms(crane: Crane, length: float, radius: float) -> tuple[float, ...]:
    """The listed boom lengths a lift on a ``length`` m boom is checked on: the boom itself,
    or the two listed lengths that bracket a telescopic boom extended between them.

    Parameters
    ----------
    crane : Crane
        The crane.
    length, radius : float
        m.

    Returns
    -------
    tuple of float
        m, one or two.

    Raises
    ------
    InputError
        For a boom outside the listed lengths, or a radius it does not reach.
    """
    found = bracket(crane.boom_lengths, imperial_label_boom(crane, length) or length)
    if found is None:
        listed = ", ".join(f"{x:g}" for x in crane.boom_lengths)
        raise InputError(f"--boom-length: {length:g} m is outside the listed boom lengths ({listed} m): the chart"
                         " does not rate it")
    if not crane.reaches(length, radius):
        low, high = crane.radius_range(length)
        raise InputError(f"--radius: {radius:g} m is out of reach for the {length:g} m boom: it reaches"
                         f" {low:.3g} m to {high:.3g} m within the elevation limits")
    return tuple(crane.boom_lengths[j] for j, _ in found)


def imperial_label_boom(crane: Crane, length: float) -> float | None:
    """The listed boom whose label on the imperial chart is ``length`` exactly (``72 ft``
    labels the 22 m boom, 72.18 ft), or None: a boom length read off the imperial chart is
    the boom it labels, not a boom between listed lengths.

    Parameters
    ----------
    crane : Crane
        The crane.
    length : float
        A boom length, m.

    Returns
    -------
    float or None
        The listed length, m.

    Examples
    --------
    >>> from crane_advisor.crane_spec import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/ltm-1050-3.1.yaml"))
    >>> imperial_label_boom(crane, 72 * 0.3048), imperial_label_boom(crane, 72.5 * 0.3048)
    (22.0, None)
    """
    imperial = UnitSystem(Units.IMPERIAL, chart_rounding=True, keep_apart=[crane.boom_lengths])
    feet = imperial.length(length)
    for listed in crane.boom_lengths:
        if math.isclose(float(imperial.length_text(listed)), feet, rel_tol=1e-9, abs_tol=1e-9):
            return listed
    return None


def clearance_problem(crane: Crane, length: float, radius: float) -> str | None:
    """Why the load cannot hang clear of the ground on the crane's rope with a ``length`` m
    boom at ``radius`` m (:data:`~crane_advisor.statics.crane.GROUND_CLEARANCE` of the
    hanging length), or None when it can.

    Parameters
    ----------
    crane : Crane
        The crane with the lift's rope.
    length, radius : float
        m.

    Returns
    -------
    str or None
    """
    tip = crane.tip_height(length, radius)
    hanging = crane.hanging_length
    if tip - hanging >= GROUND_CLEARANCE * hanging:
        return None
    return f"the load would rest on the ground: boom tip {tip:.3g} m high, rope {crane.rope_length:g} m"


def _swing_mode(crane: Crane, hanging: float) -> float:
    """The load's (first) swing mode, rad/s: sqrt(g / rope), or with a rigged payload the
    double pendulum's mode 1 (``hanging`` kg, the hook block included)."""
    if crane.rigging_length is None:
        return natural_frequency(crane.rope_length, crane.gravity)
    return double_pendulum_frequencies(crane.rope_length, crane.rigging_length, crane.hook_mass,
                                       hanging - crane.hook_mass, crane.gravity)[0]
