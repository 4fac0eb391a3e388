"""The envelope on a dask.distributed cluster vs the local process pool: the lab crane's
whole envelope (every boom length and chart radius, unshaped and shaped, default
settings, no cache), with ``--jobs 2`` and with a ``dask scheduler`` and two
single-thread ``dask worker`` processes on 127.0.0.1. The cluster is started first
(its start-up is timed apart); the workers are fresh for the first dask sweep (they
import the package and open their simulators in it) and warm for the second. Checks
the results are identical.

    python benchmarks/bench_dask.py [--engine pybullet] [--boom-length 0.9144]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from crane_advisor import load_spec
from crane_advisor.envelope import EnvelopeSettings, compute_envelope

ROOT = Path(__file__).resolve().parents[1]


def start_cluster(folder: Path, workers: int) -> tuple[str, list[subprocess.Popen]]:
    """A scheduler and ``workers`` single-thread workers on 127.0.0.1: its address and processes."""
    from distributed import Client

    info = folder / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    procs: list[subprocess.Popen] = []

    def start(*args: str) -> None:
        procs.append(subprocess.Popen([sys.executable, "-m", "dask", *args], cwd=folder, env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True))

    start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(info))
    end = time.monotonic() + 60
    while not info.exists() and time.monotonic() < end:
        time.sleep(0.1)
    time.sleep(0.2)
    address = json.loads(info.read_text())["address"]
    start("worker", address, "--nworkers", str(workers), "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1")
    with Client(address, timeout=30, set_as_default=False) as client:
        client.wait_for_workers(workers, timeout=60)
    return address, procs


def stop(procs: list[subprocess.Popen]) -> None:
    for proc in reversed(procs):
        try:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=10)
        except ProcessLookupError:
            pass
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--engine", default="pybullet")
    parser.add_argument("--boom-length", type=float, action="append", help="default: every boom length")
    args = parser.parse_args()
    if importlib.util.find_spec("distributed") is None:
        print("skipped: distributed is not installed (pip install 'crane-advisor[dask]')")
        return
    spec = load_spec(ROOT / "crane_specs" / "lab-crane.yaml")
    lengths = tuple(args.boom_length) if args.boom_length else None
    settings = EnvelopeSettings(engine=args.engine, boom_lengths_m=lengths)
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        address, procs = start_cluster(Path(folder), 2)
        startup = time.perf_counter() - started
        try:
            runs = {}
            for name, options in (("local --jobs 2", {"jobs": 2}), ("dask, fresh workers", {"scheduler": address}),
                                  ("dask, warm workers", {"scheduler": address})):
                start = time.perf_counter()
                env = compute_envelope(spec, settings, cache_dir=None, **options)  # type: ignore[arg-type]
                runs[name] = (time.perf_counter() - start, env)
        finally:
            stop(procs)
    local_time, local = runs["local --jobs 2"]
    sims = local.simulations + local.cached + local.repeated
    which = "every boom length" if lengths is None else f"boom {', '.join(f'{x:g}' for x in lengths)} m"
    print(f"engine {args.engine}, {os.cpu_count()} cores, lab crane, {which}: {len(local.rows)} cells,"
          f" {sims} simulations per sweep")
    print(f"dask cluster start (scheduler + 2 single-thread workers on 127.0.0.1): {startup:5.1f} s")
    for name, (seconds, env) in runs.items():
        same = json.dumps(env.to_dict()) == json.dumps(local.to_dict()) and env.to_csv() == local.to_csv()
        print(f"{name:22s} {seconds:6.1f} s  ({sims / seconds:5.1f} simulations/s)  {seconds / local_time:.2f}x the"
              f" local pool; results identical: {same}")


if __name__ == "__main__":
    main()
