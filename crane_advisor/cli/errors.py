"""How a command that fails says so: one message on stderr and an exit code.

When it was asked for ``--json``, the same error is also JSON on stdout, for a program to
read::

    {"error": {"code": 2, "field": "--rope", "message": "--rope: must be greater than 0, got -1 (hoist.rope_length)"}}

``field`` is the option or spec field the message names (its first words, up to the
colon, after the file it is about), or null when it names none. Exit codes: 2 bad input
(a usage error included), 3 a lift not permitted (:mod:`crane_advisor.cli.lift`; not an error), 4 a cluster
that failed mid-run (:data:`CLUSTER_EXIT`), 130 interrupted.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Sequence

import typer

__all__ = ["BAD_INPUT_EXIT", "CLUSTER_EXIT", "error_field", "error_json", "wants_json", "fail"]

#: Exit code of bad input: a spec or an option the tool cannot accept.
BAD_INPUT_EXIT = 2
#: Exit code of a run whose cluster failed mid-run (the dask scheduler lost, workers that
#: keep dying): the finished simulations are cached, and the same command resumes.
CLUSTER_EXIT = 4

_OPTION = re.compile(r"(-{1,2}[A-Za-z][\w-]*(?:/-{1,2}[A-Za-z][\w-]*)*): ")
_FIELD = re.compile(r"([A-Za-z_]\w*(?:\.[A-Za-z_]\w*|\[\d+\])*): ")
_FILE_SUFFIXES = (".yaml", ".yml", ".csv", ".json", ".pdf", ".png", ".svg", ".txt")


def _is_file(head: str) -> bool:
    """Whether a message's first words, before ``: ``, are a file's name."""
    return (bool(head) and " " not in head
            and (head.lower().endswith(_FILE_SUFFIXES) or "/" in head or os.path.exists(head)))


def error_field(message: str) -> str | None:
    """The option or spec field a message names, or None.

    Parameters
    ----------
    message : str
        The error's message.

    Returns
    -------
    str or None

    Examples
    --------
    >>> error_field("--rope: must be greater than 0, got -1 (hoist.rope_length)")
    '--rope'
    >>> error_field("spec.yaml: invalid crane spec\\n  hoist.rope_length: must be greater than 0, got -1")
    'hoist.rope_length'
    >>> error_field("fleet/b.yaml: --config: no configuration 'x'"), error_field("spec.yaml: line 3: aliases")
    ('--config', None)
    """
    text = message
    while True:
        option = _OPTION.match(text)
        if option is not None:
            return option[1]
        head, sep, rest = text.partition(": ")
        if not (sep and _is_file(head)):
            break
        text = rest
    first, _, more = text.partition("\n")
    if first.startswith(("invalid crane spec", "invalid lift file")) and more.strip():
        text = more.strip()
    found = _OPTION.match(text) or _FIELD.match(text)
    return None if found is None else found[1]


def error_json(code: int, field: str | None, message: str) -> str:
    """The error as the JSON a command prints on stdout under ``--json``.

    Parameters
    ----------
    code : int
        The exit code.
    field : str or None
        The option or spec field named.
    message : str
        The whole message.

    Returns
    -------
    str
    """
    return json.dumps({"error": {"code": code, "field": field, "message": message}}, indent=2)


def wants_json(args: Sequence[str]) -> bool:
    """Whether the command line asks for ``--json`` (before a ``--``).

    Parameters
    ----------
    args : sequence of str
        The arguments after the program's name.

    Returns
    -------
    bool
    """
    words = list(args)
    return "--json" in (words[:words.index("--")] if "--" in words else words)


def fail(args: Sequence[str], code: int, message: str, field: str | None = None, shown: bool = False) -> int:
    """Say the error (on stderr unless it was ``shown``; as JSON on stdout under ``--json``)
    and return its exit code.

    Parameters
    ----------
    args : sequence of str
        The command line (for ``--json``).
    code : int
        The exit code.
    message : str
        The whole message.
    field : str, optional
        The option or field named (default: :func:`error_field` of the message).
    shown : bool
        The message is on stderr already (a usage error, in click's form).

    Returns
    -------
    int
        ``code``.
    """
    if not shown:
        typer.echo(f"error: {message}", err=True)
    if wants_json(args):
        typer.echo(error_json(code, field if field is not None else error_field(message), message))
    return code
