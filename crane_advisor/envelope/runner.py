"""Running a sweep: plan the chart cells, run the scans in worker processes (or on a
dask.distributed cluster, :mod:`.cluster`), keep every simulation in the cache the
moment it finishes.

Results do not depend on the number of worker processes: each simulation is
deterministic (its world is rebuilt) and each scan is sequential. Nor do they depend on
the cache: a cache problem, in this process or a worker, is reported once through
``warn`` and the sweep goes on without it (:mod:`.cache`). One run may sweep several
cranes (a fleet): their scans share the workers and the progress total.

Worker processes and the manager process die with the process that started them: on
Linux the kernel sends them SIGKILL (``PR_SET_PDEATHSIG``), and everywhere a watchdog
thread ends them when their parent process changes (:mod:`crane_advisor.core.processes`).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.managers import SyncManager
from pathlib import Path
from typing import Any

from crane_advisor.core.errors import InputError
from crane_advisor.core.processes import die_with_parent
from crane_advisor.crane_spec.document import CraneSpec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.dynamics.model import slew_model
from crane_advisor.dynamics.side_load import side_load_limit
from crane_advisor.engines import Engine, Simulator, open_simulator, run_refined
from crane_advisor.envelope.cache import ResultCache, SimRecord, case_key, code_version
from crane_advisor.envelope.settings import Envelope, EnvelopeRow, EnvelopeSettings, NotSimulated, slope_data
from crane_advisor.envelope.work import Counter, Task, lookup, run_scan, task_budget
from crane_advisor.statics.chart import Unrated, chart_cell
from crane_advisor.statics.crane import Crane, clears_ground
from crane_advisor.statics.slope import LEVEL, Slope

__all__ = ["plan_cells", "compute_envelope", "compute_envelopes"]


def plan_cells(crane: Crane, settings: EnvelopeSettings) -> list[EnvelopeRow]:
    """The rated chart cells to sweep, with the load each is simulated at: envelope rows
    without results yet (a row that will not be simulated has its reason).

    Parameters
    ----------
    crane : Crane
        The crane, built once from its spec.
    settings : EnvelopeSettings
        What to sweep.

    Returns
    -------
    list of EnvelopeRow
        By boom length, then radius.
    """
    lengths = settings.boom_lengths_m or crane.boom_lengths
    lengths = tuple(crane.boom_length(x) for x in lengths)
    plans = []
    for length in sorted(lengths):
        for radius in sorted(crane.chart_radii):
            cell = chart_cell(crane, length, radius)
            if cell.reason is Unrated.LOAD_ON_GROUND:  # the chart does not rate it: say why it is not simulated
                reason = NotSimulated.LOAD_ON_GROUND
                note = f"{reason.describe()} (boom tip {crane.pose(length, radius).tip_z:.3g} m high)"
                plans.append(EnvelopeRow(boom_length_m=length, radius_m=radius, load_kg=None,
                                         rated_load_kg=None, reason=reason, note=note))
                continue
            if cell.rated_load_kg is None:
                continue
            if settings.load_fraction is None:
                load = cell.rated_load_kg
            elif cell.tipping_load_kg is None:
                reason = NotSimulated.NO_TIPPING_LOAD
                plans.append(EnvelopeRow(boom_length_m=length, radius_m=radius, load_kg=None,
                                         rated_load_kg=cell.rated_load_kg, reason=reason, note=reason.describe()))
                continue
            else:
                load = settings.load_fraction * cell.tipping_load_kg
            pose = crane.pose(length, radius)
            if not clears_ground(crane, pose):
                reason = NotSimulated.LOAD_ON_GROUND
                note = f"{reason.describe()} (boom tip {pose.tip_z:.3g} m high)"
                plans.append(EnvelopeRow(boom_length_m=length, radius_m=radius, load_kg=None,
                                         rated_load_kg=cell.rated_load_kg, reason=reason, note=note))
                continue
            slew_model(crane, SlewCase(length, radius, load, crane.drive.max_speed_deg_s))
            side = side_load_limit(crane, (length,), length, radius, cell.rated_load_kg).newtons
            plans.append(EnvelopeRow(boom_length_m=length, radius_m=radius, load_kg=load,
                                     rated_load_kg=cell.rated_load_kg, side_load_limit_n=side))
    return plans


# --- workers ----------------------------------------------------------------------------


class _Worker:
    """One process's simulator, cache connection and memo of this run's results, for one
    crane (the ``sweep``-th of the run) and engine."""

    def __init__(self, spec_json: str, config: str | None, engine: Engine, cache_dir: str | None, version: str,
                 messages: Any, memo: bool, sweep: int = 0, slope: Slope = LEVEL) -> None:
        crane = Crane.from_spec(CraneSpec.model_validate_json(spec_json), config)
        self.crane = crane if slope.level else crane.with_slope(slope)
        self.engine = Engine(engine)
        self.version = version
        self.messages = messages
        self.sweep = sweep
        warn = None if messages is None else lambda text: messages.put(("warning", text))
        self.cache = ResultCache(None if cache_dir is None else Path(cache_dir), warn=warn)
        self.memo: dict[str, SimRecord] | None = {} if memo else None
        self._simulators: dict[Engine, Simulator] = {}

    def simulate(self, case: SlewCase, engine: Engine | None = None) -> SimRecord:
        """The record of ``case`` by ``engine`` (default: the sweep's): from this run's memo, the
        cache, or a new simulation."""
        engine = engine or self.engine
        key = case_key(self.crane.digest, engine.value, self.version, case.key())

        def run() -> SimRecord:
            if engine not in self._simulators:
                self._simulators[engine] = open_simulator(engine)
            record = SimRecord.model_validate(run_refined(self._simulators[engine], self.crane, case).to_dict())
            self.cache.put(key, record)
            return record

        record, source = lookup(key, self.memo, self.cache.get, run)
        if self.messages is not None:
            self.messages.put((source, self.sweep))
        return record

    def close(self) -> None:
        """Release the simulator and the cache connection."""
        for simulator in self._simulators.values():
            simulator.close()
        self.cache.close()


_WORKER: list[_Worker] = []  # the current process's workers, one per sweep (pool initializer sets them)


# per sweep: the spec's JSON, its configuration, the engine, the crane's slope
Sweeps = tuple[tuple[str, str | None, Engine, Slope], ...]


def _worker_init(sweeps: Sweeps, cache_dir: str | None, version: str, messages: Any, memo: bool) -> None:
    _WORKER[:] = [_Worker(spec, config, engine, cache_dir, version, messages, memo, n, slope)
                  for n, (spec, config, engine, slope) in enumerate(sweeps)]


def _pool_init(parent: int, sweeps: Sweeps, cache_dir: str | None, version: str, messages: Any, memo: bool) -> None:
    """A pool worker's initializer: die with the ``parent`` process, then set up."""
    die_with_parent(parent)
    _worker_init(sweeps, cache_dir, version, messages, memo)


def _run_task(task: Task, settings: EnvelopeSettings) -> tuple[tuple[int, int, CommandKind], dict[str, Any]]:
    worker = _WORKER[task.sweep]
    engine = settings.screen_engine
    screen = None if engine is None else (lambda case: worker.simulate(case, engine))
    return task.key, run_scan(task, settings, worker.crane.drive.max_speed_deg_s, worker.simulate, screen)


# --- the sweep --------------------------------------------------------------------------


def compute_envelope(
    crane: Crane | CraneSpec,
    settings: EnvelopeSettings | None = None,
    jobs: int | None = None,
    cache_dir: Path | None = None,
    progress: Callable[[int, int], None] | None = None,
    memo: bool = True,
    warn: Callable[[str], None] | None = None,
    scheduler: str | None = None,
) -> Envelope:
    """Sweep every chart cell of ``crane``.

    Parameters
    ----------
    crane : Crane or CraneSpec
        The crane (a spec is built into one).
    settings : EnvelopeSettings, optional
        Default: ``EnvelopeSettings()``.
    jobs : int, optional
        Worker processes (default: all cores; 1 runs in this process). With
        ``scheduler="local"``: the local cluster's workers.
    cache_dir : Path, optional
        Where finished simulations are kept (None: no cache).
    progress : callable, optional
        ``progress(done, total)`` as simulations finish. ``total`` stays fixed: the most
        simulations the sweep can take; ``done`` counts the finished ones plus the unused
        share of every scan that ended early, so it reaches ``total`` at the end.
    memo : bool
        Reuse a simulation repeated within this run (False: run every one).
    warn : callable, optional
        ``warn(message)`` once for each problem with the cache (a damaged file set
        aside, a folder that cannot be written, a full disk): the sweep goes on and its
        results are those of a run without a cache. Like ``progress`` it may be called
        from a helper thread. Default: a :class:`~crane_advisor.envelope.cache.CacheWarning`.
    scheduler : str, optional
        Run the scans on a dask.distributed cluster: a scheduler's address
        (``"tcp://host:8786"``) or ``"local"`` for a local cluster of ``jobs`` workers
        (:mod:`.cluster`; the optional extra ``crane-advisor[dask]``). None: this
        machine's process pool.

    Returns
    -------
    Envelope
    """
    return compute_envelopes([(crane, settings or EnvelopeSettings())], jobs=jobs, cache_dir=cache_dir,
                             progress=progress, memo=memo, warn=warn, scheduler=scheduler)[0]


def compute_envelopes(
    sweeps: Sequence[tuple[Crane | CraneSpec, EnvelopeSettings]],
    jobs: int | None = None,
    cache_dir: Path | None = None,
    progress: Callable[[int, int], None] | None = None,
    memo: bool = True,
    warn: Callable[[str], None] | None = None,
    scheduler: str | None = None,
) -> list[Envelope]:
    """Sweep several cranes (a fleet) in one run: their scans share the workers, the
    cache and one progress total. Each envelope equals :func:`compute_envelope`'s.

    Parameters
    ----------
    sweeps : sequence of (Crane or CraneSpec, EnvelopeSettings)
        Each crane (a spec is built into one) with what to sweep on it.
    jobs : int, optional
        As for :func:`compute_envelope`.
    cache_dir : Path, optional
        As for :func:`compute_envelope`.
    progress : callable, optional
        As for :func:`compute_envelope`, over all the sweeps.
    memo : bool
        As for :func:`compute_envelope`.
    warn : callable, optional
        As for :func:`compute_envelope`.
    scheduler : str, optional
        As for :func:`compute_envelope`.

    Returns
    -------
    list of Envelope
        One per sweep, in their order.
    """
    cranes = [Crane.of(crane) for crane, _ in sweeps]
    settings = [s for _, s in sweeps]
    if scheduler is not None:
        from crane_advisor.envelope.cluster import check_scheduler

        check_scheduler(scheduler, jobs)
    if jobs is not None and jobs < 1:  # 0 too: not "all cores"
        raise InputError(f"jobs: must be at least 1, got {jobs}")
    workers = jobs or os.cpu_count() or 1
    plans = [plan_cells(crane, s) for crane, s in zip(cranes, settings)]
    commands = (CommandKind.SHAPED, CommandKind.UNSHAPED)
    tasks = [Task(n, i, p, c) for n, rows in enumerate(plans) for i, p in enumerate(rows) if p.load_kg is not None
             for c in commands]
    budget = sum(task_budget(t, settings[t.sweep]) for t in tasks)
    counter = Counter(budget, len(sweeps), progress, warn)
    usable = ResultCache(cache_dir, warn=counter.warning).prepare()  # None: no cache, reported
    results: dict[tuple[int, int, CommandKind], dict[str, Any]] = {}
    if scheduler is not None:
        from crane_advisor.envelope.cluster import run_on_cluster

        run_on_cluster(scheduler, workers, tasks, cranes, settings, usable, memo, counter, results)
    else:
        args: tuple[Sweeps, str | None, str] = (
            tuple((c.spec.model_dump_json(), c.configuration_name, s.engine, c.slope)
                  for c, s in zip(cranes, settings)),
            None if usable is None else str(usable), code_version())
        if workers == 1 or len(tasks) <= 1:
            _worker_init(*args, counter, memo)
            try:
                for task in tasks:
                    key, out = _run_task(task, settings[task.sweep])
                    results[key] = out
                    counter.task_done(task, out, settings[task.sweep])
            finally:
                while _WORKER:
                    _WORKER.pop().close()
        else:
            _run_parallel(tasks, settings, workers, args, memo, counter, results)
    envelopes = []
    for n, (crane, rows) in enumerate(zip(cranes, plans)):
        done = [_row(plan, results.get((n, i, CommandKind.UNSHAPED)), results.get((n, i, CommandKind.SHAPED)))
                for i, plan in enumerate(rows)]
        counts, slews = counter.counts[n], counter.slews[n]
        envelopes.append(Envelope(crane=crane.name, spec_digest=crane.digest, slope=slope_data(crane.slope),
                                  max_speed_deg_s=crane.drive.max_speed_deg_s, settings=settings[n], rows=done,
                                  reference_slews=slews["reference"], screen_slews=slews["screen"],
                                  screen_misses=slews["misses"],
                                  simulations=counts["run"], cached=counts["cached"], repeated=counts["repeat"],
                                  ended_early=counter.ended_early[n]))
    return envelopes


def _run_parallel(tasks: list[Task], settings: list[EnvelopeSettings], jobs: int,
                  args: tuple[Sweeps, str | None, str], memo: bool,
                  counter: "Counter", results: dict) -> None:
    context = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
    # a manager's queue, not a multiprocessing.Queue: a worker killed while writing to a
    # shared pipe would leave its lock held and block every other worker for good
    manager = SyncManager(ctx=context)
    manager.start(initializer=die_with_parent, initargs=(os.getpid(),))
    messages = manager.Queue()
    listener = threading.Thread(target=counter.listen, args=(messages,), daemon=True)
    listener.start()
    pending = dict(enumerate(tasks))
    restarts = 0
    try:
        while pending:
            try:
                with ProcessPoolExecutor(max_workers=min(jobs, len(pending)), mp_context=context,
                                         initializer=_pool_init, initargs=(os.getpid(), *args, messages, memo)) as pool:
                    futures = {pool.submit(_run_task, t, settings[t.sweep]): k for k, t in pending.items()}
                    for future in as_completed(futures):
                        key, out = future.result()
                        results[key] = out
                        task = pending.pop(futures[future])
                        counter.task_done(task, out, settings[task.sweep])
            except BrokenProcessPool:
                # a worker died (killed, out of memory): finished simulations are cached,
                # so a fresh pool resumes the unfinished scans where they stopped
                restarts += 1
                if restarts > 3:
                    raise RuntimeError("worker processes keep dying; finished simulations are cached") from None
    finally:
        messages.put(None)
        listener.join(timeout=5)
        manager.shutdown()


def _row(plan: EnvelopeRow, unshaped: dict | None, shaped: dict | None) -> EnvelopeRow:
    if unshaped is None or shaped is None:
        return plan
    return plan.model_copy(update={"failure_map": unshaped["failure_map"], "unshaped": unshaped["scan"],
                                   "shaped": shaped["scan"]})
