"""The lift's dynamic results: kept in the result cache (a rerun simulates nothing and answers the
same), and screened by the reduced-order engine for PyBullet (the same lift as PyBullet alone)."""

from __future__ import annotations

import json

import pytest

from crane_advisor import Crane, load_spec
from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.commands import CommandKind
from crane_advisor.engines import Engine, open_simulator, run_refined
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.envelope.slew_store import result_from_json, result_json
from crane_advisor.lift.check import check_lift
from crane_advisor.lift.request import LiftRequest
from crane_advisor.report.render import lift_json

from .conftest import LAB

#: A coarse scan: few slews, the same logic.
COARSE = EnvelopeSettings(scan_step=0.25, resolution=0.05, scan_limit=1.5)
COUNTS = ("simulations", "screen_slews", "screen_misses")


def without_counts(data):
    """The lift's JSON without the slew counts (they differ between screened and not)."""
    if isinstance(data, dict):
        return {k: without_counts(v) for k, v in data.items() if k not in COUNTS}
    if isinstance(data, list):
        return [without_counts(v) for v in data]
    return data


def text(lift) -> str:
    return json.dumps(lift_json(lift), sort_keys=True, default=str)


@pytest.mark.parametrize("command", [CommandKind.UNSHAPED, CommandKind.SHAPED])
def test_a_kept_result_reads_back_float_for_float(command):
    crane = Crane.from_spec(load_spec(LAB))
    with open_simulator(Engine.PENDULUM) as simulator:
        result = run_refined(simulator, crane, SlewCase(0.9144, 0.7, 0.45, 29.0, command=command))
    assert result_from_json(result_json(result)) == result
    assert result_from_json(b'{"tipped": true}') is None and result_from_json(b"not json") is None


def test_a_rerun_reads_every_slew_from_the_cache_and_gives_the_same_lift(tmp_path, monkeypatch):
    crane = Crane.from_spec(load_spec(LAB))
    request = LiftRequest(0.9144, 0.7, 0.45, engine=Engine.PENDULUM)
    first = check_lift(crane, request, settings=COARSE, cache_dir=tmp_path)

    def no_simulator(*args, **kwargs):
        raise AssertionError("a cached lift opened a simulator")

    monkeypatch.setattr("crane_advisor.lift.check.open_simulator", no_simulator)
    again = check_lift(crane, request, settings=COARSE, cache_dir=tmp_path)
    assert text(again) == text(first)
    with pytest.raises(AssertionError, match="opened a simulator"):  # without the cache it must simulate
        check_lift(crane, request, settings=COARSE, cache_dir=None)
    with pytest.raises(AssertionError, match="opened a simulator"):  # another rope: other slews, simulated
        check_lift(crane, LiftRequest(0.9144, 0.7, 0.45, engine=Engine.PENDULUM, rope_m=0.5), settings=COARSE,
                   cache_dir=tmp_path)


def test_a_screened_pybullet_lift_is_the_pybullet_lift():
    """PyBullet verifying the reduced-order engine's scans gives the lift PyBullet alone gives
    (every number, the recommended slews' metrics included), with fewer PyBullet slews or a miss."""
    crane = Crane.from_spec(load_spec(LAB))
    request = LiftRequest(0.9144, 0.7, 0.45, engine=Engine.PYBULLET)
    screened = check_lift(crane, request, settings=COARSE)
    alone = check_lift(crane, request, settings=COARSE.model_copy(update={"screen": False}))
    assert json.dumps(without_counts(lift_json(screened)), default=str) == json.dumps(
        without_counts(lift_json(alone)), default=str)
    for fast, slow in ((screened.unshaped, alone.unshaped), (screened.shaped, alone.shaped)):
        assert fast.screen_slews > 0 and slow.screen_slews == 0
        assert fast.simulations < slow.simulations or fast.screen_misses > 0
        assert fast.at_recommended == slow.at_recommended
