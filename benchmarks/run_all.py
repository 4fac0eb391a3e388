"""Run every benchmark in this folder, one after the other (``make bench``).

``benchmarks/measure.py --bench`` runs the same list and records what each prints in
``docs/measurements.json`` and the generated page ``docs/measurements.md``.
"""

import runpy
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCHMARKS = [
    ("bench_startup.py", []),
    ("bench_simulation.py", []),
    ("bench_envelope.py", ["--engine", "pybullet"]),
    ("bench_envelope.py", ["--engine", "pendulum"]),
    ("bench_dask.py", []),  # skipped without the optional extra crane-advisor[dask]
    ("bench_full_envelope.py", ["--compare"]),  # about 10 min: the AT-60's whole envelope, twice
    ("bench_screening.py", []),  # 30+ min: three whole envelopes screened and reference-only, and the lab lift
    ("bench_fleet.py", []),  # 30+ min: every shipped spec and configuration screened, local pool and dask
]


def main() -> None:
    for name, argv in BENCHMARKS:
        print(f"\n## {name} {' '.join(argv)}", flush=True)
        sys.argv = [name, *argv]
        runpy.run_path(str(HERE / name), run_name="__main__")


if __name__ == "__main__":  # benchmarks/measure.py imports BENCHMARKS
    main()
