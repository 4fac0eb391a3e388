"""Screen, then verify: the reduced-order engine walks a scan, the reference engine runs only
the slews that decide it (issue 25's multi-fidelity scan).

The reference-only scan (:func:`.scan.scan_max_safe_speed`) walks up the scan speeds to the
first failure and bisects below it; its answer depends on the reference verdicts at the
walked speeds (the fine band's below the first failure among them, :func:`.scan.fine_speeds`)
and at the bisection's. Screened, the walk is first taken by the screen (the reduced-order
engine, whole slews) up to its first failure, then:

* **Verified** by the reference engine, in walk order: the screen's first failure and the two
  walked speeds below it (the bracket around the threshold, and the found speed's neighbours),
  every speed the caller simulated anyway (the failure map's), and every walked speed whose
  screened slew came within the stated margin of failure: its least stability margin below
  the verdict's threshold + ``screen_margin`` (:data:`~.settings.SCREEN_MARGIN`), or with a
  side-load limit, its peak side load at :data:`~.settings.SCREEN_SIDE_LOAD_FRACTION` of it or
  more.
* **Trusted**: every other walked speed below the screen's first failure keeps the screen's
  verdict (safe). The bisection is the reference engine's alone, and so is every slew whose
  numbers are reported (the failure map, the slew at the speed found, the failure above it).
* **A screen miss**: a verified slew whose least margin differs from the screen's by more than
  ``screen_tolerance`` (:data:`~.settings.SCREEN_TOLERANCE`, either way); with a side-load
  limit, whose peak side load is above the screen's by more than the limit's share the
  verification leaves (``1 - SCREEN_SIDE_LOAD_FRACTION``); or whose verdict differs from the
  screen's, except at the threshold: where both margins lie within the tolerance of it, both
  outcomes are the margin's (ok, reserve lost, lifted, tipped) and both side loads on the same
  side of the limit, the verdicts may differ as the margins do (:func:`contradicts`). A
  verified slew that ended early has its margin as a lower bound
  (:mod:`crane_advisor.dynamics.rest_bound`): when that bound is more than the tolerance below
  the screen's margin, the slew is simulated again to its end and its own margin compared (on
  the lab crane's 0.9144 m boom, 3 of 14 scans had such a bound, 0.17 to 0.21 against the
  screen's 0.32 to 0.35, the whole slews' within 0.02 of it). The cell's scan is then run by
  the reference engine alone, its verified slews reused.

The error model is two stated bounds: the screen's margin is taken to be at most
``screen_margin`` above the reference engine's at any speed of the cell, and its peak side
load at most ``1 - SCREEN_SIDE_LOAD_FRACTION`` of the limit below the reference's; a cell
whose verified slews show more than ``screen_tolerance`` of margin, or more than that share of
side load, falls back. The scan itself runs on the reference engine's verdicts at every speed
but the trusted ones, so it stops at the same first failure as the reference-only walk would,
and bisects alike, provided every trusted speed is safe in the reference engine too (the
bound): a speed above the screen's first failure, where the reference is safe and walks on, or
in the fine band below the first failure, was never screened and is the reference's. From
there the scan is the reference-only scan's, slew for slew. The rows are then identical to a
reference-only run's (tests/test_screening.py on the lab crane, benchmarks/bench_screening.py
on whole envelopes). No brackets are narrowed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol, TypeVar

from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.envelope.settings import SCREEN_SIDE_LOAD_FRACTION, EnvelopeSettings

__all__ = ["Slew", "verified_speeds", "contradicts", "screened_scan", "MARGIN_OUTCOMES"]

#: The outcomes a stability margin decides: near the threshold, the screen and the reference
#: may name different ones of these without contradicting each other.
MARGIN_OUTCOMES = frozenset({Outcome.OK, Outcome.RESERVE_LOST, Outcome.LIFTED, Outcome.TIPPED})

#: What a scan returns: (speed, result at it, limited, failure above it), :func:`.scan.scan_max_safe_speed`.
ScanOutcome = tuple[float, Any, bool, Any]


class Slew(Protocol):
    """What the screen compares of a slew: an envelope's record
    (:class:`~crane_advisor.envelope.cache.SimRecord`) or a whole result
    (:class:`~crane_advisor.dynamics.result.SlewResult`)."""

    @property
    def min_stability_margin(self) -> float:
        """Least stability margin (a lower bound when ``decided_at_s`` is set)."""

    @property
    def peak_side_load_n(self) -> float:
        """Largest boom side load at the tip, N."""

    @property
    def outcome(self) -> Outcome:
        """What happened."""

    @property
    def decided_at_s(self) -> float | None:
        """When the slew ended early with its verdict decided, s (None: simulated to its end)."""


S = TypeVar("S", bound=Slew)


def verified_speeds(walk: Sequence[float], screened: dict[float, S], safe: Callable[[S], bool],
                    settings: EnvelopeSettings, side_limit_n: float | None, also: Sequence[float] = (),
                    threshold: float | None = None) -> list[float]:
    """The walked speeds the reference engine runs, in walk order (module docstring).

    Parameters
    ----------
    walk : sequence of float
        The scan's walked speeds, rising, deg/s (:func:`.scan.walk_speeds`).
    screened : dict of float to Slew
        The screen's slews, by speed: the walk's up to its first failure (all of them, when none failed).
    safe : callable
        A slew's verdict.
    settings : EnvelopeSettings
        The thresholds and the screen's margin.
    side_limit_n : float or None
        The boom's side-load limit the scan keeps to, N (None: none).
    also : sequence of float
        Speeds simulated by the reference engine anyway (deg/s): verified too.
    threshold : float, optional
        The margin at which ``safe`` fails (default: the largest of ``settings.thresholds``).

    Returns
    -------
    list of float
        deg/s.

    Examples
    --------
    >>> from crane_advisor.dynamics.outcome import Outcome
    >>> from crane_advisor.envelope.cache import SimRecord
    >>> def slew(margin):
    ...     return SimRecord(outcome=Outcome.OK if margin > 0 else Outcome.TIPPED, tipped=margin <= 0,
    ...                      reached_target=True, min_stability_margin=margin, peak_swing_deg=1.0,
    ...                      peak_side_load_n=0.0, completion_time_s=1.0, residual_swing_deg=0.1, refined=False,
    ...                      unresolved=False)
    >>> margins = {1.0: 0.9, 2.0: 0.8, 3.0: 0.3, 4.0: 0.7, 5.0: 0.6, 6.0: 0.5, 7.0: 0.0}
    >>> screened = {v: slew(m) for v, m in margins.items()}
    >>> verified_speeds(list(margins) + [8.0], screened, lambda r: r.outcome is Outcome.OK, EnvelopeSettings(), None)
    [3.0, 5.0, 6.0, 7.0]
    """
    count = len(screened)
    first_failure = next((n for n, v in enumerate(walk[:count]) if not safe(screened[v])), count - 1)
    near_below = (max(settings.thresholds) if threshold is None else threshold) + settings.screen_margin
    out = []
    for n, speed in enumerate(walk[:first_failure + 1]):
        record = screened[speed]
        near = (record.min_stability_margin < near_below
                or (side_limit_n is not None and record.peak_side_load_n >= SCREEN_SIDE_LOAD_FRACTION * side_limit_n))
        if near or n >= first_failure - 2 or speed in also:
            out.append(speed)
    return out


def contradicts(screen: S, reference: S, safe: Callable[[S], bool], settings: EnvelopeSettings,
                threshold: float, side_limit_n: float | None = None) -> bool:
    """Whether a verified slew contradicts the screen: a least stability margin off by more than
    ``settings.screen_tolerance`` either way; with a side-load limit, a peak side load above the
    screen's by more than the share of the limit the verification leaves
    (``1 - SCREEN_SIDE_LOAD_FRACTION``); or another verdict, except where the two margins both lie
    within the tolerance of ``threshold``, both outcomes are the margin's own (ok, reserve lost,
    lifted, tipped) and both side loads on the same side of the limit: there the verdicts may
    differ as the margins do, within the error model, and the reference's verdict is the one the
    scan uses.

    Parameters
    ----------
    screen, reference : Slew
        The same slew, screened and verified.
    safe : callable
        A slew's verdict.
    settings : EnvelopeSettings
        The screen's tolerance.
    threshold : float
        The margin at which ``safe`` fails.
    side_limit_n : float or None
        The boom's side-load limit ``safe`` keeps to, N (None: none).

    Returns
    -------
    bool

    Examples
    --------
    >>> from crane_advisor.envelope.cache import SimRecord
    >>> def slew(outcome, margin):
    ...     return SimRecord(outcome=outcome, tipped=outcome is Outcome.TIPPED, reached_target=True,
    ...                      min_stability_margin=margin, peak_swing_deg=1.0, peak_side_load_n=0.0,
    ...                      completion_time_s=1.0, residual_swing_deg=0.1, refined=False, unresolved=False)
    >>> def upright(r):
    ...     return r.outcome is not Outcome.TIPPED
    >>> settings = EnvelopeSettings()
    >>> contradicts(slew(Outcome.OK, 0.02), slew(Outcome.TIPPED, -0.01), upright, settings, 0.0)
    False
    >>> contradicts(slew(Outcome.OK, 0.3), slew(Outcome.TIPPED, 0.25), upright, settings, 0.0)
    True
    """
    if abs(screen.min_stability_margin - reference.min_stability_margin) > settings.screen_tolerance:
        return True
    if side_limit_n is not None and (reference.peak_side_load_n - screen.peak_side_load_n
                                     > (1.0 - SCREEN_SIDE_LOAD_FRACTION) * side_limit_n):
        return True
    if safe(screen) == safe(reference):
        return False
    tolerance = settings.screen_tolerance
    at_threshold = all(abs(s.min_stability_margin - threshold) <= tolerance for s in (screen, reference))
    same_side = side_limit_n is None or ((screen.peak_side_load_n <= side_limit_n)
                                         == (reference.peak_side_load_n <= side_limit_n))
    return not (at_threshold and same_side and screen.outcome in MARGIN_OUTCOMES
                and reference.outcome in MARGIN_OUTCOMES)


def screened_scan(walk: Sequence[float], screen: Callable[[float], S], reference: Callable[[float], S],
                  whole: Callable[[float], S], safe: Callable[[S], bool],
                  scan: Callable[[Callable[[float], S]], ScanOutcome], settings: EnvelopeSettings,
                  side_limit_n: float | None, also: Sequence[float] = (),
                  threshold: float | None = None) -> ScanOutcome | None:
    """The scan screened then verified (module docstring); None for a screen miss (the caller
    scans with the reference engine alone).

    Parameters
    ----------
    walk : sequence of float
        The scan's walk speeds, rising, deg/s (:func:`.scan.walk_speeds`).
    screen : callable
        Speed (deg/s) -> the screen's slew.
    reference : callable
        Speed (deg/s) -> the reference engine's scanned slew (it may end early).
    whole : callable
        Speed (deg/s) -> the reference engine's slew simulated to its end.
    safe : callable
        A slew's verdict.
    scan : callable
        Runs the scan (:func:`.scan.scan_max_safe_speed`) on the speed -> slew it is given.
    settings : EnvelopeSettings
        The thresholds, the screen's margin and tolerance.
    side_limit_n : float or None
        The boom's side-load limit the scan keeps to, N (None: none).
    also : sequence of float
        Speeds simulated by the reference engine anyway (deg/s).
    threshold : float, optional
        As for :func:`verified_speeds`.

    Returns
    -------
    tuple or None
        What ``scan`` returned, every slew in it the reference engine's; None for a miss.
    """
    screened: dict[float, S] = {}
    for speed in walk:
        screened[speed] = screen(speed)
        if not safe(screened[speed]):
            break
    level = max(settings.thresholds) if threshold is None else threshold
    verified = verified_speeds(walk, screened, safe, settings, side_limit_n, also, level)
    for speed in verified:
        record = reference(speed)
        if (record.decided_at_s is not None
                and screened[speed].min_stability_margin - record.min_stability_margin > settings.screen_tolerance):
            record = whole(speed)  # its margin a bound below the screen's: the whole slew's decides
        if contradicts(screened[speed], record, safe, settings, level, side_limit_n):
            return None
    trusted = {speed: screened[speed] for speed in screened if speed not in verified}

    def walked(speed: float) -> S:
        return trusted[speed] if speed in trusted else reference(speed)

    outcome = scan(walked)
    reported = (outcome[1], outcome[3])
    if any(r is not None and any(r is t for t in trusted.values()) for r in reported):
        return None  # never reached with a trusted slew below the screen's first failure: a miss all the same
    return outcome
