"""What the tool says: the advisory decided for one crane, and every rendering of the
domain's results for people (words, tables' cells, JSON of a lift, figures, PDFs).

Modules
-------
advisory
    :class:`~crane_advisor.report.advisory.Advisory`: the recommended speeds of every chart
    cell and the comparison configuration, decided apart from their layout.
render, chart_text
    The lift's reasons in words and its JSON; a chart cell as printed.
describe
    The swing and the shaper of a rope described as plain data for the shaping commands.
outcome_style, outcome_table
    One colour, word and terminal style per slew outcome (only ``tipped`` is a tip-over);
    its PDF table cells and colour key.
plots, envelope_plots
    Figures (matplotlib, object API): marks, the shaper's sensitivity, a slew compared, the
    envelope's failure map (coloured per outcome) and limits.
pdf, layout, front_pages, advice_pages, reference_pages
    The advisory PDF (reportlab): :func:`~crane_advisor.report.pdf.render_report`.
lift_text, lift_pages, lift_card
    The texts of a lift's speeds, band and ground (plain text, shared), the lift plan, and
    the operator's cab card.
pad_forces
    The outrigger pads' forces over a full turn in t and kN (lb and kip): their table rows
    and figure.
lift_scene, drawing_sheet, drawing_plan, drawing_elevation, drawings
    The lift drawings: what they show as plain data (:class:`~crane_advisor.report.lift_scene.Scene`),
    the sheet drawn to scale, the plan view, the elevation with its clearances, and their
    files and pages of the lift plan.

The layer imports every layer below the CLI. Nothing here decides a verdict or a limit that
the layers below did not; this package's modules import reportlab and matplotlib only where
they draw, so the light commands stay light.
"""
