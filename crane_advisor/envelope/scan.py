"""The max-safe-speed scan: never a safe speed above a failure.

Tip-over is not monotonic in commanded speed (the stop can fall in or out of phase with
the swing), so the scan walks up in steps of ``scan_step`` x max speed and stops at the
first failure; near it, where a failure pocket between two walked speeds matters most, the
walk goes back over the last ``fine_band`` steps below it at half the step
(:func:`fine_speeds`; a failure there is the first failure); then it bisects between the
first failure and the last safe speed down to ``resolution``. The reported speed V has every
walked speed up to V simulated safe, and so has every other speed the caller simulated
anyway (the failure map's) below V. (An envelope's scanned
slews may end once their verdict is decided for the rest, :mod:`crane_advisor.dynamics.rest_bound`:
simulated to the point where a tested bound proves the rest safe.)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import Any

from crane_advisor.envelope.settings import EnvelopeSettings

__all__ = ["scan_max_safe_speed", "scan_budget", "round_speed", "walk_speeds", "walk_budget", "fine_speeds"]


def round_speed(value: float) -> float:
    """A speed ``value`` (deg/s) rounded to 1e-9 deg/s, so that equal speeds give equal
    cache keys.

    Parameters
    ----------
    value : float
        deg/s.

    Returns
    -------
    float

    Examples
    --------
    >>> round_speed(0.1 + 0.2)
    0.3
    """
    return round(value, 9)


def walk_speeds(max_speed: float, settings: EnvelopeSettings, also: Iterable[float] = ()) -> list[float]:
    """The speeds the scan's walk visits, in order: every ``scan_step`` x ``max_speed`` up to
    ``scan_limit`` x ``max_speed``, with the speeds of ``also`` in that range.

    Parameters
    ----------
    max_speed : float
        The drive's max slew speed, deg/s.
    settings : EnvelopeSettings
        The scan's step and limit.
    also : iterable of float
        Further speeds, deg/s.

    Returns
    -------
    list of float
        deg/s, rising, each :func:`round_speed`-ed.

    Examples
    --------
    >>> walk_speeds(10.0, EnvelopeSettings(scan_step=0.25, resolution=0.05, scan_limit=1.0), also=[6.0, 11.0])
    [2.5, 5.0, 6.0, 7.5, 10.0]
    """
    step = settings.scan_step * max_speed
    count = int(math.floor(settings.scan_limit / settings.scan_step + 1e-9))
    top = round_speed(count * step)
    return sorted({round_speed(k * step) for k in range(1, count + 1)}
                  | {round_speed(v) for v in also if 0 < round_speed(v) <= top})


def fine_speeds(failed: float, max_speed: float, settings: EnvelopeSettings) -> list[float]:
    """The half-step speeds the walk goes back over below its first failure ``failed``: the
    midpoints ``(k + 1/2) scan_step max_speed`` of the scan grid within ``fine_band`` steps
    below it, above 0.

    Parameters
    ----------
    failed : float
        The walk's first failure, deg/s.
    max_speed : float
        The drive's max slew speed, deg/s.
    settings : EnvelopeSettings
        The scan's step and fine band.

    Returns
    -------
    list of float
        deg/s, rising, each :func:`round_speed`-ed.

    Examples
    --------
    >>> settings = EnvelopeSettings(scan_step=0.1, resolution=0.01, fine_band=2)
    >>> fine_speeds(5.0, 10.0, settings), fine_speeds(1.0, 10.0, settings), fine_speeds(3.2, 10.0, settings)
    ([3.5, 4.5], [0.5], [1.5, 2.5])
    """
    step = settings.scan_step * max_speed
    band = settings.fine_band * step
    k = int(math.floor(failed / step - 0.5 + 1e-9))  # the highest midpoint below the failure
    speeds = {round_speed((j + 0.5) * step) for j in range(k, k - settings.fine_band - 1, -1) if j >= 0}
    return sorted(v for v in speeds if failed - band - 1e-9 * step < v < failed)


def scan_max_safe_speed(
    simulate: Callable[[float], Any],
    safe: Callable[[Any], bool],
    max_speed: float,
    settings: EnvelopeSettings,
    also: Iterable[float] = (),
) -> tuple[float, Any, bool, Any]:
    """Largest speed V with every scanned speed up to V safe, the result there, and the
    result of the slowest failure above it.

    Parameters
    ----------
    simulate : callable
        Speed (deg/s) -> result of the slew at that speed.
    safe : callable
        Result -> whether that slew was safe.
    max_speed : float
        The drive's max slew speed, deg/s: steps, resolution and limit are fractions of it.
    settings : EnvelopeSettings
        What to sweep.
    also : iterable of float
        Further speeds (deg/s) simulated anyway (e.g. the failure map's): the walk visits
        them in order with the scan speeds, so that none of them failed below V.

    Returns
    -------
    speed : float
        V, deg/s (0 when the lowest scanned speed already failed).
    result : object or None
        The result at V (None when V is 0).
    limited : bool
        The scan reached ``scan_limit`` x max speed without a failure (the true limit
        is higher).
    failure : object or None
        The result at the slowest failing speed simulated above V (what set the limit;
        None when ``limited``).

    Examples
    --------
    >>> settings = EnvelopeSettings(scan_step=0.1, resolution=0.025, scan_limit=1.0)
    >>> speed, result, limited, failure = scan_max_safe_speed(lambda v: v, lambda v: v < 0.62, 1.0, settings)
    >>> speed, limited, failure
    (0.6, False, 0.625)

    A failure pocket at 0.55 between the walked 0.5 and 0.6 is found by the walk back at half
    the step, and sets the limit (bisected below it):

    >>> pocket = scan_max_safe_speed(lambda v: v, lambda v: v < 0.62 and v != 0.55, 1.0, settings)
    >>> pocket[0], pocket[3]
    (0.525, 0.55)
    """
    walked: dict[float, Any] = {}  # the safe speeds walked

    def walk(speeds: Iterable[float]) -> tuple[float | None, Any]:
        """Walk ``speeds`` up to the first failure (speed and result; None: none), keeping the safe ones."""
        for speed in speeds:
            if speed not in walked:
                result = simulate(speed)
                if not safe(result):
                    return speed, result
                walked[speed] = result
        return None, None

    failed, failure = walk(walk_speeds(max_speed, settings, also))
    if failed is None:
        last = max(walked, default=0.0)
        return last, walked.get(last), True, None
    pocket, in_pocket = walk(fine_speeds(failed, max_speed, settings))  # back over the band at half the step
    if pocket is not None:
        failed, failure = pocket, in_pocket
    low = max((v for v in walked if v < failed), default=0.0)
    last_result = walked.get(low)
    high = failed
    while high - low > settings.resolution * max_speed * (1 + 1e-9):
        mid = round_speed(0.5 * (low + high))
        result = simulate(mid)
        if not safe(result):
            high, failure = mid, result
        else:
            low, last_result = mid, result
    return low, (last_result if low > 0 else None), False, failure


def scan_budget(settings: EnvelopeSettings, failure_map: bool) -> int:
    """Most simulations one scan with ``settings`` can take: every scan speed, the walk back
    over the fine band, the bisection, and the failure map's speeds when ``failure_map``.

    Parameters
    ----------
    settings : EnvelopeSettings
        The sweep's settings.
    failure_map : bool
        Count the failure map's slews too.

    Returns
    -------
    int
    """
    bisection = int(math.ceil(math.log2(settings.scan_step / settings.resolution))) + 1
    return walk_budget(settings, failure_map) + settings.fine_band + bisection


def walk_budget(settings: EnvelopeSettings, failure_map: bool) -> int:
    """Most speeds the walk of one scan with ``settings`` visits (:func:`walk_speeds`): every
    scan speed, and the failure map's speeds when ``failure_map``.

    Parameters
    ----------
    settings : EnvelopeSettings
        The sweep's settings.
    failure_map : bool
        Count the failure map's speeds too.

    Returns
    -------
    int

    Examples
    --------
    >>> walk_budget(EnvelopeSettings(), True)
    43
    """
    scan = int(math.floor(settings.scan_limit / settings.scan_step + 1e-9))
    return scan + (len(settings.speed_fractions) if failure_map else 0)
