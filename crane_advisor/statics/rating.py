"""The rating a decision uses at one boom length and radius, and what it rests on.

A lift, the advisory and the cab card are checked against

    min(model chart read by the trade's rule, published chart read by the trade's rule,
        the model at this radius)

* the **model chart**: the spec's own chart (its listed radii x boom lengths, stability
  and structure, capped cell by cell by the published chart) read by the rule of
  :mod:`crane_advisor.statics.chart_reading`: between listed values, the smallest of the
  bracketing listed ratings;
* the **published chart** of record, where the spec keeps one (gross, the hook block added
  where the chart includes it), read by the same rule: it is the ceiling;
* the **model at this radius** on each bracketing listed boom, so that no rating between
  listed radii is above the model's own physics.

On a slope beyond the spec's level tolerance every source is the slope's: the model chart
and the model at this radius on the slope, and the published chart reduced by the model's
stability ratio ``min(1, T_slope / T_level)`` cell by cell
(:func:`~crane_advisor.statics.ceiling.published_ceiling`; a cell the maker limits by
strength is reduced too: conservative). Within the tolerance the level chart applies.

A telescopic boom extended between two listed lengths is a real configuration: it is
rated by the same rule (the bracketing booms). The clearance of the load over the ground
is not part of the rating: it belongs to the lift's rope and hook height.
"""

from __future__ import annotations

import weakref
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Protocol

from crane_advisor.crane_spec.published import PublishedChart
from crane_advisor.statics.ceiling import published_ceiling, rated_crane
from crane_advisor.statics.chart import ChartCell, Unrated, chart_cell
from crane_advisor.statics.chart_reading import ChartReading, bracket, read_chart
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.slope import LEVEL, Slope

__all__ = ["MODEL_CHART", "PUBLISHED_CHART", "MODEL_HERE", "Rating", "rate", "model_grid", "CellStore",
           "cells_kept_in"]

#: What the three sources of a rating are called.
MODEL_CHART, PUBLISHED_CHART, MODEL_HERE = "model chart", "published chart", "model at this radius"

#: :func:`model_grid` of the cranes in use, dropped with them.
_GRIDS: "weakref.WeakKeyDictionary[Crane, PublishedChart]" = weakref.WeakKeyDictionary()

class CellStore(Protocol):
    """Where the model's cells of a rating (:func:`chart_cell` with ``clearance=False``: the
    grid's and those at a lift's radius) are kept between runs, e.g. in the result cache,
    which keys them on the crane's digest and the code that computes them."""

    def cells(self, crane: Crane) -> dict[tuple[float, float], ChartCell]:
        """The kept cells of ``crane`` by (boom length, radius), m; the caller adds the cells it
        computes to this dict, and the store keeps them.

        Parameters
        ----------
        crane : Crane
            The rated crane.

        Returns
        -------
        dict
        """


_STORES: list[CellStore] = []


@contextmanager
def cells_kept_in(store: CellStore) -> Iterator[None]:
    """Within the block, a rating reads the model's cells it has not computed in this process
    from ``store``, and adds each one it computes there.

    Parameters
    ----------
    store : CellStore
        The store; a cell it gives must be the one this code computes (its key is the
        store's business).

    Yields
    ------
    None
    """
    _STORES.append(store)
    try:
        yield
    finally:
        _STORES.remove(store)


def _model_cell(crane: Crane, boom_length: float, radius: float) -> ChartCell:
    """:func:`chart_cell` rated whatever the rope, from the store in use where it keeps it."""
    if not _STORES:
        return chart_cell(crane, boom_length, radius, clearance=False)
    kept = _STORES[-1].cells(crane)
    cell = kept.get((boom_length, radius))
    if cell is None:
        cell = kept[(boom_length, radius)] = chart_cell(crane, boom_length, radius, clearance=False)
    return cell


@dataclass(frozen=True)
class Rating:
    """The rating a decision uses at one boom length and radius (module docstring).

    Attributes
    ----------
    boom_length_m, radius_m : float
        Where, m (the boom length need not be listed).
    rated_kg : float or None
        Gross rating, kg: the smallest of every source (None: not rated, see ``note``).
    governing : str or None
        The source that gave it: :data:`MODEL_CHART`, :data:`PUBLISHED_CHART` or
        :data:`MODEL_HERE`.
    readings : tuple of ChartReading
        The model chart's and (where the spec keeps one) the published chart's readings.
    here : tuple of ChartCell
        The model at this radius on each bracketing listed boom.
    interpolate : bool
        The readings carry the interpolated ratings too (labelled; never used).
    note : str or None
        Why the cell is not rated.
    slope : Slope
        The slope every source is of: the crane's beyond its level tolerance, else level.
    """

    boom_length_m: float
    radius_m: float
    rated_kg: float | None
    governing: str | None
    readings: tuple[ChartReading, ...]
    here: tuple[ChartCell, ...]
    interpolate: bool = False
    note: str | None = None
    slope: Slope = LEVEL

    @property
    def governing_reading(self) -> ChartReading | None:
        """The chart reading that gave the rating (None: the model at this radius did, or
        none)."""
        return next((r for r in self.readings if r.source == self.governing), None)

    @property
    def published(self) -> ChartReading | None:
        """The published chart's reading (None: the spec keeps no published chart)."""
        return next((r for r in self.readings if r.source == PUBLISHED_CHART), None)


def model_grid(crane: Crane) -> PublishedChart:
    """The model's own chart as printed: its rated loads (gross, kg: stability and
    structure, not capped by the published chart, which is read apart at its own listed
    radii) at the spec's chart radii and boom lengths, rated whatever the rope (the
    clearance is the lift's).

    Parameters
    ----------
    crane : Crane
        The crane in its configuration.

    Returns
    -------
    PublishedChart
        Not read from a file (no path, no digest).
    """
    grid = _GRIDS.get(crane)
    if grid is None:
        loads = tuple(tuple(_model_rating(_model_cell(crane, length, radius)) for length in crane.boom_lengths)
                      for radius in crane.chart_radii)
        grid = _GRIDS[crane] = PublishedChart(crane.boom_lengths, crane.chart_radii, loads)
    return grid


def _model_rating(cell: ChartCell) -> float | None:
    """The model's own rating of a cell (None where the model does not rate it): the
    published chart is read apart, at its own listed radii."""
    return cell.model_rated_load_kg if cell.reason in (None, Unrated.NOT_PUBLISHED, Unrated.NO_CAPACITY) else None


def rate(crane: Crane, boom_length: float, radius: float, interpolate: bool = False) -> Rating:
    """The rating a decision uses at ``boom_length`` and ``radius`` (module docstring).

    Parameters
    ----------
    crane : Crane
        The crane in its configuration, on its slope (rated on level ground within its
        level tolerance).
    boom_length, radius : float
        m; either may lie between listed values.
    interpolate : bool
        Also give each chart's interpolated rating (labelled, for what a load moment
        indicator may show where the maker permits it; it never raises the rating).

    Returns
    -------
    Rating

    Examples
    --------
    >>> from crane_advisor.crane_spec import load_spec
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> rating = rate(crane, 0.9144, 0.65)  # between the chart's 0.6 m and 0.7 m
    >>> round(rating.rated_kg, 3), rating.governing, rating.governing_reading.governing.radius_m
    (0.488, 'model chart', 0.7)
    """
    crane = rated_crane(crane)
    readings = [read_chart(model_grid(crane), boom_length, radius, MODEL_CHART, interpolate)]
    if crane.published_chart is not None:
        readings.append(read_chart(published_ceiling(crane), boom_length, radius, PUBLISHED_CHART, interpolate))
    booms = bracket(crane.boom_lengths, boom_length) or []
    here = tuple(_model_cell(crane, crane.boom_lengths[j], radius) for j, _ in booms
                 if crane.reaches(crane.boom_lengths[j], radius))
    # the model at this radius, its own rating: the published chart is read at its listed radii
    here = tuple(replace(c, rated_load_kg=_model_rating(c)) for c in here)
    unrated = [r.note for r in readings if r.rating_kg is None]
    if not unrated and len(here) < len(booms):
        unrated.append(f"a bracketing boom does not reach {radius:g} m")
    unrated += [f"the model does not rate boom {c.boom_length_m:g} m at {radius:g} m: {c.note}" for c in here
                if c.rated_load_kg is None]
    if unrated or not here:
        note = unrated[0] if unrated else f"no listed boom brackets {boom_length:g} m"
        return Rating(boom_length, radius, None, None, tuple(readings), here, interpolate, note, crane.slope)
    sources = [(r.rating_kg, r.source) for r in readings if r.rating_kg is not None]
    sources += [(c.rated_load_kg, MODEL_HERE) for c in here if c.rated_load_kg is not None]
    # ties go to the chart read by the rule: the published one first, then the model's
    order = {PUBLISHED_CHART: 0, MODEL_CHART: 1, MODEL_HERE: 2}
    rated, governing = min(sources, key=lambda s: (s[0], order[s[1]]))
    return Rating(boom_length, radius, rated, governing, tuple(readings), here, interpolate, slope=crane.slope)
