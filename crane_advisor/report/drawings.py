"""The lift drawings as files and as pages of the lift plan: the plan view and the outrigger
layout (:mod:`crane_advisor.report.drawing_plan`; the layout on the plan's page only), the elevation
(:mod:`crane_advisor.report.drawing_elevation`) and the outrigger pad forces over a full turn
(:mod:`crane_advisor.report.pad_forces`). Files are written atomically; the PDF pages carry
each drawing at its stated scale (the image's size on the page is the figure's).
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING
from xml.sax.saxutils import escape

from crane_advisor.core.files import write_atomic
from crane_advisor.report.drawing_elevation import elevation_figure
from crane_advisor.report.drawing_plan import layout_figure, plan_figure
from crane_advisor.report.plots import figure_bytes

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from reportlab.lib.styles import ParagraphStyle
    from reportlab.platypus import Flowable

    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.lift.outcome import Lift
    from crane_advisor.report.lift_scene import Scene

__all__ = ["DRAWINGS", "drawing_figures", "write_drawings", "drawing_pages"]

#: The drawings, by file stem, and what they are called on the plan's pages.
DRAWINGS = {"plan": "Plan view", "elevation": "Elevation at the pick"}


def drawing_figures(scene: "Scene", units: "UnitSystem") -> dict[str, "Figure"]:
    """The plan and the elevation of ``scene``, by file stem (:data:`DRAWINGS`).

    Parameters
    ----------
    scene : Scene
        The lift's scene.
    units : UnitSystem
        Display units.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    return {"plan": plan_figure(scene, units), "elevation": elevation_figure(scene, units)}


def write_drawings(directory: Path, scene: "Scene", units: "UnitSystem") -> list[Path]:
    """Write plan.png, plan.svg, elevation.png and elevation.svg into ``directory`` (created
    if needed), each atomically.

    Parameters
    ----------
    directory : Path
        The folder.
    scene : Scene
        The lift's scene.
    units : UnitSystem
        Display units.

    Returns
    -------
    list of Path
        The files written, in that order.
    """
    written = []
    for stem, fig in drawing_figures(scene, units).items():
        for fmt in ("png", "svg"):
            written.append(write_atomic(Path(directory) / f"{stem}.{fmt}", figure_bytes(fig, fmt)))
    return written


def _image(fig: "Figure") -> "Flowable":
    """The figure as a PNG image at its own size on the page (its scale kept)."""
    from reportlab.platypus import Image

    width, height = fig.get_size_inches()
    return Image(io.BytesIO(figure_bytes(fig, "png")), width=float(width) * 72, height=float(height) * 72)


def drawing_pages(lift: "Lift", scene: "Scene", units: "UnitSystem", heading: "ParagraphStyle",
                  small: "ParagraphStyle", number: str = "") -> list["Flowable"]:
    """The plan's drawing pages: the plan view, the elevation, and the pad forces over a full turn,
    each on its own page with what it assumes.

    Parameters
    ----------
    lift : Lift
        The checked lift (its pad forces over the turn).
    scene : Scene
        Its scene.
    units : UnitSystem
        Display units.
    heading, small : ParagraphStyle
        The plan's heading and small-print styles.
    number : str
        The section number the pages' headings start with, e.g. ``"8"``.

    Returns
    -------
    list of reportlab flowables
    """
    from reportlab.platypus import KeepTogether, PageBreak, Paragraph

    from crane_advisor.report.pad_forces import pad_forces_figure

    prefix = f"{number}." if number else ""
    story: list[Flowable] = []
    for i, (stem, fig) in enumerate(drawing_figures(scene, units).items(), 1):
        scale = fig.axes[0].drawing_scale  # type: ignore[attr-defined]
        story += [PageBreak(), Paragraph(escape(f"{prefix}{i} {DRAWINGS[stem]} (scale 1:{scale} printed at 100 %)"),
                                         heading)]
        story += [Paragraph(escape(note), small) for note in scene.notes]  # above: never a page of its own
        story.append(_image(fig))
        if stem == "plan":
            layout = layout_figure(scene, units)
            scale = layout.axes[0].drawing_scale  # type: ignore[attr-defined]
            story.append(KeepTogether([Paragraph(escape(f"Outrigger layout (scale 1:{scale} printed at 100 %)"), small),
                                       _image(layout)]))
    around = lift.pads_360
    if around is not None:
        fig = pad_forces_figure(around, units, scene.sector_deg, width=7.2, height=4.4)
        caption = ("Each pad's force at rest, every 1 deg, the load hanging at the radius (rigid carrier on"
                   " equal-stiffness pads, on the slope where there is one); a slew's start and stop load the pads"
                   " beyond it (the dynamic pad reaction of the check).")
        story += [PageBreak(), Paragraph(escape(f"{prefix}3 Outrigger pad forces over a full turn"), heading),
                  _image(fig), Paragraph(escape(caption), small)]
    return story
