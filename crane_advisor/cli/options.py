"""Options and helpers shared by the command groups: typed option declarations, the
consoles, JSON printing and quantity parsing. Nothing here computes physics."""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.console import Console

from crane_advisor.core.formatting import Units
from crane_advisor.shapers.defs import DEFAULT_SHAPER, ShaperType
from crane_advisor.shapers.options import option_help

if TYPE_CHECKING:
    from crane_advisor.statics.crane import Crane

__all__ = [
    "SpecArg",
    "ConfigOpt",
    "UncalibratedOpt",
    "ActualRopeOpt",
    "load_crane",
    "UnitsOpt",
    "JsonOpt",
    "ShaperTypeOpt",
    "TypeOpt",
    "DlOpt",
    "ToleranceOpt",
    "DampingOpt",
    "console",
    "err_console",
    "print_json",
    "written",
    "quantity",
    "optional_quantity",
    "load_label",
    "typed_load",
    "check_plot",
    "named_option",
    "SlopeOpt",
    "SlopeTowardOpt",
    "on_slope",
    "cache_folder",
    "cache_inputs",
]

SpecArg = Annotated[
    Path, typer.Argument(help="Crane spec YAML file (see crane_specs/).", show_default=False, metavar="SPEC")
]
ConfigOpt = Annotated[
    str | None,
    typer.Option("--config", help="Named configuration of the spec (counterweight, outriggers, working range;"
                 " default: the first one).", metavar="NAME"),
]
UnitsOpt = Annotated[Units, typer.Option("--units", help="Display units: si (m, kg, kN) or imperial (ft, lb, lbf).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON (SI units) instead of tables.")]
ActualRopeOpt = Annotated[str | None, typer.Option(
    "--rope", help="The actual rope, boom-tip sheave to the load's centre of mass (m or unit; default: the spec's):"
    " which cells the load clears the ground in, the slews and the shaper use it.", metavar="L")]
UncalibratedOpt = Annotated[bool, typer.Option(
    "--uncalibrated", help="Decide on a spec whose ratings are a model's guess, not fitted to the maker's chart"
    " (refused otherwise); every output then says NOT CALIBRATED.")]
SlopeOpt = Annotated[str | None, typer.Option(
    "--slope", help="How far out of level the crane stands: deg, or a grade such as '1.5 %' (at most 10 deg)."
    " Beyond the spec's level tolerance (limits.level_tolerance, default 1 % of grade) the slope's own chart"
    " rates; within it the level chart.", metavar="DEG")]
SlopeTowardOpt = Annotated[str | None, typer.Option(
    "--slope-toward", help="The fall line (downhill) in the carrier frame: deg anticlockwise from forward, in"
    " [-360, 360] (default: the least favourable for each tipping line).", metavar="ANGLE")]
CacheDirOpt = Annotated[
    Path | None,
    typer.Option("--cache-dir", help="Result cache folder (default: ~/.cache/crane-advisor).", metavar="DIR"),
]
NoCacheOpt = Annotated[bool, typer.Option("--no-cache", help="Do not read or write the result cache.")]
JobsOpt = Annotated[int | None, typer.Option("--jobs", help="Worker processes (default: all cores).", metavar="N")]

# Shaper options, all from the shaper table (crane_advisor.shapers.defs): names, ranges, defaults.
_SHAPER_NAMES = [t.value for t in ShaperType]
_SHAPER_LIST = f"{', '.join(_SHAPER_NAMES[:-1])} or {_SHAPER_NAMES[-1]}"
#: ``--shaper`` of simulate/envelope/report: a ShaperType, None when not given (then DEFAULT_SHAPER).
ShaperTypeOpt = Annotated[
    ShaperType | None,
    typer.Option("--shaper", help=f"Shaper for the shaped slews: {_SHAPER_LIST}. [default: {DEFAULT_SHAPER}]"),
]
#: ``--type`` of shaper/shape: text, turned into a ShaperType by ``shapers.shaper_type(text, "--type")`` so
#: that an unknown name is one "error: --type: ..." line listing the known ones.
TypeOpt = Annotated[
    str, typer.Option("--type", help=f"Shaper: {_SHAPER_LIST}.", metavar=f"[{'|'.join(_SHAPER_NAMES)}]")
]
#: The shaper parameters' options: help text (range, default) from their Param in the table.
DlOpt = Annotated[float | None, typer.Option("--dl", help=option_help("--dl"), metavar="D_L")]
ToleranceOpt = Annotated[float | None, typer.Option("--tolerance", help=option_help("--tolerance"), metavar="V")]
DampingOpt = Annotated[float, typer.Option("--damping", help="Swing damping ratio zeta in [0, 1).", metavar="ZETA")]


def load_crane(spec_file: Path, config: str | None) -> "Crane":
    """The crane of ``spec_file`` in the configuration ``config`` (None: the first).

    Parameters
    ----------
    spec_file : Path
        The crane spec YAML file.
    config : str, optional
        The ``--config`` option: one of the spec's configuration names.

    Returns
    -------
    Crane

    Raises
    ------
    SpecError
        For a spec that does not validate.
    InputError
        For a configuration the spec does not have (one message, starting ``--config:``,
        that lists the spec's configurations).
    """
    from crane_advisor.core.errors import InputError
    from crane_advisor.crane_spec.loading import load_spec
    from crane_advisor.statics.crane import Crane

    spec = load_spec(spec_file)
    try:
        return Crane.from_spec(spec, config)
    except InputError as error:
        raise InputError(f"--config: {error}") from None


def on_slope(crane: "Crane", slope: str | None, toward: str | None) -> "Crane":
    """``crane`` standing on the slope of the ``--slope`` and ``--slope-toward`` options.

    Parameters
    ----------
    crane : Crane
        The crane, level.
    slope : str or None
        ``--slope``: deg, an angle with a unit, or a grade in percent (None: level).
    toward : str or None
        ``--slope-toward``: the fall line, deg or with a unit (None: the least favourable).

    Returns
    -------
    Crane

    Raises
    ------
    InputError
        Naming the option: a value that is not a finite angle, a slope that is negative or
        steeper than 10 deg, a fall line outside [-360, 360] deg, or ``--slope-toward``
        without ``--slope``.
    """
    from crane_advisor.core.errors import InputError
    from crane_advisor.core.units import inclination_deg
    from crane_advisor.statics.slope import Slope

    if slope is None:
        if toward is not None:
            raise InputError("--slope-toward: give --slope too (how far out of level the crane stands)")
        return crane
    return crane.with_slope(Slope(inclination_deg(slope.strip(), "--slope"),
                                  optional_quantity(toward, "deg", "--slope-toward")))


def console() -> Console:
    """The stdout console (140 columns when not a terminal, so piped tables do not wrap).

    Returns
    -------
    rich.console.Console
    """
    return Console(width=None if sys.stdout.isatty() else 140, highlight=False)


#: Set by the global ``--quiet``: progress, status and "wrote" lines are not printed
#: (warnings and errors still are).
QUIET = {"on": False}


def err_console() -> Console:
    """The stderr console, for progress, status and the names of files written (silent
    under ``--quiet``).

    Returns
    -------
    rich.console.Console
    """
    return Console(stderr=True, highlight=False, quiet=QUIET["on"])


def warning(message: str) -> None:
    """Print ``message`` as a warning on stderr, even under ``--quiet``.

    Parameters
    ----------
    message : str
        The warning, without the ``warning:`` prefix.
    """
    Console(stderr=True, highlight=False).print(f"warning: {message}", markup=False)


@contextmanager
def named_option(field: str, option: str | None) -> Iterator[None]:
    """A library refusal made in the block that names ``field`` (its message starts with
    ``"load: "``) names the option that set it instead (``"--load: "``).

    Parameters
    ----------
    field : str
        The name the library's messages start with.
    option : str or None
        The option; None (the option was not given: the value is a default) leaves the
        message as it is.

    Yields
    ------
    None
        The block.
    """
    from crane_advisor.core.errors import InputError

    try:
        yield
    except InputError as error:
        name, sep, rest = str(error).partition(": ")
        if option is None or not sep or name != field:
            raise
        raise InputError(f"{option}: {rest}") from None


def written(path: Path) -> None:
    """Name a file the command wrote (``path``) on stderr, so stdout stays the result, and
    the folder made for it if there was none (:func:`~crane_advisor.core.files.folder_made_for`).

    Parameters
    ----------
    path : Path
        The file written.
    """
    from crane_advisor.core.files import folder_made_for

    made = folder_made_for(path)
    if made is not None and not os.path.relpath(made).startswith(".."):
        made = Path(os.path.relpath(made))  # as the user wrote it, most likely
    err_console().print(f"wrote {path}" + ("" if made is None else f" (made the folder {made}, which did not exist)"),
                        markup=False)


def print_json(data: object) -> None:
    """Print ``data`` as indented JSON; NaN or infinity is a bug and raises.

    Parameters
    ----------
    data : object
        Plain data.
    """
    typer.echo(json.dumps(data, indent=2, allow_nan=False))


def quantity(text: str, unit: str, what: str) -> float:
    """A CLI quantity as a float in ``unit``: a bare number in ``unit``, or text with a
    unit (``"39 ft"``). Raises :class:`~crane_advisor.core.errors.InputError` naming ``what``.

    Parameters
    ----------
    text : str
        The option's value.
    unit : str
        The unit of a bare number, and of the result.
    what : str
        The option, for the message.

    Returns
    -------
    float
    """
    from crane_advisor.core.units import to_unit

    try:
        number: object = float(text.strip())
    except ValueError:
        number = text
    return to_unit(number, unit, what)


def optional_quantity(text: str | None, unit: str, what: str) -> float | None:
    """:func:`quantity` of ``text`` in ``unit`` (errors naming ``what``), or None for an
    option that was not given.

    Parameters
    ----------
    text : str or None
        The option's value (None: not given).
    unit : str
        The unit of a bare number, and of the result.
    what : str
        The option, for the message.

    Returns
    -------
    float or None
    """
    return None if text is None else quantity(text, unit, what)


def typed_load(load: str | None) -> str | None:
    """The ``--load`` as the user typed it, its runs of whitespace one space (None: not given,
    the chart's rated load).

    Parameters
    ----------
    load : str or None
        The option as given.

    Returns
    -------
    str or None

    Examples
    --------
    >>> typed_load("  2   lb "), typed_load(None)
    ('2 lb', None)
    """
    return None if load is None else " ".join(load.split())


def load_label(load: str | None, kg: float) -> str:
    """The hanging load as given and as understood: ``"2 lb = 0.9072 kg"`` for a ``--load``
    given in a unit other than kg, ``"0.9072 kg"`` otherwise (a bare number, kg, or the
    chart's rated load when ``load`` is None).

    Parameters
    ----------
    load : str or None
        The ``--load`` option as given (read already: it was accepted).
    kg : float
        The load as understood, kg.

    Returns
    -------
    str

    Examples
    --------
    >>> load_label("2 lb", 0.90718474), load_label("0.5", 0.5), load_label(None, 0.4)
    ('2 lb = 0.9072 kg', '0.5 kg', '0.4 kg')
    """
    from crane_advisor.core.units import parse_quantity

    understood = f"{kg:.4g} kg"
    text = typed_load(load)
    if text is None:
        return understood
    _, factors = parse_quantity(text)
    return understood if factors in ([], [("kg", 1)]) else f"{text} = {understood}"


def check_plot(path: Path, inputs: Iterable[str | os.PathLike[str] | None], what: str) -> Path:
    """Check a figure file before any work: a suffix :func:`~crane_advisor.report.plots.save_figure`
    knows (.png, .pdf, .svg), and :func:`~crane_advisor.core.files.check_output`.

    Parameters
    ----------
    path : Path
        The figure file to write.
    inputs : iterable of str, path-like or None
        The files the command reads, which ``path`` must not be.
    what : str
        The option, e.g. ``"--plot"``, that error messages start with.

    Returns
    -------
    Path
        The file that will be written (symlinks followed).

    Raises
    ------
    InputError
        For another suffix, or what :func:`~crane_advisor.core.files.check_output` refuses.
    """
    from crane_advisor.core.errors import InputError
    from crane_advisor.core.files import check_output
    from crane_advisor.report.plots import FORMATS

    if path.suffix.lower().lstrip(".") not in FORMATS:
        names = [f".{f}" for f in FORMATS]
        raise InputError(f"{what}: the plot file must end in {', '.join(names[:-1])} or {names[-1]}, got {path.name!r}")
    return check_output(path, inputs, what)


def cache_folder(no_cache: bool, cache_dir: Path | None) -> Path | None:
    """The result cache's folder of ``--no-cache`` and ``--cache-dir``: None for no cache.

    Parameters
    ----------
    no_cache : bool
        ``--no-cache``.
    cache_dir : Path or None
        ``--cache-dir`` (None: the user's cache folder).

    Returns
    -------
    Path or None
    """
    from crane_advisor.core.user_cache import default_cache_dir

    return None if no_cache else (cache_dir or default_cache_dir())


def cache_inputs(folder: Path | None) -> list[Path]:
    """The files of the result cache in ``folder``, which no output may overwrite.

    Parameters
    ----------
    folder : Path or None
        The cache's folder (None: no cache, no files).

    Returns
    -------
    list of Path
    """
    if folder is None:
        return []
    try:
        return [p for p in folder.iterdir() if p.is_file()]
    except OSError:  # no cache yet (or unusable: the run says so)
        return []
