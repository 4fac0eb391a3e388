"""Whole slew results of one crane, by engine, kept in the result cache (``lift``'s dynamic
check: its report needs every metric of a slew, not the envelope's record of it).

A result is kept under its own key (:func:`slew_key`: the envelope's :func:`~.cache.case_key`
of the case with ``"result": "whole"`` added, so it never meets an envelope record), as the
JSON of its fields but the trace; read back, it is the same :class:`SlewResult`, float for
float (JSON writes a float's shortest repr, which reads back to the same float). A stored value
that is not a valid result is a miss, reported once, like the envelope's.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from contextlib import ExitStack
from pathlib import Path
from typing import Any

from crane_advisor.dynamics.case import SlewCase
from crane_advisor.dynamics.result import SlewResult
from crane_advisor.engines import Engine, Simulator, open_simulator, run_refined
from crane_advisor.envelope.cache import ResultCache, case_key, code_version
from crane_advisor.statics.crane import Crane

__all__ = ["SlewStore", "slew_key", "result_json", "result_from_json"]

_FIELDS = tuple(f.name for f in dataclasses.fields(SlewResult) if f.name != "trace")


def slew_key(crane: Crane, engine: Engine, case: SlewCase) -> str:
    """The cache key of ``case``'s whole result by ``engine`` on ``crane``.

    Parameters
    ----------
    crane : Crane
        The crane (its digest: spec, configuration, slope, ground, rope).
    engine : Engine
        The engine.
    case : SlewCase
        The slew.

    Returns
    -------
    str
        64 hex digits.
    """
    return case_key(crane.digest, engine.value, code_version(), {**case.key(), "result": "whole"})


def result_json(result: SlewResult) -> str:
    """``result``'s fields but its trace, as JSON.

    Parameters
    ----------
    result : SlewResult
        A slew.

    Returns
    -------
    str
    """
    return json.dumps({name: getattr(result, name) for name in _FIELDS}, sort_keys=True)


def result_from_json(text: Any) -> SlewResult | None:
    """The :class:`SlewResult` of :func:`result_json`'s ``text`` (no trace), or None if it is
    not one.

    Parameters
    ----------
    text : str or bytes
        Stored JSON.

    Returns
    -------
    SlewResult or None
    """
    try:
        data = json.loads(text)
        if not isinstance(data, dict) or set(data) != set(_FIELDS):
            return None
        return SlewResult(**data)
    except (TypeError, ValueError):
        return None


class SlewStore:
    """The whole slews of ``crane``: each from this run, the cache at ``cache_dir`` (None: no
    cache), or simulated (:func:`~crane_advisor.engines.run_refined`) by a simulator opened
    when first needed.

    Parameters
    ----------
    crane : Crane
        The crane.
    cache_dir : Path or None
        The result cache's folder.
    opener : callable
        Engine -> an open simulator (default :func:`~crane_advisor.engines.open_simulator`).
    warn : callable, optional
        Called with each problem of the cache, once.
    """

    def __init__(self, crane: Crane, cache_dir: Path | None, opener: Callable[[Engine], Simulator] = open_simulator,
                 warn: Callable[[str], None] | None = None) -> None:
        self.crane, self.opener = crane, opener
        self.cache = ResultCache(cache_dir, warn=warn)
        if self.cache.prepare() is None:
            self.cache = ResultCache(None)
        self.simulators: dict[Engine, Simulator] = {}
        self._open = ExitStack()  # the simulators, as context managers
        self.counts = {"run": 0, "cached": 0}

    def simulate(self, case: SlewCase, engine: Engine) -> SlewResult:
        """``case``'s whole result by ``engine``.

        Parameters
        ----------
        case : SlewCase
            The slew.
        engine : Engine
            The engine.

        Returns
        -------
        SlewResult
        """
        key = slew_key(self.crane, engine, case)
        stored = self.cache.get_text(key)
        if stored is not None:
            result = result_from_json(stored[0])
            if result is not None:
                self.counts["cached"] += 1
                return result
            self.cache.bad_row()
        if engine not in self.simulators:
            self.simulators[engine] = self._open.enter_context(self.opener(engine))
        result = run_refined(self.simulators[engine], self.crane, case)
        self.cache.put_text(key, result_json(result))
        self.counts["run"] += 1
        return result

    def close(self) -> None:
        """Close the simulators opened and the cache."""
        self._open.close()
        self.cache.close()
