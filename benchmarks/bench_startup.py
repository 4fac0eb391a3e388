"""Start-up time of the command-line tool: whole processes, as a user runs them.

    python benchmarks/bench_startup.py [--repeats 7]

Prints the median and the fastest wall time of each command (after one warm-up run)
and of a bare ``python -c pass`` for reference; last, ``lift`` on the steel-beam lift file
rerun with only its job text changed each time (issue 24: the warm-up run fills a fresh
result cache, every rerun reads its slews and chart cells from there).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
TOOL = [sys.executable, "-m", "crane_advisor"]
COMMANDS = [
    ("python -c pass", [sys.executable, "-c", "pass"]),
    ("crane-advisor --help", [*TOOL, "--help"]),
    ("crane-advisor shaper --rope 0.5715", [*TOOL, "shaper", "--rope", "0.5715"]),
    ("crane-advisor shaper --rope '39 ft'", [*TOOL, "shaper", "--rope", "39 ft"]),
    ("crane-advisor validate lab-crane.yaml", [*TOOL, "validate", str(ROOT / "crane_specs" / "lab-crane.yaml")]),
    ("crane-advisor chart lab-crane.yaml", [*TOOL, "chart", str(ROOT / "crane_specs" / "lab-crane.yaml")]),
]


def timed(command: list[str], repeats: int, before=None, **run) -> list[float]:
    """Wall times of ``repeats`` runs after one warm-up (``before(k)`` untimed before run k)."""
    subprocess.run(command, check=True, capture_output=True, **run)  # warm-up: OS file cache, numba cache
    times = []
    for k in range(repeats):
        if before is not None:
            before(k)
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True, **run)
        times.append(time.perf_counter() - start)
    return times


def lift_rerun(repeats: int) -> list[float]:
    """The steel-beam lift file, reduced-order engine, rerun with another job name each time."""
    data = yaml.safe_load((ROOT / "examples" / "lifts" / "steel-beam.yaml").read_text())
    data["crane"]["spec"] = str(ROOT / "crane_specs" / "at-60t.yaml")
    with tempfile.TemporaryDirectory() as folder:
        lift_file = Path(folder) / "beam.yaml"

        def job(k: int) -> None:
            data["job"]["name"] = f"Roof beam B{k + 5} onto grid line C"
            lift_file.write_text(yaml.safe_dump(data, sort_keys=False))

        job(-1)
        env = dict(os.environ, XDG_CACHE_HOME=str(Path(folder) / "cache"))
        return timed([*TOOL, "lift", str(lift_file), "--engine", "pendulum"], repeats, job, env=env)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    print(f"{'command':42} {'median (s)':>11} {'fastest (s)':>12}")
    rows = [(label, timed(command, args.repeats)) for label, command in COMMANDS]
    rows.append(("lift steel-beam.yaml, job text changed", lift_rerun(args.repeats)))
    for label, times in rows:
        print(f"{label:42} {statistics.median(times):>11.3f} {min(times):>12.3f}")


if __name__ == "__main__":
    main()
