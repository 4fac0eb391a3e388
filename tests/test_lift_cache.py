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
from crane_advisor.statics.slope import Slope

from .conftest import FULL, LAB, ROOT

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


# -- the model's chart cells (crane_advisor.envelope.cell_cache) ---------------------------------

def _rating_text(crane, booms_radii):
    from crane_advisor.statics.rating import rate

    return repr([rate(crane, b, r) for b, r in booms_radii])


#: Between listed radii and boom lengths of the AT-60, and on listed ones.
WHERE = ((23.0, 14.0), (20.0, 13.3), (41.0, 24.0), (31.5, 18.7))


def test_kept_cells_rate_as_computed_ones_and_a_rerun_rates_no_cell(tmp_path, monkeypatch):
    """The ratings (every reading, every cell at the radius, float for float) with the cells read
    back from the cache equal those computed without a cache; the rerun computes no cell."""
    from crane_advisor.envelope import cell_cache
    from crane_advisor.statics import rating

    fresh = Crane.from_spec(load_spec(FULL))
    computed = _rating_text(fresh, WHERE)
    store = cell_cache.CellCache(tmp_path)
    with rating.cells_kept_in(store):
        first = _rating_text(Crane.from_spec(load_spec(FULL)), WHERE)
    store.close()
    (kept,) = [len(c) for c, _ in store._kept.values()]  # the grid's and those at the unlisted radii
    assert first == computed and kept > len(fresh.boom_lengths) * len(fresh.chart_radii)

    def no_cell(*args, **kwargs):
        raise AssertionError("a kept cell was rated again")

    monkeypatch.setattr(rating, "chart_cell", no_cell)
    store = cell_cache.CellCache(tmp_path)
    with rating.cells_kept_in(store):
        again = _rating_text(Crane.from_spec(load_spec(FULL)), WHERE)  # a new crane: the grid's memo is empty
    store.close()
    assert again == computed
    with pytest.raises(AssertionError, match="rated again"):  # another slope: another crane, its own cells
        _rating_text(Crane.from_spec(load_spec(FULL)).with_slope(Slope(2.0, None)), WHERE[:1])


@pytest.mark.parametrize("stored", [
    b"not json", b'{"cells": 1}', b"[1, 2]", b"null",
    "wrong type",  # a load as text
    "unknown reason",
    "missing field",
])
def test_a_bad_row_of_cells_is_a_miss_reported_once_and_replaced(tmp_path, stored):
    import sqlite3

    from crane_advisor.envelope import cell_cache
    from crane_advisor.statics import rating

    crane = Crane.from_spec(load_spec(LAB))
    store = cell_cache.CellCache(tmp_path)
    with rating.cells_kept_in(store):
        expected = _rating_text(crane, ((0.9144, 0.65),))
    store.close()
    key = cell_cache.cells_key(rating.rated_crane(crane))
    db = sqlite3.connect(tmp_path / "simulations.sqlite")
    (text,) = db.execute("SELECT result FROM sims WHERE key = ?", (key,)).fetchone()
    rows = json.loads(text)
    if stored == "wrong type":
        rows[0]["rated_load_kg"] = "0.5"
    elif stored == "unknown reason":
        rows[0]["reason"] = "no such reason"
    elif stored == "missing field":
        del rows[-1]["note"]
    bad = json.dumps(rows) if isinstance(stored, str) else stored
    db.execute("UPDATE sims SET result = ? WHERE key = ?", (bad, key))
    db.commit()
    warned = []
    store = cell_cache.CellCache(tmp_path, warn=warned.append)
    with rating.cells_kept_in(store):
        again = _rating_text(Crane.from_spec(load_spec(LAB)), ((0.9144, 0.65),))
    store.close()
    assert again == expected
    assert len(warned) == 1 and "not valid results" in warned[0]
    (replaced,) = db.execute("SELECT result FROM sims WHERE key = ?", (key,)).fetchone()
    assert cell_cache._cells(replaced) is not None  # computed again and written over the bad row
    db.close()


def test_the_cells_key_follows_the_code_that_rates_them(monkeypatch):
    from crane_advisor.envelope import cell_cache

    crane = Crane.from_spec(load_spec(LAB))
    before = cell_cache.cells_key(crane)
    monkeypatch.setattr(cell_cache, "code_version", lambda: "0.1.0+changed")
    assert cell_cache.cells_key(crane) != before


def test_a_lift_file_rerun_with_other_job_text_rates_no_cell_and_simulates_nothing(cli, tmp_path, monkeypatch):
    """Issue 24 item 8: the job's text changed, the rerun answers from the cache alone (no chart
    cell rated, no simulator opened) with the same check; the plan's job section is the new one."""
    import yaml

    from crane_advisor.statics import rating

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    data = yaml.safe_load((ROOT / "examples/lifts/steel-beam.yaml").read_text())
    data["crane"]["spec"] = str(FULL)
    lift_file = tmp_path / "beam.yaml"
    lift_file.write_text(yaml.safe_dump(data, sort_keys=False))
    code, first, _ = cli("lift", lift_file, "--engine", "pendulum", "--json")
    assert code == 0

    def not_again(*args, **kwargs):
        raise AssertionError("the rerun computed what the cache keeps")

    monkeypatch.setattr(rating, "chart_cell", not_again)
    monkeypatch.setattr("crane_advisor.lift.check.open_simulator", not_again)
    data["job"]["name"] = "Roof beam B5 onto grid line D"
    lift_file.write_text(yaml.safe_dump(data, sort_keys=False))
    code, again, err = cli("lift", lift_file, "--engine", "pendulum", "--json")
    assert code == 0, err
    assert json.loads(again) == json.loads(first)  # the job is not in the check's JSON
    code, out, err = cli("lift", lift_file, "--engine", "pendulum", "-o", tmp_path / "plan.pdf", "--date",
                         "2027-02-03")
    assert code == 0, err
    from pypdf import PdfReader

    assert "Roof beam B5 onto grid line D" in PdfReader(tmp_path / "plan.pdf").pages[0].extract_text()


def test_the_cache_options_of_lift(cli, tmp_path, monkeypatch):
    """``--cache-dir DIR`` keeps the lift's slews and cells there (a rerun from DIR opens no
    simulator), ``--no-cache`` keeps nothing (the default cache folder stays empty, and the run
    simulates again with the same answer), and no output may be written over a cache file."""
    home = tmp_path / "home"
    monkeypatch.setenv("XDG_CACHE_HOME", str(home))
    folder = tmp_path / "kept"
    args = ["lift", LAB, "--boom-length", "0.9144", "--radius", "0.7", "--load", "0.45", "--engine", "pendulum",
            "--json"]
    code, first, err = cli(*args, "--cache-dir", folder)
    assert code == 0, err
    assert sorted(p.name for p in folder.iterdir() if p.suffix == ".sqlite") == ["simulations.sqlite"]
    assert not home.exists()

    def not_again(*args, **kwargs):
        raise AssertionError("opened a simulator")

    with monkeypatch.context() as patched:
        patched.setattr("crane_advisor.lift.check.open_simulator", not_again)
        code, again, err = cli(*args, "--cache-dir", folder)
        assert code == 0, err
        with pytest.raises(AssertionError, match="opened a simulator"):  # nothing read: it must simulate
            cli(*args, "--no-cache")
    code, uncached, err = cli(*args, "--no-cache")
    assert code == 0, err
    assert json.loads(again) == json.loads(first)
    assert without_counts(json.loads(uncached)) == without_counts(json.loads(first))
    assert not home.exists()
    code, _, err = cli(*args, "--cache-dir", folder, "-o", folder / "simulations.sqlite")
    assert code == 2 and "-o" in err
