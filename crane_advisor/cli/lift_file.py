"""``lift`` with a lift file: the file read, the command-line options laid over it (each
option the user gave replaces its field), the crane loaded and the lift file's checks made
(:mod:`crane_advisor.lift.plan_check`); and ``lift --init PATH``, the commented template."""

from __future__ import annotations

import copy
import datetime
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from crane_advisor.cli.options import load_crane, quantity, written
from crane_advisor.core.errors import InputError

if TYPE_CHECKING:
    from crane_advisor.lift.plan_check import PlanChecks
    from crane_advisor.lift.plan_file import LiftFile
    from crane_advisor.statics.crane import Crane

__all__ = ["OVERRIDES", "FileLift", "file_lift", "write_template"]

#: Each option and the lift-file fields it replaces, with the unit of a bare number (None:
#: text, read by the field's own rules).
OVERRIDES: dict[str, tuple[tuple[tuple[str, ...], ...], str | None]] = {
    "--boom-length": ((("crane", "boom_length"),), "m"),
    "--radius": ((("pick", "radius"), ("set", "radius")), "m"),
    "--load": ((("load", "weight"),), "kg"),
    "--rigging": ((("rigging", "weight"),), "kg"),
    "--rope": ((("crane", "rope"),), "m"),
    "--from": ((("pick", "slew"),), "deg"),
    "--to": ((("set", "slew"),), "deg"),
    "--wind": ((("wind", "gust"),), "m/s"),
    "--wind-mean": ((("wind", "mean"),), "m/s"),
    "--sail-area": ((("load", "sail_area"),), "m**2"),
    "--cw": ((("load", "drag_coefficient"),), ""),
    "--mat": ((("ground", "mat"),), None),
    "--soil": ((("ground", "soil"),), None),
    "--config": ((("crane", "configuration"),), None),
    "--date": ((("job", "date"),), None),
}


@dataclass(frozen=True)
class FileLift:
    """A lift file read, the options over it, the crane loaded and checked statically.

    Attributes
    ----------
    plan : LiftFile
        The file's contents, the options applied.
    crane : Crane
        The crane in its configuration, on the file's slope.
    checks : PlanChecks
        The lift file's checks.
    spec_path : Path
        The crane spec the file names.
    data : dict
        The file's mapping as written, the options laid over it (dates as ISO text): what a
        plan embeds to be made again.
    """

    plan: "LiftFile"
    crane: "Crane"
    checks: "PlanChecks"
    spec_path: Path
    data: dict[str, Any]


def _laid_over(data: dict[str, Any], given: Mapping[str, str | None]) -> dict[str, Any]:
    """The file's data with each given option's value in its fields (a number parsed here, so
    that a bad value names the option)."""
    out = copy.deepcopy(data)
    for option, (fields, unit) in OVERRIDES.items():
        text = given.get(option)
        if text is None:
            continue
        value: object = text if unit is None else float(text) if unit == "" else quantity(text, unit, option)
        for path in fields:
            node = out
            for key in path[:-1]:
                if not isinstance(node.get(key), dict):
                    node[key] = {}
                node = node[key]
            node[path[-1]] = value
        if option in ("--wind", "--wind-mean") and isinstance(out.get("wind"), dict):
            out["wind"].pop("mean" if option == "--wind" else "gust", None)  # one replaces the other
    return out


def file_lift(path: Path, data: dict[str, Any], given: Mapping[str, str | None]) -> FileLift:
    """Read the lift file's ``data`` with the ``given`` options over it, load its crane and
    make its checks.

    Parameters
    ----------
    path : Path
        The lift file.
    data : dict
        As read from it.
    given : mapping of str to str or None
        The options of :data:`OVERRIDES` as typed (None: not given), and ``--slope``,
        ``--slope-toward``.

    Returns
    -------
    FileLift

    Raises
    ------
    SpecError
        For a lift file that does not validate, naming the field.
    InputError
        For an option that cannot be read, naming it; a spec or configuration the file
        names that does not exist, naming ``crane.spec`` or ``crane.configuration``.
    """
    from crane_advisor.cli.options import on_slope
    from crane_advisor.core.errors import SpecError
    from crane_advisor.lift.plan_check import plan_checks, plan_path
    from crane_advisor.lift.plan_loading import parse_lift_file
    from crane_advisor.statics.slope import Slope

    laid = _laid_over(data, given)
    loaded = parse_lift_file(laid, path)
    plan = loaded.plan
    if not loaded.spec_path.is_file():
        raise InputError(f"crane.spec: {plan.crane.spec!r} is not a file (a path relative to the lift file,"
                         f" {path})")
    try:
        crane = load_crane(loaded.spec_path, plan.crane.configuration)
    except InputError as error:
        if given.get("--config") is None:
            raise InputError(str(error).replace("--config: ", "crane.configuration: ", 1)) from None
        raise
    except SpecError as error:
        raise InputError(f"crane.spec: {error}") from None
    if given.get("--slope") is not None or given.get("--slope-toward") is not None:
        crane = on_slope(crane, given.get("--slope"), given.get("--slope-toward"))
    elif plan.slope_deg is not None:
        crane = crane.with_slope(Slope(plan.slope_deg, plan.slope_toward_deg))
    path_ = plan_path(crane, plan)
    return FileLift(plan, crane, plan_checks(crane, plan, path_), loaded.spec_path, _as_text_dates(laid))


def _as_text_dates(value: Any) -> Any:
    """``value`` (YAML data) with every date and time as ISO text, so that it is JSON."""
    if isinstance(value, dict):
        return {key: _as_text_dates(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_as_text_dates(item) for item in value]
    return value.isoformat() if isinstance(value, (datetime.date, datetime.time)) else value


def write_template(path: Path, spec_file: Path | None, config: str | None) -> None:
    """Write the commented lift-file template to ``path`` (never over a file).

    Parameters
    ----------
    path : Path
        The new lift file.
    spec_file : Path or None
        The crane spec it names (None: ``crane_specs/ltm-1050-3.1.yaml``, the template's own).
    config : str or None
        The configuration (None: the spec's first).

    Raises
    ------
    InputError
        ``--init: ...`` for a file that exists or cannot be written.
    """
    from crane_advisor.core.files import check_output, output_errors
    from crane_advisor.lift.plan_template import template

    if path.exists() or path.is_symlink():
        raise InputError(f"--init: {path} exists: the template is never written over a file")
    check_output(path, [spec_file], "--init")
    if spec_file is None:
        text = template()
    else:
        crane = load_crane(spec_file, config)
        relative = os.path.relpath(spec_file.resolve(), path.resolve().parent)
        text = template(Path(relative).as_posix(), crane.configuration_name)
    with output_errors(path, "--init"):
        try:
            file = path.open("x", encoding="utf-8")  # never over a file made since the check
        except FileExistsError:
            raise InputError(f"--init: {path} exists: the template is never written over a file") from None
        with file:
            file.write(text)
    written(path)
