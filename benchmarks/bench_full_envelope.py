"""The whole envelope of a full-size crane: the AT-60's six booms, every chart radius,
unshaped and shaped, PyBullet, default settings, no cache, ``--jobs 2``; with early stops
(the default) and, with ``--compare``, with every slew simulated to its end, checking the
rows are identical.

    python benchmarks/bench_full_envelope.py [--spec at-60t.yaml] [--jobs 2] [--compare]
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from crane_advisor import load_spec
from crane_advisor.envelope import EnvelopeSettings, compute_envelope

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--spec", default="at-60t.yaml")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--compare", action="store_true", help="also without early stops")
    args = parser.parse_args()
    spec = load_spec(ROOT / "crane_specs" / args.spec)
    runs = {}
    for early in (True, False) if args.compare else (True,):
        start = time.perf_counter()
        env = compute_envelope(spec, EnvelopeSettings(early_stop=early), jobs=args.jobs, cache_dir=None)
        runs[early] = (time.perf_counter() - start, env)
    seconds, env = runs[True]
    cells = sum(r.unshaped is not None for r in env.rows)
    print(f"{spec.name}: {cells} simulated cells of {len(env.rows)}, {os.cpu_count()} cores, --jobs {args.jobs}")
    print(f"early stops:    {seconds:6.1f} s = {seconds / 60:.1f} min  ({env.simulations} simulations)")
    if args.compare:
        whole_s, whole = runs[False]
        same = [json.dumps(r.model_dump()) for r in env.rows] == [json.dumps(r.model_dump()) for r in whole.rows]
        print(f"to their end:   {whole_s:6.1f} s = {whole_s / 60:.1f} min  ({whole.simulations} simulations)")
        print(f"speed-up {whole_s / seconds:.2f}x; rows identical: {same}")


if __name__ == "__main__":
    main()
