"""Run every benchmark in this folder, one after the other."""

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
]
for name, argv in BENCHMARKS:
    print(f"\n## {name} {' '.join(argv)}", flush=True)
    sys.argv = [name, *argv]
    runpy.run_path(str(HERE / name), run_name="__main__")
