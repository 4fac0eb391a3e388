"""The unit factors kept between runs (crane_advisor.core.unit_factors, ``units.json`` in the
user's cache, as crane_advisor.core.units uses them): a kept factor gives pint's own value bit
for bit, a later process reads its units without importing pint, and a file that does not hold
(edited, another pint, another version of the module, unreadable) is read as none kept, never
as a factor."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from crane_advisor.core import unit_factors, units
from crane_advisor.core.errors import InputError

#: Quantities as specs and lift files write them, with the unit each field wants.
QUANTITIES = [("39 ft", "m"), ("12.5 t", "kg"), ("2600 kN*m", "N*m"), ("1.1 rpm", "deg/s"), ("7 mph", "m/s"),
              ("11000 lb", "kg"), ("35 km/h", "m/s"), ("4.2 kip", "N"), ("60000 kg m^2", "kg*m**2"),
              ("3 deg/s**2", "rad/s**2"), ("250 kPa", "Pa"), ("5 short_ton", "kg"), ("2.5 percent", "dimensionless")]


@pytest.fixture()
def cache_home(tmp_path, monkeypatch):
    """An empty user cache, and the module's in-process memo of the kept factors forgotten."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    unit_factors.saved_factors.cache_clear()
    yield tmp_path / "crane-advisor" / "units.json"
    unit_factors.saved_factors.cache_clear()


def _pint_value(text: str, unit: str) -> float:
    """pint alone, as the module read quantities before it kept factors."""
    number, factors = units.parse_quantity(text)
    ureg = units.registry()
    source = ureg.dimensionless
    for name, power in factors:
        source = source * ureg.Unit(name) ** power
    return float(ureg.Quantity(number, source).to(ureg.Unit(unit)).magnitude)


def test_kept_factors_give_pints_values_bit_for_bit(cache_home):
    """Read once with pint (the file written), then from the file in a fresh memo: every value
    equal to pint's own conversion of the whole quantity, exactly (no tolerance: the factor is
    the product pint itself applies)."""
    first = [units.to_unit(text, unit) for text, unit in QUANTITIES]
    assert cache_home.exists()
    kept = json.loads(cache_home.read_text())["factors"]
    assert len(kept) == len(QUANTITIES)
    unit_factors.saved_factors.cache_clear()
    again = [units.to_unit(text, unit) for text, unit in QUANTITIES]
    assert first == again == [_pint_value(text, unit) for text, unit in QUANTITIES]
    assert again[0] == 39 * 0.30479999999999996 and again[1] == 12500.0


def test_a_later_process_reads_its_units_without_pint(tmp_path):
    """Two processes read the same units: the first imports pint, the second (the factors kept)
    never does, and both print the same values."""
    code = ("import sys; from crane_advisor.core.units import to_unit;"
            "print([to_unit(t, u) for t, u in [('39 ft', 'm'), ('12.5 t', 'kg'), ('1.1 rpm', 'deg/s')]],"
            " 'pint' in sys.modules)")
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path))
    runs = [subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
            for _ in range(2)]
    values = "[11.887199999999998, 12500.0, 6.6000000000000005]"
    assert runs == [f"{values} True\n", f"{values} False\n"]


def test_refusals_are_never_kept(cache_home):
    """An ambiguous ton, a wrong dimension and an angle-less angular speed are refused each time
    they are read, and nothing is written for them."""
    for _ in range(2):
        unit_factors.saved_factors.cache_clear()
        for text, unit, message in [("5 ton", "kg", "ambiguous"), ("3 m", "kg", "wrong dimension"),
                                    ("0.1 Hz", "deg/s", "ambiguous as an angular speed")]:
            with pytest.raises(InputError, match=message):
                units.to_unit(text, unit)
    assert not cache_home.exists()


@pytest.mark.parametrize("spoil", ["factor edited", "another pint", "not json", "no digest", "factors a list"])
def test_a_file_that_does_not_hold_is_none_kept(cache_home, spoil):
    """A kept factor changed by hand (its digest no longer holds), a key from another copy of
    pint or of the module, text that is no JSON, a missing digest, factors of the wrong shape:
    the value is pint's again, and the file is written anew with the right factor."""
    assert units.to_unit("39 ft", "m") == 39 * 0.30479999999999996
    data = json.loads(cache_home.read_text())
    if spoil == "factor edited":
        data["factors"]["ft^1 -> m"] = 0.3
    elif spoil == "another pint":
        data["key"] = "/elsewhere/pint/__init__.py:1:2:" + data["key"].rsplit(":", 1)[1]
        data["digest"] = unit_factors._factors_digest(data["key"], data["factors"])
    elif spoil == "no digest":
        del data["digest"]
    elif spoil == "factors a list":
        data["factors"] = [0.3]
    cache_home.write_text("{not json" if spoil == "not json" else json.dumps(data))
    unit_factors.saved_factors.cache_clear()
    assert units.to_unit("39 ft", "m") == 39 * 0.30479999999999996
    written = json.loads(cache_home.read_text())
    assert written["factors"] == {"ft^1 -> m": 0.30479999999999996}
    assert written["digest"] == unit_factors._factors_digest(written["key"], written["factors"])


def test_without_files_to_key_on_no_factor_is_kept(cache_home, monkeypatch):
    """Where pint's files cannot be read (a frozen build) the units are read by pint each time
    and nothing is written; a file of more factors than are kept is not read."""
    with monkeypatch.context() as patched:
        patched.setattr(unit_factors, "_factors_key", lambda: None)
        assert units.to_unit("39 ft", "m") == 39 * 0.30479999999999996
    assert not cache_home.exists()
    unit_factors.saved_factors.cache_clear()
    assert units.to_unit("39 ft", "m") == 39 * 0.30479999999999996  # kept now
    unit_factors.saved_factors.cache_clear()
    assert unit_factors.saved_factors() == {"ft^1 -> m": 0.30479999999999996}
    cache_home.write_text(cache_home.read_text() + " " * unit_factors.MAX_KEPT_BYTES)
    unit_factors.saved_factors.cache_clear()
    assert unit_factors.saved_factors() == {}


def test_no_home_keeps_no_factors(monkeypatch, tmp_path):
    """Without a usable cache folder (no home at all) the units are read by pint each run and
    no file named ``~`` is made."""
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    monkeypatch.setattr(unit_factors, "default_cache_dir", lambda: Path("~") / ".cache" / "crane-advisor")
    monkeypatch.chdir(tmp_path)
    unit_factors.saved_factors.cache_clear()
    try:
        assert units.to_unit("2 ft", "m") == 2 * 0.30479999999999996
    finally:
        unit_factors.saved_factors.cache_clear()
    assert list(tmp_path.iterdir()) == []
