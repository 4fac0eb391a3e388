"""Shared fixtures: the shipped specs as data, and an in-process CLI runner."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from crane_advisor.cli import main

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "crane_specs"
LAB = SPECS / "lab-crane.yaml"
FULL = SPECS / "at-60t.yaml"


def _engines() -> list:
    """Every engine as a pytest parameter; MuJoCo (an optional extra, installed by `make
    test`) is skipped, visibly, where it is not installed."""
    import importlib.util

    from crane_advisor.engines import Engine

    missing = importlib.util.find_spec("mujoco") is None
    return [pytest.param(e, id=e.value, marks=pytest.mark.skipif(
        e is Engine.MUJOCO and missing, reason="mujoco is not installed: pip install crane-advisor[mujoco]"))
        for e in Engine]


#: ``@pytest.mark.parametrize("engine", ENGINES)``: all engines.
ENGINES = _engines()


def spec_data(path: Path = LAB) -> dict:
    """The shipped spec as a plain mapping, to modify in a test."""
    return copy.deepcopy(yaml.safe_load(path.read_text()))


@pytest.fixture(scope="session")
def session_cache_home(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One ``XDG_CACHE_HOME`` for the session's slow PyBullet lifts: the documented commands run
    in it and the lab lift of tests/test_lift.py reads their slews from it (the same lift is
    simulated once; run alone, each simulates its own)."""
    return tmp_path_factory.mktemp("session-cache")


@pytest.fixture
def lab_data() -> dict:
    return spec_data(LAB)


@pytest.fixture
def write_spec(tmp_path):
    """Write a mapping (or raw text) as a spec file and return its path."""

    def write(data, name: str = "spec.yaml") -> Path:
        path = tmp_path / name
        if isinstance(data, (str, bytes)):
            path.write_bytes(data.encode() if isinstance(data, str) else data)
        else:
            path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    return write


@pytest.fixture
def cli(capsys):
    """Run the CLI in-process; returns (exit code, stdout, stderr)."""

    def run(*args: str):
        code = main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err

    return run
