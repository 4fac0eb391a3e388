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

from ..commands import CommandKind
from ..slewing import SlewCase
from .cache import SimRecord, _python_warning
from .scan import round_speed, scan_budget, scan_max_safe_speed
from .settings import EnvelopeRow, EnvelopeSettings, FailurePoint, ScanResult

__all__ = ["Task", "Counter", "is_safe", "lookup", "run_scan"]


def lookup(key: str, memo: dict[str, SimRecord] | None, get: Callable[[str], SimRecord | None],
           compute: Callable[[], SimRecord]) -> tuple[SimRecord, str]:
    """The record of ``key`` and where it came from: this run's ``memo`` (``"repeat"``),
    else ``get`` (``"cached"``), else ``compute`` (``"run"``, which stores it); it then
    joins the memo (None: no memo)."""
    record = None if memo is None else memo.get(key)
    source = "repeat"
    if record is None:
        record, source = get(key), "cached"
    if record is None:
        record, source = compute(), "run"
    if memo is not None:
        memo[key] = record
    return record, source


def is_safe(record: SimRecord) -> bool:
    """The envelope's verdict on the slew of ``record``: safe when the crane did not tip and
    the slew reached its target (one that stopped short did not finish, and is never safe),
    with a verdict that does not depend on the time step (an unresolved one is never safe)."""
    return not record.tipped and record.reached_target and not record.unresolved


@dataclass(frozen=True)
class Task:
    """One scan of one chart cell: the unshaped one (with the failure map) or the shaped one."""

    sweep: int  # which crane of the run
    index: int  # which of its planned rows
    plan: EnvelopeRow
    command: CommandKind  # UNSHAPED (with the failure map) or SHAPED

    @property
    def key(self) -> tuple[int, int, CommandKind]:
        """(sweep, row, command): where the task's result goes."""
        return self.sweep, self.index, self.command


def run_scan(task: Task, settings: EnvelopeSettings, max_speed: float,
              simulate: Callable[[SlewCase], SimRecord]) -> dict[str, Any]:
    """One task's work, in order: the failure map (unshaped only), then the scan with
    ``settings``, each slew's record from ``simulate``; ``max_speed`` is the crane's drive
    max, deg/s.
    Returns the failure map, the :class:`ScanResult` and the simulations asked for."""
    plan = task.plan
    assert plan.load_kg is not None
    base = SlewCase(plan.boom_length_m, plan.radius_m, plan.load_kg, max_speed, command=task.command,
                    shaper=settings.shaper, shaper_params=settings.shaper_params, start_deg=settings.start_deg,
                    end_deg=settings.end_deg)
    out: dict[str, Any] = {"sims": 0}

    def run(speed: float) -> SimRecord:
        out["sims"] += 1
        return simulate(base.with_(speed_deg_s=speed))

    if task.command is CommandKind.UNSHAPED:
        failure_map = {}
        for fraction in settings.speed_fractions:
            speed = round_speed(fraction * max_speed)
            record = run(speed)
            failure_map[f"{fraction:g}"] = FailurePoint(
                speed_deg_s=speed, tipped=record.tipped, min_stability_margin=record.min_stability_margin)
        out["failure_map"] = failure_map
    unshaped = task.command is CommandKind.UNSHAPED
    mapped = [round_speed(f * max_speed) for f in settings.speed_fractions] if unshaped else []
    speed, at_speed, limited = scan_max_safe_speed(run, is_safe, max_speed, settings, also=mapped)
    out["scan"] = ScanResult(
        max_safe_speed_deg_s=speed,
        scan_limited=limited,
        peak_swing_deg=None if at_speed is None else at_speed.peak_swing_deg,
        completion_time_s=None if at_speed is None else at_speed.completion_time_s,
        residual_swing_deg=None if at_speed is None else at_speed.residual_swing_deg,
        min_stability_margin=None if at_speed is None else at_speed.min_stability_margin,
    )
    return out


class Counter:
    """Counts finished simulations (from workers' messages) per sweep, reports progress,
    and passes on each distinct cache warning once."""

    def __init__(self, total: int, sweeps: int, progress: Callable[[int, int], None] | None,
                 warn: Callable[[str], None] | None = None) -> None:
        self.total = total
        self.done = 0
        self.skipped = 0  # budget of the scans that ended before using it all
        self.counts = [{"run": 0, "cached": 0, "repeat": 0} for _ in range(sweeps)]
        self.progress = progress
        self.warn = warn or _python_warning
        self.warned: list[str] = []
        self._lock = threading.Lock()

    def warning(self, text: str) -> None:
        """Report ``text`` unless this run already did (every worker may hit the same problem)."""
        with self._lock:
            if text in self.warned:
                return
            self.warned.append(text)
        self.warn(text)

    def put(self, message: tuple[str, Any]) -> None:
        """Count one simulation, ``(source, sweep)``, or pass on a ``("warning", text)``
        (in-process runs use the counter as the queue)."""
        if message[0] == "warning":
            self.warning(message[1])
            return
        source, sweep = message
        with self._lock:
            self.done += 1
            self.counts[sweep][source] += 1
            self._report()

    def listen(self, messages: Any) -> None:
        """Count the workers' messages until a None arrives."""
        while True:
            try:
                message = messages.get(timeout=0.2)
            except queue.Empty:
                continue
            if message is None:
                return
            self.put(message)

    def task_done(self, task: Task, out: dict, settings: EnvelopeSettings) -> None:
        """A scan ended: its unused share of the budget counts as done."""
        with self._lock:
            self.skipped += max(0, scan_budget(settings, task.command is CommandKind.UNSHAPED) - out["sims"])
            self._report()

    def _report(self) -> None:
        if self.progress is not None:
            self.progress(min(self.done + self.skipped, self.total), self.total)
