"""A load chart as its tables print it (the terminal's and the PDF's): the cells, and in
imperial the rows' radii rounded down with no rating above the rating at the printed radius."""

from __future__ import annotations

from dataclasses import replace

from crane_advisor.core.display import fmt_angle
from crane_advisor.core.formatting import Units, UnitSystem, fmt_length, fmt_mass, round_to_step
from crane_advisor.core.units import FT
from crane_advisor.statics.chart import ChartCell, LoadChart
from crane_advisor.statics.crane import Crane
from crane_advisor.statics.rating import rate

__all__ = ["fmt_chart_cell", "LIMIT_KEY", "ROW_STEP_FT", "printed_radius", "chart_table"]

#: Step of an imperial chart's radii, ft: each printed rounded DOWN to it, and the rating
#: printed no higher than the rating at the printed radius (:func:`chart_table`).
ROW_STEP_FT = 0.1

#: What the letters of a chart cell mean.
LIMIT_KEY = ("S = stability governs, T = turntable moment, H = hoist capacity, B = boom strength,"
             " P = the published chart (below the model)")


def fmt_chart_cell(cell: ChartCell, units: UnitSystem, published: bool = False) -> str:
    """A load-chart ``cell`` in ``units``: the rating and the letter of what governs it
    ('0.488 kg S'), then the boom angle; with a published chart, a middle line with the
    model's own rating, its governing limit and its difference from the published value
    ('model 14.2 t S +8 %'). Empty for a cell the crane cannot work.

    Parameters
    ----------
    cell : ChartCell
        One cell of the chart.
    units : UnitSystem
        Display units.
    published : bool
        The chart has a published chart of record: show the model beside it.

    Returns
    -------
    str

    Examples
    --------
    >>> cell = ChartCell(22.0, 10.0, boom_angle_deg=60.9, rated_load_kg=13400.0, governing="stability",
    ...                  model_rated_load_kg=13723.0, published_kg=13400.0, published_governs=True)
    >>> print(fmt_chart_cell(cell, UnitSystem("si"), published=True))
    13,400 kg P
    model 13,723 kg S +2 %
    60.9 deg
    """
    if cell.limit is None:
        return ""
    lines = [f"{fmt_mass(cell.rated_load_kg, units)} {cell.limit.value}"]
    if published and cell.model_rated_load_kg is not None and cell.published_kg:
        model = cell.model_limit.value if cell.model_limit is not None else ""
        difference = cell.model_rated_load_kg / cell.published_kg - 1
        lines.append(f"model {fmt_mass(cell.model_rated_load_kg, units)} {model} {100 * difference:+.0f} %")
    lines.append(fmt_angle(cell.boom_angle_deg))
    return "\n".join(lines)


def printed_radius(radius_m: float, units: UnitSystem, rounding: str = "down") -> tuple[str, float]:
    """A chart row's radius as printed, and that radius in m: in imperial, rounded to
    :data:`ROW_STEP_FT` (finer where the chart's rounding is finer), down by default, or
    'listed': to 0.01 ft with the listed radius in m beside it (the radius itself); in SI,
    the radius itself.

    Parameters
    ----------
    radius_m : float
        The row's radius, m.
    units : UnitSystem
        Display units.
    rounding : str
        'down' or 'listed'.

    Returns
    -------
    (str, float)
        The text with its unit, and the printed radius in m.

    Examples
    --------
    >>> imperial = UnitSystem("imperial", chart_rounding=True)
    >>> printed_radius(10.0, imperial), printed_radius(10.0, imperial, "listed")
    (('32.8 ft', 9.99744), ('32.81 ft (10 m)', 10.0))
    """
    if units.name != Units.IMPERIAL.value:
        return fmt_length(radius_m, units), radius_m
    if rounding == "listed":
        return f"{units.length(radius_m):.2f} ft ({radius_m:g} m)", radius_m
    step = min(units.length_step(radius_m) or ROW_STEP_FT, ROW_STEP_FT)
    text = round_to_step(units.length(radius_m), step, rounding, strip=False)
    return f"{text} ft", float(text) * FT


def chart_table(crane: Crane, chart: LoadChart, units: UnitSystem) -> tuple[list[str], list[list[str]]]:
    """The chart as its tables print it: the boom headers, and per row its radius then its
    cells (:func:`fmt_chart_cell`). In imperial a row's radius is printed rounded
    (:func:`printed_radius`: down; a row whose rounded-down radius the chart does not rate,
    such as its first row, is printed as listed, its radius in m beside the ft) and each
    rating is the smaller of the cell's and the rating at the printed radius
    (:func:`~crane_advisor.statics.rating.rate`, rounded down as ratings are), so that no
    printed rating is above the tool's own at the printed radius. Rounded up instead, a
    first row took the next listed radius's ratings by the trade's rule ("9.9 ft: 80,400 lb"
    for the LTM 1050's 42 t at 3 m).

    Parameters
    ----------
    crane : Crane
        The crane of ``chart``.
    chart : LoadChart
        Its chart.
    units : UnitSystem
        Display units.

    Returns
    -------
    (list of str, list of list of str)
    """
    imperial = units.name == Units.IMPERIAL.value
    heads = [f"boom {fmt_length(x, units)}" + (f" ({x:g} m)" if imperial else "") for x in chart.boom_lengths_m]
    rows = []
    for radius in chart.radii_m:
        cells = [chart.cell(length, radius) for length in chart.boom_lengths_m]
        text, printed = printed_radius(radius, units)
        there = [rate(crane, c.boom_length_m, printed).rated_kg if c.available and printed != radius else None
                 for c in cells]
        if any(c.available and t is None for c, t in zip(cells, there)) and printed != radius:
            text, printed = printed_radius(radius, units, "listed")
            there = [None] * len(cells)
        line = [text]
        for cell, rating in zip(cells, there):
            if cell.rated_load_kg is not None and rating is not None and rating < cell.rated_load_kg:
                cell = replace(cell, rated_load_kg=rating)
            line.append(fmt_chart_cell(cell, units, bool(chart.published)))
        rows.append(line)
    return heads, rows
