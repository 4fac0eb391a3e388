"""The inputs a lift plan was made from, as plain data: what the plan embeds (a JSON file
attached to the PDF, and the same as text on its last page) so that the plan can be read back
and regenerated, the plan identifier (a short digest of them) and the command line that
regenerates it from the spec of the recorded digest.
"""

from __future__ import annotations

import hashlib
import io
import json
import shlex
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.lift.outcome import Lift

__all__ = ["INPUTS_NAME", "plan_inputs", "plan_id", "command_line", "inputs_json", "read_plan_inputs"]

#: The name of the inputs' file attached to the plan PDF.
INPUTS_NAME = "lift-inputs.json"


def plan_inputs(lift: "Lift", units: "UnitSystem", lift_file: dict[str, Any] | None = None) -> dict[str, Any]:
    """What the plan was made from (units in the names): the crane by name and spec digest,
    configuration and slope, every field of the lift's request, and the lift file it was
    checked from (``lift_file``: its mapping as written, the options given over it applied, its
    ``crane.spec`` ``SPEC.yaml``: the spec of the recorded digest; None: the lift was given on
    the command line).

    Parameters
    ----------
    lift : Lift
        The checked lift.
    units : UnitSystem
        The display units the plan was printed in.
    lift_file : dict, optional
        The lift file's mapping (JSON data).

    Returns
    -------
    dict
    """
    r, crane = lift.request, lift.crane
    if lift_file is not None:  # the spec is the one of the recorded digest, wherever it lies
        lift_file = {**lift_file, "crane": {**lift_file.get("crane", {}), "spec": "SPEC.yaml"}}
    return {
        "lift_file": lift_file,
        "crane": crane.name, "spec_digest": crane.spec.digest, "configuration": crane.configuration_name,
        "slope_deg": crane.slope.angle_deg, "slope_toward_deg": crane.slope.toward_deg,
        "boom_length_m": r.boom_length_m, "radius_m": r.radius_m, "load_kg": r.load_kg, "load_given": lift.load_given,
        "rigging_kg": r.rigging_kg, "rope_m": crane.rope_length, "from_deg": r.start_deg, "to_deg": r.end_deg,
        "wind_m_s": r.wind_m_s, "wind_mean_m_s": r.wind_mean_m_s, "sail_area_m2": r.sail_area_m2,
        "cw": r.drag_coefficient,
        "mat_m": None if r.mat is None else [r.mat.width_m, r.mat.length_m],
        "mat_mass_kg": None if r.mat is None else r.mat.own_mass_kg,
        "soil": None if r.soil is None else (r.soil.name or f"{r.soil.allowable_pa:g} Pa"),
        "reserve": r.reserve, "engine": r.engine.value, "shaper": r.shaper.value,
        "shaper_params": {name: value for name, value in r.shaper_params}, "hoist_to_m": r.hoist_to_m,
        "interpolate": r.interpolate, "uncalibrated": r.uncalibrated, "units": units.name,
    }


def inputs_json(inputs: dict[str, Any]) -> str:
    """The inputs as canonical JSON (sorted keys, two-space indent), the text the plan embeds.

    Parameters
    ----------
    inputs : dict
        :func:`plan_inputs`.

    Returns
    -------
    str
    """
    return json.dumps(inputs, sort_keys=True, indent=2, allow_nan=False)


def plan_id(inputs: dict[str, Any]) -> str:
    """The plan identifier: ``LP-`` and the first 12 hex digits of the SHA-256 of the inputs'
    canonical JSON, in groups of four (equal inputs, equal identifier; the date is not an input).

    Parameters
    ----------
    inputs : dict
        :func:`plan_inputs`.

    Returns
    -------
    str

    Examples
    --------
    >>> import re
    >>> bool(re.fullmatch(r"LP-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}", plan_id({"a": 1})))
    True
    >>> plan_id({"a": 1}) == plan_id({"a": 1}), plan_id({"a": 1}) == plan_id({"a": 2})
    (True, False)
    """
    digest = hashlib.sha256(inputs_json(inputs).encode()).hexdigest()[:12]
    return "LP-" + "-".join(digest[i:i + 4] for i in range(0, 12, 4))


def command_line(inputs: dict[str, Any]) -> str:
    """The ``crane-advisor lift`` command that checks this lift again, from the spec whose digest
    the inputs record (``SPEC.yaml`` stands for it) or from the lift file they hold
    (``LIFT.yaml``); numbers in SI, each with its unit.

    Parameters
    ----------
    inputs : dict
        :func:`plan_inputs`.

    Returns
    -------
    str

    Examples
    --------
    >>> line = command_line({"boom_length_m": 22.0, "radius_m": 10.0, "load_kg": 5000.0, "rigging_kg": 0.0,
    ...                      "rope_m": 6.0, "from_deg": 90.0, "to_deg": 180.0, "engine": "pendulum", "units": "si"})
    >>> line.split(" --")[:4]
    ['crane-advisor lift SPEC.yaml', 'boom-length "22 m"', 'radius "10 m"', 'load "5000 kg"']
    """
    i = inputs
    if i.get("lift_file"):  # the lift file holds the lift; the options given over it are in it
        return " ".join(["crane-advisor", "lift", "LIFT.yaml", "--engine", str(i["engine"]),
                         *(["--reserve", f"{i['reserve']:g}"] if i.get("reserve") is not None else []),
                         *(["--hoist-to", f'"{i["hoist_to_m"]:g} m"'] if i.get("hoist_to_m") is not None else []),
                         *(["--interpolate"] if i.get("interpolate") else []),
                         *(["--uncalibrated"] if i.get("uncalibrated") else []), "--units", str(i["units"])])
    parts = ["crane-advisor", "lift", "SPEC.yaml"]

    def add(option: str, value: object, unit: str = "") -> None:
        if value is not None:
            parts.extend([option, f'"{value:g} {unit}"' if unit else shlex.quote(str(value))])

    add("--boom-length", i["boom_length_m"], "m")
    add("--radius", i["radius_m"], "m")
    if i.get("load_given"):
        parts.extend(["--load", shlex.quote(str(i["load_given"]))])  # as written: the plan prints it so
    else:
        add("--load", i["load_kg"], "kg")
    add("--rigging", i["rigging_kg"], "kg")
    add("--rope", i["rope_m"], "m")
    add("--from", i["from_deg"], "deg")
    add("--to", i["to_deg"], "deg")
    add("--wind", i.get("wind_m_s"), "m/s")
    add("--wind-mean", i.get("wind_mean_m_s"), "m/s")
    add("--sail-area", i.get("sail_area_m2"), "m**2")
    if i.get("cw") not in (None, 1.2):
        parts.extend(["--cw", f"{i['cw']:g}"])
    if i.get("mat_m"):
        parts.extend(["--mat", f'"{i["mat_m"][0]:g} m x {i["mat_m"][1]:g} m"'])
    add("--soil", i.get("soil"))
    add("--config", i.get("configuration"))
    if i.get("slope_deg"):
        parts.extend(["--slope", f"{i['slope_deg']:g}"])
        add("--slope-toward", i.get("slope_toward_deg"))
    add("--hoist-to", i.get("hoist_to_m"), "m")
    parts.extend(["--engine", str(i["engine"])])
    if i.get("reserve") is not None:
        parts.extend(["--reserve", f"{i['reserve']:g}"])
    parts.extend(flag for flag, on in (("--interpolate", i.get("interpolate")),
                                       ("--uncalibrated", i.get("uncalibrated"))) if on)
    parts.extend(["--units", str(i["units"])])
    return " ".join(parts)


def read_plan_inputs(pdf: bytes) -> dict[str, Any]:
    """The inputs embedded in a lift plan PDF (its attached :data:`INPUTS_NAME`).

    Parameters
    ----------
    pdf : bytes
        The plan.

    Returns
    -------
    dict

    Raises
    ------
    KeyError
        For a PDF without the inputs attached.
    """
    from pypdf import PdfReader

    attachments = PdfReader(io.BytesIO(pdf)).attachments
    return dict(json.loads(attachments[INPUTS_NAME][0]))
