"""Reading a lift file: the bounded YAML reader of the crane spec
(:func:`~crane_advisor.crane_spec.loading.read_yaml`: no aliases, no duplicate keys, bounded
size and nesting) and validation into a :class:`~crane_advisor.lift.plan_file.LiftFile`,
every failure one :class:`~crane_advisor.core.errors.SpecError` naming the field by its path.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from crane_advisor.core.errors import InputError, SpecError
from crane_advisor.core.files import read_text
from crane_advisor.crane_spec.loading import MAX_SPEC_BYTES, read_yaml
from crane_advisor.crane_spec.messages import describe_error
from crane_advisor.lift.plan_file import LiftFile

__all__ = ["PlanFile", "read_input", "parse_lift_file", "is_lift_file"]


@dataclass(frozen=True)
class PlanFile:
    """A validated lift file and where it is.

    Attributes
    ----------
    plan : LiftFile
        Its contents.
    path : Path
        The file.
    spec_path : Path
        The crane spec it names, resolved against the lift file's folder.
    """

    plan: LiftFile
    path: Path
    spec_path: Path


def is_lift_file(data: Any) -> bool:
    """Whether YAML data read from the first argument of ``lift`` is a lift file (it names
    its ``crane`` and ``job``), not a crane spec (which has a ``carrier``).

    Parameters
    ----------
    data : object
        As read.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_lift_file({"job": {"name": "x"}, "crane": {"spec": "a.yaml"}}), is_lift_file({"carrier": {}})
    (True, False)
    """
    return isinstance(data, dict) and "carrier" not in data and ("crane" in data or "job" in data)


#: A lift file's top-level sections that no crane spec has, as lines of the file.
_LIFT_SECTIONS = re.compile(r"^(job|crane|pick):", re.M)


def read_input(path: Path) -> Any:
    """The YAML data of ``lift``'s first argument when it is a lift file, read as every YAML
    input is; None for a crane spec (or a file that does not read as YAML and has no section
    of a lift file: the spec's loader says why).

    Parameters
    ----------
    path : Path
        A crane spec or a lift file.

    Returns
    -------
    object or None

    Raises
    ------
    SpecError
        For a lift file that does not read: naming the file, the line and the reason.
    """
    try:
        text = read_text(path, MAX_SPEC_BYTES, "lift file")
    except InputError:
        return None  # the spec's loader says why
    try:
        data = read_yaml(text, path, "lift file")
    except SpecError:
        if _LIFT_SECTIONS.search(text):
            raise
        return None
    return data if is_lift_file(data) else None


def parse_lift_file(data: Any, path: Path) -> PlanFile:
    """Validate a lift file's data.

    Parameters
    ----------
    data : object
        As read from ``path``.
    path : Path
        The lift file (its folder is where ``crane.spec`` starts from).

    Returns
    -------
    PlanFile

    Raises
    ------
    SpecError
        ``"{path}: invalid lift file"`` and one line per field that fails, naming it.

    Examples
    --------
    >>> from pathlib import Path
    >>> parse_lift_file({"job": {"name": "x"}}, Path("plan.yaml"))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    crane_advisor.core.errors.SpecError: plan.yaml: invalid lift file
      crane: required field is missing...
    """
    if not isinstance(data, dict):
        kind = "empty" if data is None else type(data).__name__
        raise SpecError(f"{path}: a lift file must be a YAML mapping of fields, got {kind}")
    try:
        plan = LiftFile.model_validate(data)
    except ValidationError as error:
        lines = [describe_error(dict(item), data, LiftFile) for item in error.errors()]
        raise SpecError(f"{path}: invalid lift file\n  " + "\n  ".join(lines)) from None
    except (ArithmeticError, RecursionError, TypeError, ValueError) as error:  # a validator tripped on hostile data
        raise SpecError(f"{path}: invalid lift file: {type(error).__name__}: {str(error)[:80]}") from None
    return PlanFile(plan, path, (path.parent / plan.crane.spec))
