"""Screened against reference-only envelopes (issue 25): the reduced-order engine screens,
PyBullet verifies (:mod:`crane_advisor.envelope.screening`). For each crane, the whole
envelope (every boom, every chart radius, unshaped and shaped, default settings, no cache,
``--jobs 2``) screened and with ``screen=False``, in the same run, against a bare PyBullet
loop timed there (the yardstick: 2 M steps of a box resting on a plane, the issue's): rows
identical, the time ratio, the fraction of the slews that were reference runs, the screen misses.

The lift (issue 24, item 8) on the lab crane, the documented lift (0.9144 m, 0.7 m, 0.45 kg):
PyBullet screened, cold, against the same check with the reduced-order engine plus the PyBullet
slews it verified (their time at the reference-only lift's time per slew); and the command run
twice with one fresh cache, the second run's wall time.

With ``--old-scan`` (issue 25, item 4) the reference-only run is the scan of before the fine
band: no walk back at half the step below the first failure and a 1 % resolution
(``fine_band=0, resolution=0.01``), beside the screened one at the default, finer scan; the rows
then differ where the finer scan found more.

    python benchmarks/bench_screening.py [--spec lab-crane.yaml ...] [--boom-length L] [--jobs 2] [--no-lift]
                                         [--old-scan]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from crane_advisor import Crane, load_spec
from crane_advisor.engines import Engine
from crane_advisor.envelope import EnvelopeSettings, compute_envelope
from crane_advisor.lift.check import check_lift
from crane_advisor.lift.request import LiftRequest

ROOT = Path(__file__).resolve().parents[1]
SPECS = ("lab-crane.yaml", "at-60t.yaml", "ltm-1050-3.1.yaml")


def bare_loop_seconds(steps: int = 2_000_000) -> float:
    """The yardstick: seconds for ``steps`` bare ``stepSimulation`` calls, a box resting on a plane."""
    import pybullet as pb

    client = pb.connect(pb.DIRECT)
    try:
        pb.setGravity(0, 0, -9.81, physicsClientId=client)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client)
        pb.createMultiBody(0, plane, physicsClientId=client)
        box = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.5, 0.5, 0.5], physicsClientId=client)
        pb.createMultiBody(1.0, box, basePosition=[0, 0, 0.5], physicsClientId=client)
        start = time.perf_counter()
        for _ in range(steps):
            pb.stepSimulation(physicsClientId=client)
        return time.perf_counter() - start
    finally:
        pb.disconnect(client)


def lift_timing(yardstick: float) -> None:
    """The lab lift screened, reduced-order and PyBullet alone (no cache), and the command twice."""
    crane = Crane.from_spec(load_spec(ROOT / "crane_specs" / "lab-crane.yaml"))
    times, lifts = {}, {}
    for name, engine, screen in (("pendulum", Engine.PENDULUM, True), ("screened", Engine.PYBULLET, True),
                                 ("alone", Engine.PYBULLET, False)):
        start = time.perf_counter()
        lifts[name] = check_lift(crane, LiftRequest(0.9144, 0.7, 0.45, engine=engine),
                                 settings=EnvelopeSettings(screen=screen))
        times[name] = time.perf_counter() - start

    def slews(name: str) -> int:
        return sum(s.simulations for s in (lifts[name].unshaped, lifts[name].shaped))

    verified = slews("screened")
    per_slew = times["alone"] / slews("alone")
    budget = times["pendulum"] + verified * per_slew
    misses = sum(s.screen_misses for s in (lifts["screened"].unshaped, lifts["screened"].shaped))
    print("lab lift 0.9144 m / 0.7 m / 0.45 kg, no cache:")
    print(f"  reduced-order {times['pendulum']:.1f} s ({slews('pendulum')} slews); PyBullet alone"
          f" {times['alone']:.1f} s ({slews('alone')} slews, {per_slew:.2f} s each)")
    print(f"  PyBullet screened {times['screened']:.1f} s = {times['screened'] / yardstick:.2f} yardsticks:"
          f" {verified} PyBullet slews, {misses} screen misses; against reduced-order + those slews"
          f" ({budget:.1f} s): {times['screened'] / budget:.2f} x")
    command = [sys.executable, "-m", "crane_advisor", "lift", "crane_specs/lab-crane.yaml", "--boom-length", "0.9144",
               "--radius", "0.7", "--load", "0.45"]
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ, XDG_CACHE_HOME=folder)
        walls = []
        for _ in range(2):
            start = time.perf_counter()
            subprocess.run(command, cwd=ROOT, env=env, capture_output=True, check=False)
            walls.append(time.perf_counter() - start)
    print(f"  crane-advisor lift (PyBullet), one fresh cache: first run {walls[0]:.1f} s, rerun {walls[1]:.2f} s",
          flush=True)


def rows_json(envelope: object) -> list[str]:
    """Each row as JSON, for an exact comparison."""
    return [json.dumps(r.model_dump(mode="json"), sort_keys=True) for r in envelope.rows]  # type: ignore[attr-defined]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--spec", action="append", help="spec files in crane_specs/ (default: the three)")
    parser.add_argument("--boom-length", type=float, action="append", help="only these booms, m (default: all)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--scan-step", type=float, default=0.05)
    parser.add_argument("--no-lift", action="store_true", help="leave out the lift's timing")
    parser.add_argument("--old-scan", action="store_true",
                        help="the reference-only run without the fine band, at 1 %% resolution")
    args = parser.parse_args()
    yardstick = bare_loop_seconds()
    print(f"yardstick (bare PyBullet loop): {yardstick:.2f} s", flush=True)
    for name in args.spec or SPECS:
        spec = load_spec(ROOT / "crane_specs" / name)
        lengths = tuple(args.boom_length) if args.boom_length else None
        runs = {}
        for screen in (True, False):
            old = {"fine_band": 0, "resolution": min(0.01, args.scan_step)} if args.old_scan and not screen else {}
            settings = EnvelopeSettings(boom_lengths_m=lengths, screen=screen, scan_step=args.scan_step,
                                        **({"resolution": min(0.005, args.scan_step)} | old))
            start = time.perf_counter()
            envelope = compute_envelope(spec, settings, jobs=args.jobs, cache_dir=None)
            runs[screen] = (time.perf_counter() - start, envelope)
        (fast_s, fast), (ref_s, ref) = runs[True], runs[False]
        cells = sum(r.simulated for r in fast.rows)
        share = fast.reference_slews / ref.reference_slews
        print(f"{spec.name}: {cells} simulated cells, scan step {args.scan_step:g}, --jobs {args.jobs}")
        print(f"  screened:       {fast_s:7.1f} s = {fast_s / yardstick:5.1f} yardsticks; {fast.reference_slews}"
              f" reference slews, {fast.screen_slews} screen slews, {fast.screen_misses} screen misses")
        scans = {run.settings.scan_words for run in (fast, ref)}
        print(f"  reference only: {ref_s:7.1f} s = {ref_s / yardstick:5.1f} yardsticks; {ref.reference_slews}"
              f" reference slews")
        print(f"  scans: {' / '.join(sorted(scans))}")
        same = sum(a == b for a, b in zip(rows_json(fast), rows_json(ref), strict=True))
        print(f"  time ratio {fast_s / ref_s:.2f}; reference slews {100 * share:.1f} % of the reference-only run's;"
              f" rows identical: {rows_json(fast) == rows_json(ref)} ({same} of {len(fast.rows)})", flush=True)
    if not args.no_lift:
        lift_timing(yardstick)


if __name__ == "__main__":
    main()
