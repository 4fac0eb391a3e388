"""The dynamic check of one lift: for one command, the scans of the reserve kept, the lift-off
and the tip-over speed (sharing their slews), and the recommended speed re-checked.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.result import SlewResult
from crane_advisor.dynamics.side_load import AdviceLimit, SideLoadLimit, within
from crane_advisor.engines import run_refined
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.envelope.scan import round_speed, scan_max_safe_speed, walk_speeds
from crane_advisor.envelope.screening import screened_scan
from crane_advisor.envelope.settings import ENGINE_ALLOWANCE
from crane_advisor.lift.outcome import SpeedLimits
from crane_advisor.statics.crane import Crane

__all__ = ["ENGINE_ALLOWANCE", "keeps_reserve", "advisable", "limit_of", "joystick_percent", "reserve_statement"]



def keeps_reserve(result: SlewResult, reserve: float) -> bool:
    """The advice criterion: the slew's outcome is ``ok`` (it reached its target, the drive
    held it, no pad lifted off, the crane did not tip, the verdict does not depend on the time
    step) and its stability margin stayed at or above ``reserve``.

    Parameters
    ----------
    result : SlewResult
        One simulated slew.
    reserve : float
        Fraction of the static margin.

    Returns
    -------
    bool
    """
    return result.outcome is Outcome.OK and result.min_stability_margin >= reserve


def advisable(result: SlewResult, reserve: float, side_limit: SideLoadLimit) -> bool:
    """The advice criterion: :func:`keeps_reserve` with the reserve and its
    :data:`ENGINE_ALLOWANCE`, and the slew's peak side load within ``side_limit``
    (:mod:`crane_advisor.dynamics.side_load`).

    Parameters
    ----------
    result : SlewResult
        One simulated slew.
    reserve : float
        Fraction of the static margin.
    side_limit : SideLoadLimit
        The boom's side-load limit at the tip.

    Returns
    -------
    bool
    """
    return keeps_reserve(result, reserve + ENGINE_ALLOWANCE) and within(result.peak_side_load_n, side_limit)


def reserve_statement(reserve: float) -> str:
    """The reserve an advice keeps, with the engines' allowance, in words.

    Parameters
    ----------
    reserve : float
        Fraction of the static margin.

    Returns
    -------
    str

    Examples
    --------
    >>> reserve_statement(0.25)
    'reserve 25 % of the static margin + 2 % for the disagreement between engines'
    """
    return (f"reserve {100 * reserve:.0f} % of the static margin + {100 * ENGINE_ALLOWANCE:.0f} % for the"
            " disagreement between engines")


def limit_of(failure: SlewResult | None) -> Outcome | AdviceLimit | None:
    """What a failed slew names as the limit it set: its outcome when the slew failed as a
    slew, else ``side_load`` (the slew ended ``ok`` and kept the reserve; only its side load
    was over the limit). None without a failure.

    Parameters
    ----------
    failure : SlewResult or None
        The slowest slew above a limit that :func:`advisable` refused.

    Returns
    -------
    Outcome, AdviceLimit or None
    """
    if failure is None:
        return None
    return failure.outcome if failure.outcome.failure else AdviceLimit.SIDE_LOAD


def joystick_percent(speed_deg_s: float, drive_max_deg_s: float) -> int:
    """A speed as a whole percentage of the drive max, rounded down (an operator's limit
    is never rounded up).

    Parameters
    ----------
    speed_deg_s, drive_max_deg_s : float
        deg/s.

    Returns
    -------
    int

    Examples
    --------
    >>> joystick_percent(19.97, 30.1), joystick_percent(30.1, 30.1)
    (66, 100)
    """
    return int(math.floor(100.0 * speed_deg_s / drive_max_deg_s + 1e-9))


class SlewCounter:
    """Progress over slews, with a fixed upper-bound total.

    Parameters
    ----------
    progress : callable or None
        Called with (done, total) after each slew.
    total : int
        The upper bound on the slews.
    """

    def __init__(self, progress: Callable[[int, int], None] | None, total: int) -> None:
        self.progress, self.total, self.done = progress, total, 0

    def step(self) -> None:
        """Count one slew and report progress."""
        self.done += 1
        if self.progress is not None:
            self.progress(self.done, self.total)

    def finish(self) -> None:
        """Report the whole total done (the scans may have needed fewer slews)."""
        if self.progress is not None:
            self.progress(self.total, self.total)


def speed_limits(crane: Crane, case: SlewCase, simulator: Any, reserve: float, settings: EnvelopeSettings,
                 counter: SlewCounter, side_limit: SideLoadLimit,
                 simulate: Callable[[SlewCase], SlewResult] | None = None,
                 screen: Callable[[SlewCase], SlewResult] | None = None) -> SpeedLimits:
    """The three scans of one command (reserve, lift-off, tip-over), sharing their slews; with
    ``screen``, each screened then verified as the envelope's (:mod:`crane_advisor.envelope.screening`),
    a screen miss scanned again by the engine alone.

    Parameters
    ----------
    crane : Crane
        The crane, built once from its spec.
    case : SlewCase
        The lift's slew (its command: unshaped or shaped); the speed is scanned.
    simulator : Simulator
        An open engine.
    reserve : float
        Stability reserve of the advice, a fraction of the static margin.
    settings : EnvelopeSettings
        The scan's step, resolution and limit.
    counter : SlewCounter
        Counts the slews.
    side_limit : SideLoadLimit
        The boom's side-load limit at the tip: a speed whose slew passes it is not advised.
    simulate : callable, optional
        A case's whole result by the engine (default: ``simulator``'s, refined).
    screen : callable, optional
        A case's whole result by the screen's engine (None: no screen).

    Returns
    -------
    SpeedLimits
    """
    drive_max = crane.drive.max_speed_deg_s
    memo: dict[float, SlewResult] = {}

    threshold = reserve + ENGINE_ALLOWANCE
    screened: dict[float, SlewResult] = {}
    misses = 0

    def run(speed: float) -> SlewResult:
        speed = round_speed(speed)
        if speed not in memo:
            slew = case.with_(speed_deg_s=speed, thresholds=(0.0, threshold))
            memo[speed] = run_refined(simulator, crane, slew) if simulate is None else simulate(slew)
            counter.step()
        return memo[speed]

    def screened_run(speed: float) -> SlewResult:
        assert screen is not None
        if speed not in screened:
            screened[speed] = screen(case.with_(speed_deg_s=speed, thresholds=(0.0, threshold)))
            counter.step()
        return screened[speed]

    def scan(criterion: Callable[[SlewResult], bool], fails_at: float,
             side_n: float | None) -> tuple[float, Any, bool, Any]:
        nonlocal misses

        def plain(slews: Callable[[float], SlewResult]) -> tuple[float, Any, bool, Any]:
            return scan_max_safe_speed(slews, criterion, drive_max, settings)

        if screen is None:
            return plain(run)
        found = screened_scan(walk_speeds(drive_max, settings), screened_run, run, run, criterion,
                              plain, settings, side_n, threshold=fails_at)
        if found is None:
            misses += 1
            found = plain(run)
        return found

    def lifted(r: SlewResult) -> bool:
        return r.tipped or r.lift_off_time_s is not None

    def advised(r: SlewResult) -> bool:
        return advisable(r, reserve, side_limit)

    side_n = side_limit.newtons if math.isfinite(side_limit.newtons) else None
    safe_v, _, limited, failure = scan(advised, threshold, side_n)
    lift_v, _, no_lift, _ = scan(lambda r: not lifted(r), 0.0, None)
    tip_v, _, no_tip, _ = scan(lambda r: not r.tipped, 0.0, None)
    lift_off = None if no_lift else min(s for s, r in memo.items() if s > lift_v and lifted(r))
    tip_over = None if no_tip else min(s for s, r in memo.items() if s > tip_v and r.tipped)
    recommended = drive_max if safe_v >= drive_max else safe_v
    at = None
    if recommended > 0:
        at = run(recommended)
        if not advised(at):  # the drive max between scanned speeds, and unlike them
            below = sorted(s for s in memo if s < recommended)
            recommended, at = 0.0, None
            for s in below:
                if not advised(memo[s]):
                    break
                recommended, at = s, memo[s]
    return SpeedLimits(
        command=CommandKind(case.command), max_safe_deg_s=safe_v, limited=limited,
        limited_by=limit_of(failure), lift_off_deg_s=lift_off,
        tip_over_deg_s=tip_over, scan_limit_deg_s=round_speed(settings.scan_limit * drive_max),
        recommended_deg_s=recommended, joystick_percent=joystick_percent(recommended, drive_max),
        at_recommended=at, simulations=len(memo), side_load_limit=side_limit, screen_slews=len(screened),
        screen_misses=misses,
    )
