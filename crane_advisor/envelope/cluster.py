"""Running a sweep's scans on a dask.distributed cluster (the optional extra
``crane-advisor[dask]``): a scheduler at an address, or a local cluster.

The work unit is the local pool's: one task is one chart cell's scan (unshaped with its
failure map, or shaped), sequential by nature, run by one worker with its own simulator.
This process, the client, keeps what the local pool keeps:

* **The cache.** Workers neither read nor write it. Before a scan is sent, the client
  replays it against the cache: a scan whose every slew is cached ends here, without
  the cluster (which is then not even contacted); otherwise the task carries the
  records of the cached part (the scan's first slews, up to the first one the cache
  lacks). Each slew a worker finishes is sent to the client at once (a scheduler event,
  :meth:`distributed.Worker.log_event`) and written to the cache as it arrives; the
  task's result carries them all again, so none is lost if an event is late.
* **Determinism.** A worker rebuilds the crane from its spec and runs the same scan code
  (:func:`~crane_advisor.envelope.runner.compute_envelope`'s), on records equal float for
  float to the local pool's; the client assembles the rows in plan order. Results do not
  depend on the cluster's size, nor on which worker ran what. A worker must run the same
  code (:func:`~crane_advisor.envelope.cache.code_version`): one that does not fails its
  task with an error saying so.
* **Progress.** The fixed total of the local pool; a slew counts once, when its record
  first reaches the client.

A worker lost mid-scan loses none of the slews the client received. Dask retries the
lost task on another worker (at most ``distributed.scheduler.allowed-failures`` times,
3 by default); the retry starts from the records the task was sent with and recomputes
the rest, and the client ignores the slews it already has. Ctrl-C (KeyboardInterrupt)
keeps every slew received, cancels the tasks and closes the client (and a local
cluster).
"""

from __future__ import annotations

import logging
import queue
import signal
import threading
import uuid
from collections.abc import Callable, Iterator
from concurrent.futures import CancelledError
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from crane_advisor.core.errors import ClusterError, InputError
from crane_advisor.crane_spec.document import CraneSpec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.engines import Engine, Simulator, open_simulator, run_refined
from crane_advisor.envelope.cache import ResultCache, SimRecord, case_key, code_version
from crane_advisor.envelope.settings import EnvelopeSettings
from crane_advisor.envelope.work import Counter, Task, lookup, run_scan
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.slope import LEVEL, Slope

if TYPE_CHECKING:
    from distributed import Client, Future

__all__ = ["LOCAL", "check_scheduler", "run_on_cluster"]

#: The ``scheduler`` that starts a local cluster: ``jobs`` worker processes of one thread.
LOCAL = "local"
#: Seconds to wait for a scheduler to answer.
CONNECT_TIMEOUT_S = 10.0
_EXTRA = "pip install 'crane-advisor[dask]'"


def check_scheduler(scheduler: str, jobs: int | None, prefix: str = "") -> None:
    """Refuse a ``scheduler`` that cannot be used, before any work.

    Parameters
    ----------
    scheduler : str
        ``"local"`` or a scheduler's address.
    jobs : int, optional
        Worker processes: only for a local cluster (a scheduler has its own workers).
    prefix : str
        Put before the option names in messages (``"--"`` on the command line).

    Raises
    ------
    InputError
        Without the optional extra (the message names it), for an empty address, or
        for ``jobs`` with an address.
    """
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise InputError(f"{prefix}scheduler: needs dask.distributed, the optional extra dask: {_EXTRA}") from None
    if not scheduler.strip():
        raise InputError(f"{prefix}scheduler: give a scheduler's address (tcp://host:8786) or {LOCAL!r}")
    if scheduler != LOCAL and jobs is not None:
        raise InputError(f"{prefix}jobs: sets the workers of {prefix}scheduler {LOCAL} only; the scheduler at"
                         f" {scheduler} runs on its own workers")


@dataclass(frozen=True)
class _Job:
    """One scan sent to a worker: what to run, on which crane, and what is known."""

    ident: int
    task: Task
    settings: EnvelopeSettings
    spec_json: str
    config: str | None
    version: str
    known: dict[str, SimRecord]  # the cached records of the scan's first ``skip`` slews
    skip: int
    memo: bool
    topic: str
    slope: Slope = LEVEL


class _NotCachedError(Exception):
    """A slew the cache does not have: the scan goes to the cluster."""


def run_on_cluster(scheduler: str, jobs: int, tasks: list[Task], cranes: list[Crane],
                   settings: list[EnvelopeSettings], cache_dir: Path | None, memo: bool, counter: Counter,
                   results: dict) -> None:
    """Run ``tasks`` (scans of ``cranes`` with their ``settings``) on the cluster, the
    cache at ``cache_dir`` (None: none) read and written here; each scan's outcome goes
    into ``results`` and ``counter`` as in the local pool.

    Parameters
    ----------
    scheduler : str
        ``"local"`` (a local cluster of ``jobs`` single-thread worker processes) or the
        address of a dask.distributed scheduler.
    jobs : int
        Workers of a local cluster.
    tasks : list of Task
        The scans.
    cranes : list of Crane
        The cranes the tasks' ``sweep`` numbers refer to.
    settings : list of EnvelopeSettings
        Each crane's settings.
    cache_dir : Path, optional
        The prepared cache folder (None: no cache).
    memo : bool
        Reuse a slew repeated within a scan.
    counter : Counter
        Told of every slew and every finished scan.
    results : dict
        Filled with each task's outcome, by its key.

    Raises
    ------
    InputError
        For a scheduler that cannot be reached, workers that cannot import this
        package, or that run other code.
    ClusterError
        (a RuntimeError) When workers keep dying on a scan (dask gave it up), the cluster
        lost the tasks or the connection to the scheduler was lost; the finished slews are
        cached.
    """
    version = code_version()
    topic = f"crane-advisor-{uuid.uuid4().hex}"
    cache = ResultCache(cache_dir, warn=counter.warning)
    try:
        sent: list[_Job] = []
        for task in tasks:
            job = _replay(task, cranes[task.sweep], settings[task.sweep], version, cache, memo, counter, topic,
                          len(sent))
            if isinstance(job, _Job):
                sent.append(job)
            else:
                results[task.key] = job
                counter.task_done(task, job, settings[task.sweep])
        if sent:
            from distributed.comm.core import CommClosedError

            try:
                with _quiet_dask_logs(), _connect(scheduler, jobs) as client:
                    _Sweep(client, sent, cache, counter, results).run()
            except (CommClosedError, TimeoutError) as error:  # the connection lost mid-run
                raise ClusterError(f"lost the connection to the dask scheduler at {scheduler}"
                                   f" ({type(error).__name__}: {_one_line(error)}); finished simulations are"
                                   " cached: run the same command again to resume") from None
    finally:
        cache.close()


def _replay(task: Task, crane: Crane, settings: EnvelopeSettings, version: str, cache: ResultCache, memo: bool,
            counter: Counter, topic: str, ident: int) -> _Job | dict[str, Any]:
    """The task's outcome if the cache holds all of its slews, else the job to send
    (with the records of the scan's slews up to the first the cache lacks)."""
    known: dict[str, SimRecord] = {}
    seen: dict[str, SimRecord] | None = {} if memo else None
    counted = [0]

    def miss() -> SimRecord:
        raise _NotCachedError

    def simulate(case: SlewCase, engine: Engine = settings.engine) -> SimRecord:
        key = case_key(crane.digest, engine.value, version, case.key())
        record, source = lookup(key, seen, cache.get, miss)
        known[key] = record
        counted[0] += 1
        counter.put((source, task.sweep))
        return record

    try:
        return run_scan(task, settings, crane.drive.max_speed_deg_s, simulate, _screen(simulate, settings))
    except _NotCachedError:
        return _Job(ident=ident, task=task, settings=settings, spec_json=crane.spec.model_dump_json(),
                    config=crane.configuration_name, version=version, known=known, skip=counted[0], memo=memo,
                    topic=topic, slope=crane.slope)


@contextmanager
def _quiet_dask_logs() -> Iterator[None]:
    """dask.distributed's own log records below CRITICAL kept off stderr while the client
    runs (its reconnection attempts log tracebacks): what goes wrong is said in one message."""
    names = ["distributed", *(n for n in logging.root.manager.loggerDict if n.startswith("distributed."))]
    logs = [logging.getLogger(n) for n in names]  # each: distributed's config sets their own levels
    levels = [log.level for log in logs]
    for log in logs:
        log.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for log, level in zip(logs, levels):
            log.setLevel(level)


@contextmanager
def _connect(scheduler: str, jobs: int) -> Iterator["Client"]:
    """A client of the scheduler at ``scheduler`` (or of a new local cluster of ``jobs``
    single-thread worker processes), closed on exit with its cluster."""
    from distributed import Client, LocalCluster

    with ExitStack() as stack:
        try:
            if scheduler == LOCAL:
                cluster = stack.enter_context(LocalCluster(
                    n_workers=jobs, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                    silence_logs=logging.ERROR, preload=[__name__]))
                client = stack.enter_context(Client(cluster, set_as_default=False))
            else:
                client = stack.enter_context(Client(scheduler, timeout=CONNECT_TIMEOUT_S, set_as_default=False))
        except (OSError, ValueError, TypeError) as error:  # unreachable, or not an address
            raise InputError(f"the dask scheduler at {scheduler} cannot be reached ({error})") from None
        yield client


def dask_setup(worker: Any) -> None:
    """The preload of a local cluster's worker processes (``worker`` unused): ignore
    SIGINT. A terminal's Ctrl-C goes to the whole process group; the client alone handles
    it (it keeps what arrived and closes the cluster), so the workers print no traceback.

    Parameters
    ----------
    worker : object
        The dask worker (unused).
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


class _Sweep:
    """The client's side of the jobs: sends them, receives each slew and each result
    (in this thread: the cache's connection is this thread's), and counts them."""

    def __init__(self, client: "Client", jobs: list[_Job], cache: ResultCache, counter: Counter,
                 results: dict) -> None:
        self.client, self.jobs, self.cache, self.counter, self.results = client, jobs, cache, counter, results
        self.received = [job.skip for job in jobs]  # slews of each scan the client has, in scan order
        self.inbox: queue.Queue[tuple[str, Any]] = queue.Queue()

    def run(self) -> None:
        """Send every job and wait for them all."""
        topic = self.jobs[0].topic
        self.client.subscribe_topic(topic, lambda event: self.inbox.put(("slew", event[1])))
        futures: list[Future] = []
        try:
            for job in self.jobs:
                future = self.client.submit(_run_job, job, key=f"{topic}-{job.ident}", pure=False)
                future.add_done_callback(lambda done, job=job: self.inbox.put(("scan", (job, done))))
                futures.append(future)
            remaining = len(self.jobs)
            while remaining:
                remaining -= self._take(*self.inbox.get())
        finally:
            self._drain()  # keep every slew that arrived (Ctrl-C, an error)
            self.client.unsubscribe_topic(topic)
            self.client.cancel(futures)

    def _take(self, kind: str, item: Any) -> int:
        """Handle one message; 1 if it ended a scan."""
        if kind == "slew":
            self._slew(item)
            return 0
        job, future = item
        out, slews = _outcome(future)
        for slew in slews:
            self._slew(slew)
        self.results[job.task.key] = out
        self.counter.task_done(job.task, out, job.settings)
        return 1

    def _slew(self, slew: list, count: bool = True) -> None:
        """A slew a worker finished: written to the cache and (if ``count``) counted, unless
        the client has it (a retried scan sends its first slews again; the result repeats them)."""
        ident, seq, source, key, text = slew
        if seq != self.received[ident]:
            return
        self.received[ident] += 1
        if text is not None:
            self.cache.put(key, SimRecord.model_validate_json(text))
        if count:
            self.counter.put((source, self.jobs[ident].task.sweep))

    def _drain(self) -> None:
        """Write what arrived and was not handled yet to the cache (without counting it: the
        sweep is over)."""
        while True:
            try:
                kind, item = self.inbox.get_nowait()
            except queue.Empty:
                return
            if kind == "slew":
                self._slew(item, count=False)
            elif item[1].status == "finished":
                for slew in item[1].result()[1]:
                    self._slew(slew, count=False)


def _one_line(error: BaseException) -> str:
    """An exception's message on one line (dask's span several)."""
    return " ".join(str(error).split())


def _outcome(future: "Future") -> tuple[dict[str, Any], list[list]]:
    """A finished scan's result, or its failure as an error that says what to do."""
    from distributed import KilledWorker

    try:
        return future.result()
    except KilledWorker as error:
        raise ClusterError(f"workers kept dying while running a scan ({_one_line(error)}); finished simulations"
                           " are cached: run the same command again to resume") from None
    except CancelledError as error:  # the scheduler went away, or forgot the task
        raise ClusterError(f"the cluster lost a scan ({_one_line(error)}); finished simulations are cached: run"
                           " the same command again to resume") from None
    except ImportError as error:
        raise InputError(f"the dask workers cannot import crane_advisor ({error}): install crane-advisor,"
                         " the same version as here, on every worker") from None


# --- on a worker ------------------------------------------------------------------------

_THREAD = threading.local()  # each worker thread's simulators, by engine


@lru_cache(maxsize=16)
def _crane(spec_json: str, config: str | None, slope: Slope) -> Crane:
    crane = Crane.from_spec(CraneSpec.model_validate_json(spec_json), config)
    return crane if slope.level else crane.with_slope(slope)


def _simulator(engine: Engine) -> Simulator:
    """This thread's simulator of ``engine``, opened once and kept for the next scans."""
    simulators: dict[Engine, Simulator] = _THREAD.__dict__.setdefault("simulators", {})
    if engine not in simulators:
        simulators[engine] = open_simulator(engine)
    return simulators[engine]


def _run_job(job: _Job) -> tuple[dict[str, Any], list[list]]:
    """A worker's task: run the scan; send each slew after the first ``job.skip`` to the
    client as it finishes, and return them all with the scan's outcome."""
    from distributed import get_worker

    worker = get_worker()
    mine = code_version()
    if mine != job.version:
        raise InputError(f"the dask worker {worker.address} runs crane-advisor code {mine}, this machine"
                         f" {job.version}: install the same crane-advisor and numpy, scipy, numba and pybullet"
                         " versions on every worker")
    crane = _crane(job.spec_json, job.config, job.slope)
    known = dict(job.known)  # the worker's view of the client's cache: what it was sent and what it ran
    memo: dict[str, SimRecord] | None = {} if job.memo else None
    slews: list[list] = []  # [ident, seq, source, key, record JSON (None unless run here)]
    done = [0]  # slews of the scan so far, the client's included

    def simulate(case: SlewCase, engine: Engine = job.settings.engine) -> SimRecord:
        key = case_key(crane.digest, engine.value, job.version, case.key())

        def run() -> SimRecord:
            known[key] = SimRecord.model_validate(run_refined(_simulator(engine), crane, case).to_dict())
            return known[key]

        record, source = lookup(key, memo, known.get, run)
        seq, done[0] = done[0], done[0] + 1
        if seq >= job.skip:
            slew = [job.ident, seq, source, key, record.model_dump_json() if source == "run" else None]
            worker.log_event(job.topic, slew)
            slews.append(slew)
        return record

    out = run_scan(job.task, job.settings, crane.drive.max_speed_deg_s, simulate, _screen(simulate, job.settings))
    return out, slews


def _screen(simulate: Callable[[SlewCase, Engine], SimRecord],
            settings: EnvelopeSettings) -> Callable[[SlewCase], SimRecord] | None:
    """The screen's records of a scan by ``simulate`` (None: ``settings`` screen nothing)."""
    engine = settings.screen_engine
    return None if engine is None else (lambda case: simulate(case, engine))
