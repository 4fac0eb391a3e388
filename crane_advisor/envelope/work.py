"""The unit of an envelope sweep, shared by the local pool (:mod:`.runner`) and a dask
cluster (:mod:`.cluster`): a task (one chart cell's scan), how it runs, the envelope's
verdict, the record lookup (this run's memo, the cache, a new simulation) and the counter
behind the progress bar."""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.dynamics.outcome import Outcome
from crane_advisor.dynamics.side_load import AdviceLimit
from crane_advisor.envelope.cache import SimRecord, _python_warning
from crane_advisor.envelope.scan import round_speed, scan_budget, scan_max_safe_speed, walk_budget, walk_speeds
from crane_advisor.envelope.screening import screened_scan
from crane_advisor.envelope.settings import EnvelopeRow, EnvelopeSettings, FailurePoint, ScanResult

__all__ = ["Task", "Counter", "SEED_ACCEPTS", "is_safe", "lookup", "run_scan", "task_budget"]


def lookup(key: str, memo: dict[str, SimRecord] | None, get: Callable[[str], SimRecord | None],
           compute: Callable[[], SimRecord]) -> tuple[SimRecord, str]:
    """The record of ``key`` and where it came from: this run's ``memo`` (``"repeat"``),
    else ``get`` (``"cached"``), else ``compute`` (``"run"``, which stores it); it then
    joins the memo (None: no memo).

    Parameters
    ----------
    key : str
        The case's cache key.
    memo : dict of str to SimRecord or None
        This run's records.
    get : callable
        The cache's lookup.
    compute : callable
        Simulates the case.

    Returns
    -------
    record : SimRecord
    source : str
        'repeat', 'cached' or 'run'.
    """
    record = None if memo is None else memo.get(key)
    source = "repeat"
    if record is None:
        record, source = get(key), "cached"
    if record is None:
        record, source = compute(), "run"
    if memo is not None:
        memo[key] = record
    return record, source


#: The outcomes the seed's criterion (no reserve asked) accepts: the crane did not tip, the
#: drive held it and the slew reached its target; a side may have lifted (not advice).
SEED_ACCEPTS = frozenset({Outcome.OK, Outcome.LIFTED})


def is_safe(record: SimRecord, reserve: float | None = None) -> bool:
    """The envelope's verdict on the slew of ``record``: with a ``reserve`` (the advice's
    criterion; the case asked for it, so the record's outcome says whether it was kept) only
    ``ok``; without one, the seed's criterion: ``ok`` or ``lifted``
    (:data:`SEED_ACCEPTS`). Every other outcome (tipped, drive overpowered, target not
    reached, not finished) is never acceptable.

    Parameters
    ----------
    record : SimRecord
        One simulated slew.
    reserve : float, optional
        A fraction of the static margin, in (0, 1) (None: the seed's tip-over criterion).

    Returns
    -------
    bool
    """
    return record.outcome is Outcome.OK if reserve is not None else record.outcome in SEED_ACCEPTS


@dataclass(frozen=True)
class Task:
    """One scan of one chart cell: the unshaped one (with the failure map) or the shaped one.

    Attributes
    ----------
    sweep : int
        Which crane of the run.
    index : int
        Which of its planned rows.
    plan : EnvelopeRow
        The planned row (cell and load).
    command : CommandKind
        UNSHAPED (with the failure map) or SHAPED.
    """

    sweep: int  # which crane of the run
    index: int  # which of its planned rows
    plan: EnvelopeRow
    command: CommandKind  # UNSHAPED (with the failure map) or SHAPED

    @property
    def key(self) -> tuple[int, int, CommandKind]:
        """(sweep, row, command): where the task's result goes."""
        return self.sweep, self.index, self.command


def task_budget(task: Task, settings: EnvelopeSettings) -> int:
    """Most simulations :func:`run_scan` usually asks for in ``task``: its scan's budget
    (:func:`.scan.scan_budget`, the failure map's slews included when unshaped), with
    ``settings.early_stop`` the slew at the speed found simulated again to its end, and with a
    screen its walk (:func:`.scan.walk_budget`). A screen miss, too, runs past it. A scan
    whose early stops were proven wrong is run again, past this budget.

    Parameters
    ----------
    task : Task
        The scan.
    settings : EnvelopeSettings
        The sweep's settings.

    Returns
    -------
    int
    """
    unshaped = task.command is CommandKind.UNSHAPED
    screen = 0 if settings.screen_engine is None else walk_budget(settings, unshaped)
    return scan_budget(settings, unshaped) + (1 if settings.early_stop else 0) + screen


def run_scan(task: Task, settings: EnvelopeSettings, max_speed: float,
             simulate: Callable[[SlewCase], SimRecord],
             screen: Callable[[SlewCase], SimRecord] | None = None) -> dict[str, Any]:
    """One task's work, in order: the failure map (unshaped only), then the scan with
    ``settings``, each slew's record from ``simulate``; ``max_speed`` is the crane's drive
    max, deg/s. With ``screen`` (the screen engine's records) the scan is screened, then
    verified (:mod:`.screening`): ``simulate`` runs only the slews that decide it, and a screen
    miss runs the scan again with ``simulate`` alone (``"screen_miss"``).

    The failure map's slews are simulated to their end. With ``settings.early_stop`` the
    scan's stop once their verdict is decided (``SlewCase.early_stop``,
    :mod:`crane_advisor.dynamics.rest_bound`), and the slew at the speed found is simulated to its
    end for the metrics reported. Should that
    slew not be safe after all (the bound failed), the scan is run again with every slew
    to its end, and the task says so (``"bound_failed"``).

    Returns the failure map, the :class:`ScanResult`, the simulations asked for and how
    many of them ended early.

    Parameters
    ----------
    task : Task
        The scan.
    settings : EnvelopeSettings
        The sweep's settings.
    max_speed : float
        deg/s.
    simulate : callable
        A case's record, by the sweep's engine.
    screen : callable, optional
        A case's record, by the screen's engine (None: no screen).

    Returns
    -------
    dict
        ``failure_map`` (unshaped), ``scan``, ``sims`` (the engine's slews asked for),
        ``screen_sims`` (the screen's), ``ended_early`` and, if so, ``bound_failed`` and ``screen_miss``.
    """
    plan = task.plan
    assert plan.load_kg is not None
    base = SlewCase(plan.boom_length_m, plan.radius_m, plan.load_kg, max_speed, command=task.command,
                    shaper=settings.shaper, shaper_params=settings.shaper_params, start_deg=settings.start_deg,
                    end_deg=settings.end_deg, thresholds=settings.thresholds)
    out: dict[str, Any] = {"sims": 0, "screen_sims": 0, "ended_early": 0}
    done: dict[tuple[float, bool], SimRecord] = {}  # (speed, early stop) -> its slew

    def run(speed: float, early: bool) -> SimRecord:
        for kind in (False, early):  # a slew simulated to its end serves an early-stopped one too
            if (speed, kind) in done:
                return done[speed, kind]
        out["sims"] += 1
        record = simulate(base.with_(speed_deg_s=speed, early_stop=early))
        done[speed, early] = record
        out["ended_early"] += record.decided_at_s is not None
        return record

    def screened(speed: float) -> SimRecord:
        assert screen is not None
        out["screen_sims"] += 1
        return screen(base.with_(speed_deg_s=speed))  # whole: the reduced-order engine has no early stop

    unshaped = task.command is CommandKind.UNSHAPED
    mapped = [round_speed(f * max_speed) for f in settings.speed_fractions] if unshaped else []
    if unshaped:
        failure_map = {}
        for fraction, speed in zip(settings.speed_fractions, mapped, strict=True):
            record = run(speed, early=False)
            failure_map[f"{fraction:g}"] = FailurePoint(
                speed_deg_s=speed, tipped=record.tipped, min_stability_margin=record.min_stability_margin,
                outcome=record.outcome)
        out["failure_map"] = failure_map
    # the advice (a reserve) keeps to the boom's side-load limit (crane_advisor.dynamics.side_load)
    side_limit = plan.side_load_limit_n if settings.reserve is not None else None

    def safe(record: SimRecord) -> bool:
        return is_safe(record, settings.reserve) and (side_limit is None or record.peak_side_load_n <= side_limit)

    def scanned(speed: float) -> SimRecord:
        record = run(speed, early=settings.early_stop)
        if side_limit is not None and record.decided_at_s is not None and record.peak_side_load_n > side_limit:
            record = run(speed, early=False)  # the rest's side-load bound passed the limit: the whole slew decides
        return record

    def scan(simulated: Callable[[float], SimRecord]) -> tuple[float, Any, bool, Any]:
        return scan_max_safe_speed(simulated, safe, max_speed, settings, also=mapped)

    found = None
    if screen is not None:
        walk = walk_speeds(max_speed, settings, also=mapped)
        found = screened_scan(walk, screened, scanned, lambda v: run(v, early=False), safe, scan, settings, side_limit,
                              also=mapped)
        out["screen_miss"] = found is None
    speed, at_speed, limited, failure = found or scan(scanned)
    if at_speed is not None and at_speed.decided_at_s is not None:
        at_speed = run(speed, early=False)
        if not safe(at_speed):
            out["bound_failed"] = True
            speed, at_speed, limited, failure = scan_max_safe_speed(lambda v: run(v, early=False), safe, max_speed,
                                                                    settings, also=mapped)
    out["scan"] = ScanResult(
        max_safe_speed_deg_s=speed,
        scan_limited=limited,
        limited_by=None if failure is None else (failure.outcome if failure.outcome.failure else AdviceLimit.SIDE_LOAD),
        peak_swing_deg=None if at_speed is None else at_speed.peak_swing_deg,
        completion_time_s=None if at_speed is None else at_speed.completion_time_s,
        residual_swing_deg=None if at_speed is None else at_speed.residual_swing_deg,
        min_stability_margin=None if at_speed is None else at_speed.min_stability_margin,
    )
    return out


class Counter:
    """Counts finished simulations (from workers' messages) per sweep, reports progress,
    and passes on each distinct cache warning once.

    Parameters
    ----------
    total : int
        Simulations the run may take (the progress bar's end).
    sweeps : int
        Cranes in the run.
    progress : callable or None
        Called with (done, total).
    warn : callable, optional
        Called with each distinct warning.
    """

    def __init__(self, total: int, sweeps: int, progress: Callable[[int, int], None] | None,
                 warn: Callable[[str], None] | None = None) -> None:
        self.total = total
        self.done = 0
        self.skipped = 0  # budget of the scans that ended before using it all
        self.counts = [{"run": 0, "cached": 0, "repeat": 0} for _ in range(sweeps)]
        self.ended_early = [0] * sweeps  # scanned slews (run or cached) that ended with their verdict decided
        self.slews = [{"reference": 0, "screen": 0, "misses": 0} for _ in range(sweeps)]  # asked for by the scans
        self.progress = progress
        self.warn = warn or _python_warning
        self.warned: list[str] = []
        self._lock = threading.Lock()

    def warning(self, text: str) -> None:
        """Report ``text`` unless this run already did (every worker may hit the same problem).

        Parameters
        ----------
        text : str
            The warning.
        """
        with self._lock:
            if text in self.warned:
                return
            self.warned.append(text)
        self.warn(text)

    def put(self, message: tuple[str, Any]) -> None:
        """Count one simulation, ``(source, sweep)``, or pass on a ``("warning", text)``
        (in-process runs use the counter as the queue).

        Parameters
        ----------
        message : tuple
            ``(source, sweep)`` or ``("warning", text)``.
        """
        if message[0] == "warning":
            self.warning(message[1])
            return
        source, sweep = message
        with self._lock:
            self.done += 1
            self.counts[sweep][source] += 1
            self._report()

    def listen(self, messages: Any) -> None:
        """Count the workers' messages until a None arrives.

        Parameters
        ----------
        messages : queue
            The workers' queue.
        """
        while True:
            try:
                message = messages.get(timeout=0.2)
            except queue.Empty:
                continue
            if message is None:
                return
            self.put(message)

    def task_done(self, task: Task, out: dict, settings: EnvelopeSettings) -> None:
        """A scan ended: its unused share of the budget counts as done; a scan whose early
        stops were proven wrong is reported.

        Parameters
        ----------
        task : Task
            The scan.
        out : dict
            What :func:`run_scan` returned.
        settings : EnvelopeSettings
            The sweep's settings.
        """
        if out.get("bound_failed"):
            plan = task.plan
            self.warning(f"the rest-of-slew bound failed at boom {plan.boom_length_m:g} m, radius {plan.radius_m:g} m"
                         f" ({task.command.value}): that scan was run again with every slew to its end")
        with self._lock:
            self.ended_early[task.sweep] += out.get("ended_early", 0)
            slews = self.slews[task.sweep]
            slews["reference"] += out["sims"]
            slews["screen"] += out.get("screen_sims", 0)
            slews["misses"] += bool(out.get("screen_miss"))
            self.skipped += max(0, task_budget(task, settings) - out["sims"] - out.get("screen_sims", 0))
            self._report()

    def _report(self) -> None:
        if self.progress is not None:
            self.progress(min(self.done + self.skipped, self.total), self.total)
