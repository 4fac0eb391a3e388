"""A fleet in one command (issue 25, item 5): ``envelope crane_specs/*.yaml --all-configs``,
screened (the default with PyBullet), on the local pool (``--jobs 2``) and on a dask cluster
(a ``dask scheduler`` and two single-thread ``dask worker`` processes on 127.0.0.1), each with
no cache, against a bare PyBullet loop timed in the same run (the yardstick of
``bench_screening.py``). Checks that the two runs print the same JSON and write the same CSV,
byte for byte, and says the fleet's slews: reference runs, screen runs, screen misses.

    python benchmarks/bench_fleet.py [--spec crane_specs/lab-crane.yaml ...] [--boom-length L]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_dask import start_cluster, stop
from bench_screening import bare_loop_seconds

ROOT = Path(__file__).resolve().parents[1]


def envelope(specs: list[str], options: list[str], csv: Path) -> tuple[float, bytes, bytes]:
    """One ``envelope`` run of the fleet: its wall time, its JSON (stdout) and its CSV."""
    command = [sys.executable, "-m", "crane_advisor", "envelope", *specs, "--all-configs", "--no-cache",
               "--json", "--csv", str(csv), *options]
    start = time.perf_counter()
    done = subprocess.run(command, cwd=ROOT, capture_output=True, check=True)
    return time.perf_counter() - start, done.stdout, csv.read_bytes()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--spec", action="append", help="spec files (default: crane_specs/*.yaml)")
    parser.add_argument("--boom-length", action="append", default=[], help="only these booms (default: all)")
    args = parser.parse_args()
    if importlib.util.find_spec("distributed") is None:
        print("skipped: distributed is not installed (pip install 'crane-advisor[dask]')")
        return
    specs = args.spec or sorted(str(p.relative_to(ROOT)) for p in (ROOT / "crane_specs").glob("*.yaml"))
    booms = [word for length in args.boom_length for word in ("--boom-length", length)]
    yardstick = bare_loop_seconds()
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        local = envelope(specs, ["--jobs", "2", *booms], folder / "local.csv")
        started = time.perf_counter()
        address, procs = start_cluster(folder, 2)
        startup = time.perf_counter() - started
        try:
            cluster = envelope(specs, ["--scheduler", address, *booms], folder / "dask.csv")
        finally:
            stop(procs)
    fleet = json.loads(local[1])
    sweeps = fleet["cranes"]
    counts = {key: sum(sweep[key] for sweep in sweeps) for key in ("reference_slews", "screen_slews", "screen_misses")}
    print(f"fleet: {', '.join(specs)}, every configuration: {len(sweeps)} sweeps, {len(fleet['rows'])} cells")
    print(f"yardstick (2 M bare PyBullet steps): {yardstick:.2f} s")
    print(f"slews: {counts['reference_slews']:,} reference (PyBullet), {counts['screen_slews']:,} screen"
          f" (reduced-order), {counts['screen_misses']} screen misses; reference share"
          f" {counts['reference_slews'] / (counts['reference_slews'] + counts['screen_slews']):.1%}")
    print(f"dask cluster start (scheduler + 2 single-thread workers on 127.0.0.1): {startup:.1f} s")
    for label, (seconds, _, _) in (("local --jobs 2", local), ("dask, 2 workers", cluster)):
        print(f"{label:16s} {seconds:7.1f} s = {seconds / yardstick:5.1f} yardsticks")
    print(f"JSON identical: {local[1] == cluster[1]}; CSV identical: {local[2] == cluster[2]}"
          f" ({len(local[1]):,} and {len(local[2]):,} bytes)")


if __name__ == "__main__":
    main()
