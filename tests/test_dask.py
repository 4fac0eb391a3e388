"""The envelope on a dask.distributed cluster (``--scheduler``), and fleets of cranes in
one table.

The cluster tests need the optional extra (``pip install crane-advisor[dask]``; ``make
test`` installs it) and are skipped, saying so, without it. They start local clusters
and a real ``dask scheduler`` and ``dask worker`` as subprocesses on 127.0.0.1 only;
every wait is bounded and every process is ended at the end.
"""

from __future__ import annotations

import csv
import importlib.util
import io
import json
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
import yaml

from crane_advisor import parse_spec
from crane_advisor.envelope import EnvelopeSettings, compute_envelope

from .conftest import LAB, ROOT, spec_data

needs_dask = pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                                reason="distributed is not installed: pip install 'crane-advisor[dask]'")

FAST = EnvelopeSettings(engine="pendulum", boom_lengths_m=(0.9144,), scan_step=0.1, resolution=0.02, scan_limit=1.5)
FAST_ARGS = ["--engine", "pendulum", "--boom-length", "0.9144", "--scan-step", "0.1", "--resolution", "0.02",
             "--scan-limit", "1.5"]
#: one PyBullet case: two cells, a coarse scan
BULLET = EnvelopeSettings(engine="pybullet", boom_lengths_m=(0.9144,), scan_step=0.25, resolution=0.1,
                          scan_limit=1.5, speed_fractions=(1.0,))


def small_spec(radii=(0.4, 0.6, 0.7)):
    data = spec_data(LAB)
    data["chart"]["radii"] = list(radii)
    return parse_spec(data)


def same(a, b) -> bool:
    """Byte-identical envelope JSON and CSV."""
    return json.dumps(a.to_dict()) == json.dumps(b.to_dict()) and a.to_csv() == b.to_csv()


def cache_rows(folder: Path) -> int:
    with sqlite3.connect(folder / "simulations.sqlite") as db:
        return db.execute("SELECT COUNT(*) FROM sims").fetchone()[0]


@pytest.fixture(scope="module")
def reference():
    return compute_envelope(small_spec(), FAST, jobs=1, cache_dir=None)


# --- without the extra --------------------------------------------------------------------


@pytest.mark.parametrize("command", ["envelope", "report"])
def test_without_the_extra_scheduler_is_one_error_naming_it(cli, monkeypatch, tmp_path, command):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails as if not installed
    extra = ["-o", tmp_path / "a.pdf"] if command == "report" else []
    code, out, err = cli(command, LAB, "--engine", "pendulum", "--no-cache", "--scheduler", "local", *extra)
    assert code == 2, err
    assert err.startswith("error: --scheduler:") and "pip install 'crane-advisor[dask]'" in err
    assert err.count("\n") == 1 and "Traceback" not in err and out == ""


@needs_dask
def test_jobs_with_a_scheduler_address_is_refused_before_any_work(cli, tmp_path, monkeypatch):
    import distributed

    import crane_advisor.envelope

    started: list[str] = []  # no client, cluster or sweep may start: refused before any of them

    def never(name):
        def call(*args, **kwargs):
            started.append(name)
            raise AssertionError(f"{name} started before --jobs was refused")
        return call

    for module, name in [(distributed, "Client"), (distributed, "LocalCluster"),
                         (crane_advisor.envelope, "compute_envelope"), (crane_advisor.envelope, "compute_envelopes")]:
        monkeypatch.setattr(module, name, never(name))
    code, _, err = cli("report", LAB, "-o", tmp_path / "a.pdf", "--scheduler", "tcp://127.0.0.1:1", "--jobs", "2")
    assert code == 2 and err.startswith("error: --jobs:") and "--scheduler local" in err
    assert started == []


# --- a local cluster ----------------------------------------------------------------------


@needs_dask
@pytest.mark.parametrize("workers", [1, 2])
def test_a_local_cluster_gives_the_local_pools_results(reference, tmp_path, workers):
    calls = []
    env = compute_envelope(small_spec(), FAST, jobs=workers, cache_dir=tmp_path, scheduler="local",
                           progress=lambda d, t: calls.append((d, t)))
    assert same(env, reference)
    assert (env.simulations, env.repeated, env.cached) == (reference.simulations, reference.repeated, 0)
    totals = {t for _, t in calls}
    dones = [d for d, _ in calls]
    assert len(totals) == 1 and dones == sorted(dones) and dones[-1] == totals.pop()
    # the client wrote every simulation to its cache: a rerun reads them all, and does not
    # even contact the cluster (nothing listens at this address)
    assert cache_rows(tmp_path) == reference.simulations
    again = compute_envelope(small_spec(), FAST, cache_dir=tmp_path, scheduler="tcp://127.0.0.1:1")
    assert same(again, reference) and again.simulations == 0 and again.cached == reference.simulations


@needs_dask
def test_ctrl_c_keeps_what_arrived_and_a_rerun_sends_only_the_rest(reference, tmp_path):
    stop = []

    def interrupt(done, total):
        if done >= 40 and not stop:
            stop.append(done)
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        compute_envelope(small_spec(), FAST, jobs=2, cache_dir=tmp_path, scheduler="local", progress=interrupt)
    kept = cache_rows(tmp_path)
    assert kept >= 20
    resumed = compute_envelope(small_spec(), FAST, jobs=2, cache_dir=tmp_path, scheduler="local")
    assert same(resumed, reference)
    # each scan's cached slews were replayed here, not simulated again
    assert resumed.cached >= kept and resumed.cached + resumed.simulations == reference.simulations


def _worker_processes() -> list:
    import psutil

    return [p for p in psutil.Process().children(recursive=True) if "spawn_main" in " ".join(p.cmdline())]


@needs_dask
def test_a_worker_killed_mid_sweep_loses_no_finished_simulation(reference, tmp_path):
    killed = []

    def kill_one(done, total):
        if done >= 15 and not killed:
            workers = _worker_processes()
            if workers:
                workers[0].send_signal(signal.SIGKILL)
                killed.append((workers[0].pid, cache_rows(tmp_path)))

    env = compute_envelope(small_spec(), FAST, jobs=2, cache_dir=tmp_path, scheduler="local", progress=kill_one)
    assert killed, "no worker process found to kill"
    assert same(env, reference)  # dask ran the lost scan again elsewhere
    assert killed[0][1] > 0  # what had arrived was in the cache when the worker died
    assert cache_rows(tmp_path) == reference.simulations  # and nothing finished was lost
    again = compute_envelope(small_spec(), FAST, jobs=1, cache_dir=tmp_path)
    assert same(again, reference) and again.simulations == 0


# --- a real scheduler and workers on the loopback ------------------------------------------


def _stop(proc: subprocess.Popen) -> None:
    """End ``proc`` and its children (its own session): SIGTERM, then SIGKILL after 10 s."""
    for sig, wait in ((signal.SIGTERM, 10), (signal.SIGKILL, 5)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def _address(info: Path) -> str | None:
    """The address in the scheduler file ``info``; None until it is written whole."""
    try:
        return str(json.loads(info.read_text())["address"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


@contextmanager
def _cluster(folder: Path) -> Iterator[tuple[str, list[subprocess.Popen]]]:
    """A ``dask scheduler`` with two single-thread ``dask worker`` processes, all on
    127.0.0.1: its address and the processes (the scheduler first), ended on exit."""
    from distributed import Client

    info = folder / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    procs: list[subprocess.Popen] = []

    def start(*args: str, name: str) -> None:
        with open(folder / f"{name}.log", "wb") as log:
            procs.append(subprocess.Popen([sys.executable, "-m", "dask", *args], cwd=folder, env=env, stdout=log,
                                          stderr=subprocess.STDOUT, start_new_session=True))

    try:
        start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(info),
              "--idle-timeout", "300", name="scheduler")
        end = time.monotonic() + 60  # a hang guard: the file, written whole, with the address
        while (address := _address(info)) is None and time.monotonic() < end and procs[0].poll() is None:
            time.sleep(0.1)
        assert address is not None, (folder / "scheduler.log").read_text()[-2000:]
        assert address.startswith("tcp://127.0.0.1:")
        start("worker", address, "--nworkers", "2", "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1",
              "--death-timeout", "60", name="workers")
        with Client(address, timeout=30, set_as_default=False) as client:
            client.wait_for_workers(2, timeout=60)
        yield address, procs
    finally:
        for proc in reversed(procs):
            _stop(proc)


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """The address of a ``dask scheduler`` with two single-thread ``dask worker`` processes,
    all on 127.0.0.1."""
    with _cluster(tmp_path_factory.mktemp("dask")) as (address, _):
        yield address


@needs_dask
def test_a_real_scheduler_gives_the_same_files_as_the_local_pool(cli, scheduler, tmp_path):
    outputs = {}
    for name, extra in (("local", ["--jobs", "1"]), ("dask", ["--scheduler", scheduler])):
        csv_file = tmp_path / f"{name}.csv"
        code, out, err = cli("envelope", LAB, *FAST_ARGS, "--no-cache", "--json", "--csv", csv_file, *extra)
        assert code == 0, err
        outputs[name] = (out, csv_file.read_bytes())
    assert outputs["dask"] == outputs["local"]
    assert f"simulations run on {scheduler}" in " ".join(err.split())


@needs_dask
def test_a_real_scheduler_runs_pybullet_the_same(scheduler, tmp_path):
    spec = small_spec((0.6, 0.7))
    local = compute_envelope(spec, BULLET, jobs=1, cache_dir=None)
    remote = compute_envelope(spec, BULLET, cache_dir=tmp_path, scheduler=scheduler)
    assert same(remote, local) and remote.simulations == local.simulations
    assert cache_rows(tmp_path) == local.simulations


#: A PyBullet sweep long enough to lose its scheduler in: the lab crane's 0.9144 m boom, coarse.
BULLET_ARGS = ["--engine", "pybullet", "--boom-length", "0.9144", "--scan-step", "0.25", "--resolution", "0.1",
               "--scan-limit", "1.5", "--speed-fractions", "1"]

#: The CLI in a new Python whose client ends the scheduler (its process group, $SCHEDULER_PGID)
#: once the third slew is in the cache, and waits until the scheduler's port refuses.
LOSE_THE_SCHEDULER = """
import os, signal, socket, sys, time
from crane_advisor.cli import main
from crane_advisor.envelope import cluster

put, received = cluster.ResultCache.put, []

def put_then_lose_the_scheduler(self, key, record):
    put(self, key, record)
    received.append(key)
    if len(received) == 3:
        os.killpg(int(os.environ["SCHEDULER_PGID"]), signal.SIGTERM)
        host, port = os.environ["SCHEDULER_ADDRESS"].removeprefix("tcp://").rsplit(":", 1)
        end = time.monotonic() + 30
        while time.monotonic() < end:
            try:
                socket.create_connection((host, int(port)), timeout=1).close()
            except OSError:
                break
            time.sleep(0.1)

cluster.ResultCache.put = put_then_lose_the_scheduler
sys.exit(main(sys.argv[1:]))
"""


def _envelope(spec: Path, address: str, *args: object, script: str | None = None,
              env: dict | None = None) -> subprocess.CompletedProcess:
    """``crane-advisor envelope`` of ``spec`` on ``address`` in a new Python (its whole stderr seen)."""
    command = ["-c", script] if script else ["-m", "crane_advisor"]
    return subprocess.run([sys.executable, *command, "envelope", str(spec), *BULLET_ARGS, "--scheduler", address,
                           *map(str, args)], capture_output=True, text=True, timeout=600, cwd=ROOT,
                          env=dict(os.environ, PYTHONPATH=str(ROOT), **(env or {})))


@needs_dask
def test_a_lost_scheduler_is_one_message_exit_4_and_the_rerun_resumes(cli, write_spec, tmp_path):
    """The lab crane at three radii, the scheduler ended after the third slew reached the
    client's cache: one message on stderr (no traceback, none of dask's log), exit code 4,
    under --json the error as JSON; the slews received are kept, and the same command on a new
    scheduler resumes from them, giving the local pool's result."""
    data = spec_data(LAB)
    data["chart"]["radii"] = [0.5, 0.6, 0.7]
    spec = write_spec(data, "lab.yaml")
    cache = tmp_path / "cache"
    code, reference, err = cli("envelope", spec, *BULLET_ARGS, "--no-cache", "--jobs", "1", "--json")
    assert code == 0, err
    total = int(re.search(r"(\d+) simulations run", err)[1])
    (tmp_path / "first").mkdir()
    (tmp_path / "second").mkdir()
    with _cluster(tmp_path / "first") as (address, procs):
        lost = _envelope(spec, address, "--cache-dir", cache, "--json", script=LOSE_THE_SCHEDULER,
                         env={"SCHEDULER_PGID": str(procs[0].pid), "SCHEDULER_ADDRESS": address})
    assert lost.returncode == 4, lost.stderr[-3000:]
    err = lost.stderr
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err, err[-3000:]
    assert "finished simulations are cached: run the same command again to resume" in err
    assert json.loads(lost.stdout) == {"error": {"code": 4, "field": None, "message": err[len("error: "):-1]}}
    kept = cache_rows(cache)
    assert kept >= 3
    with _cluster(tmp_path / "second") as (address, _):
        again = _envelope(spec, address, "--cache-dir", cache, "--json")
    assert again.returncode == 0, again.stderr[-3000:]
    assert again.stdout == reference
    run, cached = (int(n) for n in re.search(r"(\d+) simulations run on .*?, (\d+) from the cache",
                                            " ".join(again.stderr.split())).groups())
    assert cached >= kept and run + cached == total


# --- fleets: several specs and configurations in one table ---------------------------------


@pytest.fixture
def fleet_specs(write_spec):
    """The lab crane (three radii), and a renamed copy with two configurations."""
    data = spec_data(LAB)
    data["chart"]["radii"] = [0.5, 0.7]
    one = write_spec(data, "lab.yaml")
    data["name"] = "Lab crane, rigged"
    data["configurations"] = [{"name": "full"}, {"name": "front", "working_range": [-90, 90]}]
    two = write_spec(data, "rigged.yaml")
    return one, two


def test_a_fleet_is_one_table_with_crane_and_configuration_columns(cli, fleet_specs, tmp_path):
    one, two = fleet_specs
    csv_file = tmp_path / "fleet.csv"
    code, out, err = cli("envelope", one, two, "--all-configs", *FAST_ARGS, "--no-cache", "--json", "--csv", csv_file)
    assert code == 0, err
    fleet = json.loads(out)
    keys = [(c["crane"], c["configuration"]) for c in fleet["cranes"]]
    assert keys == [("Lab crane (1:13 scale model)", None), ("Lab crane, rigged", "full"),
                    ("Lab crane, rigged", "front")]
    assert [c["spec"] for c in fleet["cranes"]] == [str(one), str(two), str(two)]
    rows = list(csv.DictReader(io.StringIO(csv_file.read_text())))
    assert len(rows) == len(fleet["rows"]) and list(rows[0])[:3] == ["crane", "configuration", "boom_length_m"]
    for spec, config, (name, configuration) in zip((one, two, two), (None, "full", "front"), keys):
        code, single, _ = cli("envelope", spec, *FAST_ARGS, "--no-cache", "--json",
                              *(["--config", config] if config else []))
        alone = json.loads(single)
        mine = [{k: v for k, v in r.items() if k not in ("crane", "configuration")} for r in fleet["rows"]
                if (r["crane"], r["configuration"]) == (name, configuration)]
        assert mine == alone["rows"]  # each crane's rows as a sweep of it alone
        assert next(c for c in fleet["cranes"] if c["configuration"] == configuration
                    and c["crane"] == name)["spec_digest"] == alone["spec_digest"]
    assert {r["configuration"] for r in rows} == {"", "full", "front"}
    code, table, _ = cli("envelope", one, two, "--all-configs", *FAST_ARGS, "--no-cache")
    assert code == 0 and "3 cranes and configurations" in table and "configuration" in table
    assert "Failure map of Lab crane, rigged, front" in table


@pytest.mark.parametrize("args, words", [
    (["--all-configs", "--config", "full"], ["--all-configs:", "--config"]),
    (["--plots", "PLOTS"], ["--plots:", "one spec"]),
    (["--boom-length", "0.762"], ["rigged.yaml: boom length 0.762 m is not in the spec"]),
    (["--config", "front"], ["lab.yaml: --config:"]),
])
def test_fleet_errors_name_the_option_or_the_spec(cli, fleet_specs, tmp_path, args, words):
    one, two = fleet_specs
    data = yaml.safe_load(two.read_text())
    data["boom"].update(lengths=[0.6096, 0.9144], center_of_mass_fraction=[0.42, 0.5])  # no 0.762 m boom
    two.write_text(yaml.safe_dump(data))
    args = [tmp_path / "plots" if a == "PLOTS" else a for a in args]
    code, out, err = cli("envelope", one, two, "--engine", "pendulum", "--no-cache", *args)
    assert code == 2, err
    assert "Traceback" not in err and err.count("\n") == 1, err
    for word in words:
        assert word in err, err


@needs_dask
def test_a_fleet_on_a_real_scheduler_equals_the_local_pool(cli, scheduler, fleet_specs):
    one, two = fleet_specs
    runs = [cli("envelope", one, two, "--all-configs", *FAST_ARGS, "--no-cache", "--json", *extra)
            for extra in (["--jobs", "1"], ["--scheduler", scheduler])]
    assert runs[0][0] == runs[1][0] == 0, runs[1][2]
    assert runs[0][1] == runs[1][1]


@needs_dask
def test_a_screened_fleet_is_the_same_on_the_local_pool_and_a_local_cluster_with_one_progress():
    """Three cranes and configurations (the lab crane at two radii, a rigged copy's two
    configurations at one), PyBullet verifying the reduced-order engine's screen: the local pool
    (2 processes) and a local cluster (2 workers) give byte-identical envelopes with the same
    split of slews, and the fleet's progress is one fixed total, reached at the end."""
    data = spec_data(LAB)
    data["chart"]["radii"] = [0.6, 0.7]
    lab = parse_spec(data)
    data["chart"]["radii"] = [0.7]
    data["name"] = "Lab crane, rigged"
    data["configurations"] = [{"name": "full"}, {"name": "front", "working_range": [-90, 90]}]
    rigged = parse_spec(data)
    from crane_advisor.envelope import compute_envelopes
    from crane_advisor.statics.crane import Crane

    sweeps = [(Crane.from_spec(lab), BULLET), *((Crane.from_spec(rigged, c), BULLET) for c in ("full", "front"))]
    runs = {}
    for name, kw in (("pool", {}), ("dask", {"scheduler": "local"})):
        seen: list[tuple[int, int]] = []
        runs[name] = compute_envelopes(sweeps, jobs=2, cache_dir=None,
                                       progress=lambda d, t, seen=seen: seen.append((d, t)), **kw)
        assert len({t for _, t in seen}) == 1 and seen[-1][0] == seen[-1][1], name
        assert all(a <= b for (a, _), (b, _) in zip(seen, seen[1:])), name
    for pool, dask in zip(runs["pool"], runs["dask"], strict=True):
        assert same(pool, dask)
        assert pool.screen_slews > 0 and (pool.reference_slews, pool.screen_slews, pool.screen_misses) == (
            dask.reference_slews, dask.screen_slews, dask.screen_misses)
