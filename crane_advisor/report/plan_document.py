"""The lift plan as a document: its pages numbered "page N of M" under the plan identifier, the
critical-lift mark on every page, the job section, the contingency section, the last page
with the inputs the plan was made from, and those inputs attached to the PDF as a file
(:mod:`crane_advisor.report.plan_inputs`) so that the plan can be read back and regenerated.

The sections follow a BS 7121-1 method statement: the job, the crane and its configuration,
the load and rigging, the ground, the wind, the dynamic slew advice, contingency, sign-off;
then the drawings and the inputs as appendices.
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING, Any
from xml.sax.saxutils import escape

from reportlab.lib import colors
from reportlab.pdfgen.canvas import Canvas

from crane_advisor.core.formatting import fmt_length
from crane_advisor.report.plan_inputs import INPUTS_NAME, command_line, inputs_json

if TYPE_CHECKING:
    from reportlab.lib.styles import ParagraphStyle
    from reportlab.platypus import Flowable

    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.lift.outcome import Lift
    from crane_advisor.lift.plan_file import Job

__all__ = ["SECTIONS", "numbered_canvas", "job_rows", "contingency_items", "assumption_texts", "inputs_page",
           "attach_inputs"]

#: The plan's sections in the order of a BS 7121-1 method statement.
SECTIONS = ("Job", "Crane and configuration", "Load and rigging", "Ground", "Wind", "Dynamic slew advice",
            "Contingency", "Sign-off")

#: The critical-lift mark's colour (a verdict's red, not a slew outcome's).
MARK = colors.HexColor("#c62828")


def numbered_canvas(footer: str, critical: bool) -> type[Canvas]:
    """A reportlab canvas class that prints ``footer`` and "page N of M" at the foot of every
    page, and "CRITICAL LIFT" at the head of every page of a critical lift.

    Parameters
    ----------
    footer : str
        e.g. the plan identifier and the crane.
    critical : bool
        Mark every page.

    Returns
    -------
    type
        For ``doc.build(story, canvasmaker=...)``.
    """

    class NumberedCanvas(Canvas):
        """Pages kept until the last is known, then numbered."""

        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self._pages: list[dict[str, Any]] = []

        def showPage(self) -> None:  # noqa: N802 (reportlab's name)
            self._pages.append(dict(self.__dict__))
            self._startPage()

        def save(self) -> None:
            total = len(self._pages)
            for number, state in enumerate(self._pages, 1):
                self.__dict__.update(state)
                width, _ = self._pagesize
                self.setFont("Helvetica", 7.5)
                self.setFillColor(colors.black)
                self.drawString(40, 22, footer)
                self.drawRightString(width - 40, 22, f"page {number} of {total}")
                if critical:
                    self.setFont("Helvetica-Bold", 9)
                    self.setFillColor(MARK)
                    self.drawRightString(width - 40, self._pagesize[1] - 26, "CRITICAL LIFT")
                super().showPage()
            super().save()

    return NumberedCanvas


def job_rows(plan: str, date: str, reasons: list[str], job: "Job | None" = None) -> list[list[str]]:
    """The job section's rows: the plan identifier and date, whether the lift is critical and
    why, and the job's particulars: the lift file's, or left to fill in.

    Parameters
    ----------
    plan : str
        The plan identifier.
    date : str
        The plan's date, ISO.
    reasons : list of str
        Why the lift is critical (empty: it is not).
    job : Job, optional
        The lift file's job section.

    Returns
    -------
    list of list of str
    """
    critical = "CRITICAL LIFT: " + "; ".join(reasons) if reasons else "standard lift (utilisation below 75 %)"
    rows = [["plan identifier", plan], ["date", date], ["category", critical]]
    if job is None:
        return rows + [[field, ""] for field in ("job and site", "location", "lift planner", "appointed person")]
    rows += [["job and site", job.name], ["location", job.location or ""], ["lift planner", job.planner or ""],
             ["appointed person", job.appointed_person or ""],
             ["over people", "yes" if job.over_people else "no"]]
    return rows + ([["tandem lift", "yes: not checked by this tool (one crane only)"]] if job.tandem else [])


def contingency_items(lift: "Lift", units: "UnitSystem", exclusion_m: float) -> list[str]:
    """What to do when the lift does not go as planned, with this lift's numbers.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.
    exclusion_m : float
        The exclusion zone's radius round the slew axis, m (the plan view's).

    Returns
    -------
    list of str
    """
    from crane_advisor.core.display import wind_limit_text

    w = lift.wind
    items = [
        f"Wind: stop slewing and land the load when the 3-s gust at the boom tip reaches"
        f" {wind_limit_text(w.permissible_m_s, units)} (the permissible wind for this load).",
        f"Exclusion zone: keep everyone out of {fmt_length(exclusion_m, units)} round the slew axis; stop the slew"
        " when anyone enters it.",
        "Ground: stop and lower the load when a mat settles, tilts or the ground round it cracks; the crane is"
        " re-levelled and the ground re-assessed before the lift resumes.",
        "LMI: a warning or a cut-out ends the lift; never override the LMI to complete it.",
        "Load: if the load swings, stop the slew gently (shaper on where fitted) and let it settle before going on;"
        " never pull a load back by slewing against it.",
        "Communication lost: stop all motion until signals are re-established.",
    ]
    if lift.ground is not None and lift.ground.dynamic_governs:
        items.insert(3, f"Slew no faster than recommended: the pad reaction for the mats is {lift.ground.governed_by}.")
    return items


def assumption_texts(lift: "Lift", units: "UnitSystem") -> list[str]:
    """What the check assumes, and the lift's notes, in words.

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        Display units.

    Returns
    -------
    list of str
    """
    from crane_advisor.report.render import note_text

    return [
        "Static: the crane at rest with the load hanging at the radius; rigid carrier on equal-stiffness pads, a pad"
        " that would pull is re-solved as lifted; the wind force acts at the boom tip, radially outward.",
        "Dynamic: slews of the sector simulated (rigid crane on its pads, load on a rigid massless rope, no damping);"
        " the stability margin is the ground reaction's distance to the nearest tipping line over its value at rest"
        " without wind.",
        "Ground pressures are uniform under rigid mats; soil classes are presumed values (BS 8004): a geotechnical"
        " assessment of the site governs.",
        "The manufacturer's load chart, the crane's LMI and the site's lift plan govern; this check does not"
        " replace them.",
        *([lift.slope_note[0].upper() + lift.slope_note[1:] + "."] if lift.slope_note else []),
        *(note_text(note, units) for note in lift.notes),
    ]


def inputs_page(inputs: dict[str, Any], heading: "ParagraphStyle", small: "ParagraphStyle") -> list["Flowable"]:
    """The last page: the inputs the plan was made from, as JSON (also attached as
    :data:`~crane_advisor.report.plan_inputs.INPUTS_NAME`), and the command that regenerates it.

    Parameters
    ----------
    inputs : dict
        :func:`~crane_advisor.report.plan_inputs.plan_inputs`.
    heading, small : ParagraphStyle
        The plan's heading and small-print styles.

    Returns
    -------
    list of reportlab flowables
    """
    from reportlab.lib.styles import ParagraphStyle
    from reportlab.platypus import PageBreak, Paragraph, Preformatted

    code = ParagraphStyle("code", parent=small, fontName="Courier", fontSize=7, leading=8.5)
    how = (" and the lift file below (the inputs' lift_file, written as YAML) as LIFT.yaml beside it, its"
           " crane.spec naming SPEC.yaml" if inputs.get("lift_file") else "")
    return [PageBreak(), Paragraph("B. The inputs of this plan", heading),
            Paragraph(escape(f"To check this lift again, run with the spec whose SHA-256 is {inputs['spec_digest']}"
                             f" in place of SPEC.yaml{how} (the inputs are also attached to this PDF as"
                             f" {INPUTS_NAME}):"), small),
            Paragraph(escape(command_line(inputs)), code), Preformatted(inputs_json(inputs), code)]


def attach_inputs(pdf: bytes, inputs: dict[str, Any]) -> bytes:
    """``pdf`` with the inputs attached as :data:`~crane_advisor.report.plan_inputs.INPUTS_NAME`
    (byte for byte the same for the same PDF and inputs).

    Parameters
    ----------
    pdf : bytes
        The plan.
    inputs : dict
        :func:`~crane_advisor.report.plan_inputs.plan_inputs`.

    Returns
    -------
    bytes
    """
    from pypdf import PdfReader, PdfWriter

    writer = PdfWriter(clone_from=PdfReader(io.BytesIO(pdf)))
    writer.add_attachment(INPUTS_NAME, inputs_json(inputs).encode())
    buffer = io.BytesIO()
    writer.write(buffer)
    return buffer.getvalue()
