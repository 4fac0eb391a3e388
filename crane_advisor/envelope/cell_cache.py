"""The model's chart cells of a crane kept in the result cache, so that a rerun of ``lift``
rates no cell again (:func:`~crane_advisor.statics.rating.model_grid` and the cells at the
lift's radius: about 350 stability solutions, 1.7 s on the AT-60, and scipy's optimiser
loaded for them).

The cells of one crane are one row, under the SHA-256 of the rated crane's digest (spec,
configuration, slope, ground) and the :func:`~.cache.code_version` (the statics are result
modules: a changed rating rule is a new key): read once when first asked for, written once
at :meth:`CellCache.close` when the run added cells. A cell is kept as the JSON of its fields
(:meth:`~crane_advisor.statics.chart.ChartCell.to_dict`) and read back equal, float for
float. A stored row that is not such cells (another shape, a field of the wrong type, an
unknown reason) is a miss, reported once: the cells are computed again and the row replaced.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from crane_advisor.envelope.cache import ResultCache, code_version
from crane_advisor.statics.chart import ChartCell, Unrated
from crane_advisor.statics.crane import Crane

__all__ = ["CellCache", "cells_key"]

_FLOATS = frozenset({"boom_length_m", "radius_m", "boom_angle_deg", "tipping_load_kg", "stability_limit_kg",
                     "structural_limit_kg", "rated_load_kg", "net_load_kg", "governing_slew_angle_deg",
                     "model_rated_load_kg", "published_kg"})
_TEXTS = frozenset({"structural_source", "governing", "tipping_edge", "note"})
_FIELDS = frozenset(f.name for f in dataclasses.fields(ChartCell))


def cells_key(crane: Crane) -> str:
    """The cache key of ``crane``'s cells.

    Parameters
    ----------
    crane : Crane
        The rated crane.

    Returns
    -------
    str
        64 hex digits.

    Examples
    --------
    >>> from crane_advisor.crane_spec.loading import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> cells_key(crane) == cells_key(crane.with_rope(0.5)), len(cells_key(crane))
    (False, 64)
    """
    text = json.dumps({"model_cells": crane.digest, "code": code_version()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


class CellCache:
    """A :class:`~crane_advisor.statics.rating.CellStore` in the result cache at ``cache_dir``
    (None: keeps them for this process only); use it with
    :func:`~crane_advisor.statics.rating.cells_kept_in` and close it.

    Parameters
    ----------
    cache_dir : Path or None
        The result cache's folder.
    warn : callable, optional
        Called with each problem of the cache, once.
    """

    def __init__(self, cache_dir: Path | None, warn: Callable[[str], None] | None = None) -> None:
        self.cache = ResultCache(cache_dir, warn=warn)
        if self.cache.prepare() is None:
            self.cache = ResultCache(None)
        self._kept: dict[str, tuple[dict[tuple[float, float], ChartCell], int]] = {}

    def cells(self, crane: Crane) -> dict[tuple[float, float], ChartCell]:
        """The kept cells of ``crane`` by (boom length, radius), m; cells added to the dict are
        written at :meth:`close`.

        Parameters
        ----------
        crane : Crane
            The rated crane.

        Returns
        -------
        dict
        """
        key = cells_key(crane)
        if key not in self._kept:
            stored = self.cache.get_text(key)
            cells = None if stored is None else _cells(stored[0])
            if stored is not None and cells is None:
                self.cache.bad_row()
            cells = cells or {}
            self._kept[key] = (cells, len(cells))
        return self._kept[key][0]

    def close(self) -> None:
        """Write the cells added in this run, and close the cache."""
        for key, (cells, read) in self._kept.items():
            if len(cells) > read:
                self.cache.put_text(key, json.dumps([c.to_dict() for c in cells.values()]))
        self.cache.close()


def _cells(text: Any) -> dict[tuple[float, float], ChartCell] | None:
    """The cells stored as ``text`` (None if it is not a list of valid cells)."""
    try:
        rows = json.loads(text)
        if not isinstance(rows, list):
            return None
        cells = [_cell(row) for row in rows]
    except (TypeError, ValueError):  # not JSON, not a dict of the fields, an unknown reason
        return None
    return None if None in cells else {(c.boom_length_m, c.radius_m): c for c in cells if c is not None}


def _cell(row: Any) -> ChartCell | None:
    """The cell of one stored row, or None where a field is missing or of the wrong type."""
    if not isinstance(row, dict) or set(row) != _FIELDS:
        return None
    fine = (all(row[f] is None or type(row[f]) in (float, int) for f in _FLOATS)
            and all(row[f] is None or type(row[f]) is str for f in _TEXTS)
            and type(row["published_governs"]) is bool
            and (row["pad_reactions_n"] is None or (type(row["pad_reactions_n"]) is list
                                                    and all(type(x) is float for x in row["pad_reactions_n"])))
            and (row["reason"] is None or type(row["reason"]) is str))
    if not fine or row["boom_length_m"] is None or row["radius_m"] is None:
        return None
    reason = None if row["reason"] is None else Unrated(row["reason"])  # ValueError: not a reason
    return ChartCell(**{**row, "reason": reason})
