"""``envelope`` and ``report``: the dynamic safe-speed sweep and the advisory PDF.

``envelope`` takes several specs (and ``--all-configs``) into one table, a fleet: its
rows then start with the crane and the configuration. Both commands run their
simulations on a dask.distributed cluster with ``--scheduler``."""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from crane_advisor.cli.options import (
    ActualRopeOpt,
    CacheDirOpt,
    ConfigOpt,
    DlOpt,
    JobsOpt,
    JsonOpt,
    NoCacheOpt,
    ShaperTypeOpt,
    SlopeOpt,
    SlopeTowardOpt,
    SpecArg,
    UncalibratedOpt,
    UnitsOpt,
    cache_folder,
    cache_inputs,
    console,
    err_console,
    load_crane,
    on_slope,
    print_json,
    quantity,
    warning,
    written,
)
from crane_advisor.core.formatting import Units
from crane_advisor.engines import Engine

if TYPE_CHECKING:
    from rich.table import Table

    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.envelope import Envelope, EnvelopeSettings, ScanResult
    from crane_advisor.statics.crane import Crane

__all__ = ["envelope", "report"]

EngineOpt = Annotated[Engine, typer.Option("--engine", help="pybullet (the answer), pendulum (fast first pass) or mujoco (a check on the answer; optional extra).")]
#: The files ``--plots`` writes per figure.
PLOT_SUFFIXES = (".png", ".pdf")
SpecsArg = Annotated[
    list[Path],
    typer.Argument(help="Crane spec YAML files (see crane_specs/); several make one fleet table.", show_default=False,
                   metavar="SPEC..."),
]
AllConfigsOpt = Annotated[bool, typer.Option("--all-configs", help="Sweep every configuration of each spec (one fleet table, with crane and configuration columns).")]
SchedulerOpt = Annotated[
    str | None,
    typer.Option("--scheduler", help="Run the simulations on a dask.distributed cluster: a scheduler's address (tcp://host:8786), or 'local' for a local cluster of --jobs single-thread workers (optional extra: pip install 'crane-advisor[dask]').", metavar="ADDRESS"),
]
BoomLengthsOpt = Annotated[
    list[str] | None,
    typer.Option("--boom-length", help="Restrict to this boom length (m or unit); repeat for several.", metavar="L"),
]


def envelope(
    spec_files: SpecsArg,
    boom_length: BoomLengthsOpt = None,
    engine: EngineOpt = Engine.PYBULLET,
    jobs: JobsOpt = None,
    load_fraction: Annotated[float | None, typer.Option("--load-fraction", help="Load as a fraction of the tipping load (default: the rated load).", metavar="F")] = None,
    speed_fractions: Annotated[str, typer.Option("--speed-fractions", help="Failure-map speeds, fractions of the max slew speed.", metavar="F,F,...")] = "0.5,0.75,1",
    resolution: Annotated[float, typer.Option("--resolution", help="Safe-speed resolution, fraction of the max slew speed.", metavar="F")] = 0.005,
    scan_step: Annotated[float, typer.Option("--scan-step", help="Scan step, fraction of the max slew speed.", metavar="F")] = 0.05,
    fine_band: Annotated[int, typer.Option("--fine-band", help="Scan steps below the first failure walked again at half the step (0: none).", metavar="N")] = 2,
    scan_limit: Annotated[float, typer.Option("--scan-limit", help="Scan up to this multiple of the max slew speed.", metavar="X")] = 2.0,
    shaper: ShaperTypeOpt = None,
    dl: DlOpt = None,
    no_cache: NoCacheOpt = False,
    cache_dir: CacheDirOpt = None,
    as_json: JsonOpt = False,
    csv_file: Annotated[Path | None, typer.Option("--csv", help="Write one row per chart cell as CSV.", metavar="PATH")] = None,
    plots: Annotated[Path | None, typer.Option("--plots", help="Write the seed's Fig. 3a, 4 and 7 as PNG and PDF into this folder.", metavar="DIR")] = None,
    units: UnitsOpt = Units.SI,
    config: ConfigOpt = None,
    all_configs: AllConfigsOpt = False,
    scheduler: SchedulerOpt = None,
    no_early_stop: Annotated[bool, typer.Option("--no-early-stop", help="Simulate every scanned slew to its end (the same results, slower; by default a slew ends once a bound proves its verdict for the rest).")] = False,
    rope: ActualRopeOpt = None,
    reserve: Annotated[float | None, typer.Option("--reserve", help="Scan with the advice's criterion: a speed is safe only when the stability margin keeps this fraction of the static margin (no pad lifts off), as report and lift use (0.25). Default: the seed's criterion, no tip-over (a lift-off is allowed: not advice).", metavar="F")] = None,
    slope: SlopeOpt = None,
    slope_toward: SlopeTowardOpt = None,
    no_screen: Annotated[bool, typer.Option("--no-screen", help="Run every scanned slew on --engine (the same rows, slower). By default the reduced-order engine screens each scan and --engine runs only the slews that decide it: the bracket around each threshold, the failure map and every speed the screen finds near failure; a contradicted cell is rescanned on --engine alone.")] = False,
) -> None:
    """Dynamic safe-speed envelope: for every chart cell at its rated load, the failure
    map (unshaped 90 deg slews at fractions of max speed) and the maximum safe slew speed
    without and with shaping - the largest speed with every scanned speed below it safe.
    Several specs (or --all-configs) make one fleet table.

    With --slope every crane stands that far out of level: the cells are rated as chart
    rates them on the slope, and every engine tilts gravity toward the fall line
    (--slope-toward, or out across the tipping line each slew comes closest to on level
    ground).
    """
    from crane_advisor.core.errors import CraneAdvisorError, InputError
    from crane_advisor.core.files import check_output, check_output_dir, output_errors, write_atomic
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.report.envelope_plots import envelope_figures
    from crane_advisor.report.plots import save_figure
    from crane_advisor.shapers import ShaperType, shaper_params
    from crane_advisor.statics.chart import load_chart

    fleet = len(spec_files) > 1 or all_configs
    if all_configs and config is not None:
        raise InputError("--all-configs: sweeps every configuration; leave out --config")
    if plots is not None and fleet:
        raise InputError("--plots: the figures are of one crane: give one spec and no --all-configs")
    _check_scheduler(scheduler, jobs)
    inputs = _inputs(spec_files, no_cache, cache_dir)
    if csv_file is not None:
        check_output(csv_file, inputs, "--csv")
    if plots is not None:
        check_output_dir(plots, inputs, "--plots", PLOT_SUFFIXES)
    shaper_type = shaper or ShaperType.MUMZV
    sweeps = []
    for path, crane in _cranes(spec_files, config, all_configs):
        crane = on_slope(_with_rope(crane, rope), slope, slope_toward)
        try:
            settings = _settings(
                crane, boom_length, engine=engine, load_fraction=load_fraction,
                speed_fractions=_fractions(speed_fractions), scan_step=scan_step, resolution=resolution,
                fine_band=fine_band, scan_limit=scan_limit, shaper=shaper_type, shaper_params=tuple(shaper_params(shaper_type, dl=dl).items()),
                early_stop=not no_early_stop, reserve=reserve, screen=not no_screen,
            )
        except CraneAdvisorError as error:
            raise (type(error)(f"{path}: {error}") if fleet else error) from None
        sweeps.append((path, crane, settings))
    results = _run_envelopes([(c, s) for _, c, s in sweeps], jobs, no_cache, cache_dir, scheduler)
    entries = [(path, crane, result) for (path, crane, _), result in zip(sweeps, results)]
    if csv_file is not None:
        with output_errors(csv_file, "--csv"):
            write_atomic(csv_file, _fleet_csv(entries) if fleet else results[0].to_csv())
        written(csv_file)
    u = UnitSystem(units)
    if plots is not None:
        crane, result = sweeps[0][1], results[0]
        for name, fig in envelope_figures(load_chart(crane), result, u):
            for suffix in PLOT_SUFFIXES:
                path = Path(plots) / f"{name}{suffix}"
                check_output(path, inputs, "--plots")  # the exact file, now that its name is known
                with output_errors(path, "--plots"):
                    save_figure(fig, path)
                written(path)
    if as_json:
        print_json(_fleet_dict(entries) if fleet else results[0].to_dict())
        return
    for banner in sorted({b for _, crane, _ in entries if (b := crane.provenance.kind.banner) is not None}):
        console().print(banner, style="bold", markup=False, highlight=False)
    _print_envelopes([(crane.configuration_name, result) for _, crane, result in entries], u, fleet)


def report(
    spec_file: SpecArg,
    output: Annotated[Path, typer.Option("-o", "--output", help="PDF file to write (atomically).", show_default=False, metavar="PATH")],
    units: UnitsOpt = Units.SI,
    boom_length: Annotated[list[str] | None, typer.Option("--boom-length", help="Simulate only this boom length (m or unit); repeat for several. The static chart always shows all.", metavar="L")] = None,
    engine: EngineOpt = Engine.PYBULLET,
    jobs: JobsOpt = None,
    no_cache: NoCacheOpt = False,
    cache_dir: CacheDirOpt = None,
    date: Annotated[str | None, typer.Option("--date", help="Date printed in the advisory, YYYY-MM-DD (default: today). Same inputs and date: the same PDF, byte for byte.", metavar="YYYY-MM-DD")] = None,
    config: ConfigOpt = None,
    scheduler: SchedulerOpt = None,
    rope: ActualRopeOpt = None,
    uncalibrated: UncalibratedOpt = False,
) -> None:
    """Operator advisory PDF: static load chart, max safe slew speed per configuration
    without and with shaping (deg/s and rpm), failure map and dynamic-limit figures,
    shaper card, an automated unshaped vs shaped 90 deg comparison, and the model's
    assumptions and limits. Uses the envelope cache: after an `envelope` run with the
    same engine it takes seconds.
    """
    from pypdf import PdfReader

    from crane_advisor.core.files import check_output, output_errors, write_atomic
    from crane_advisor.lift.check import check_provenance
    from crane_advisor.report.advisory import advisory_settings, build_advisory, parse_date
    from crane_advisor.report.pdf import render_report

    _check_scheduler(scheduler, jobs)
    check_output(output, _inputs([spec_file], no_cache, cache_dir), "-o")
    crane = _with_rope(load_crane(spec_file, config), rope)
    check_provenance(crane, uncalibrated)
    when = parse_date(date)
    lengths = [quantity(b, "m", "--boom-length") for b in boom_length] if boom_length else None
    settings = advisory_settings(crane, engine, lengths)
    result = _run_envelopes([(crane, settings)], jobs, no_cache, cache_dir, scheduler)[0]
    err = err_console()
    advisory = build_advisory(spec_file, engine=engine, config=config, boom_lengths=lengths, date=when,
                              envelope=result, status=lambda message: err.print(message, markup=False),
                              rope_m=crane.rope_length if rope is not None else None, uncalibrated=uncalibrated)
    err.print("drawing the figures and laying out the PDF", markup=False)
    pdf = render_report(advisory, units)
    with output_errors(output, "-o"):
        write_atomic(output, pdf)
    pages = len(PdfReader(io.BytesIO(pdf)).pages)
    err.print(f"wrote {output} ({pages} pages, {len(pdf) / 1024:.0f} KiB)", markup=False)


def _with_rope(crane: "Crane", rope: str | None) -> "Crane":
    """``crane`` with the rope of ``--rope`` (unchanged without one)."""
    return crane if rope is None else crane.with_rope(quantity(rope, "m", "--rope"), "--rope")


def _check_scheduler(scheduler: str | None, jobs: int | None) -> None:
    """Refuse an unusable --jobs (below 1) or --scheduler (no dask extra, --jobs with an
    address) before any work."""
    from crane_advisor.core.errors import InputError

    if jobs is not None and jobs < 1:  # 0 is not "all cores": the default is
        raise InputError(f"--jobs: must be at least 1, got {jobs}")
    if scheduler is not None:
        from crane_advisor.envelope.cluster import check_scheduler

        check_scheduler(scheduler, jobs, prefix="--")


def _inputs(spec_files: list[Path], no_cache: bool, cache_dir: Path | None) -> list[Path]:
    """What an output must not overwrite: the specs and the files of the result cache."""
    return [*spec_files, *cache_inputs(cache_folder(no_cache, cache_dir))]


def _cranes(spec_files: list[Path], config: str | None, all_configs: bool) -> list[tuple[Path, "Crane"]]:
    """Each spec's crane in ``config`` (or, with ``all_configs``, in each of its
    configurations), in order; with several specs an error names the spec."""
    from crane_advisor.core.errors import InputError
    from crane_advisor.crane_spec.loading import load_spec
    from crane_advisor.statics.crane import Crane

    out = []
    for path in spec_files:
        if not all_configs:
            try:
                out.append((path, load_crane(path, config)))
            except InputError as error:  # --config: not in this spec (a SpecError names the file)
                raise (InputError(f"{path}: {error}") if len(spec_files) > 1 else error) from None
            continue
        spec = load_spec(path)
        out += [(path, Crane.from_spec(spec, c.name)) for c in spec.configurations] or [(path, Crane.from_spec(spec))]
    return out


def _fractions(text: str) -> tuple[float, ...]:
    from crane_advisor.core.errors import InputError

    try:
        values = tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise InputError(f"--speed-fractions: expected numbers separated by commas, got {text!r}") from None
    if not values:
        raise InputError("--speed-fractions: give at least one fraction")
    return values


def _settings(crane: "Crane", boom_lengths: list[str] | None, **fields: object) -> "EnvelopeSettings":
    """Validated envelope settings; a pydantic error becomes one InputError."""
    from pydantic import ValidationError

    from crane_advisor.core.errors import InputError
    from crane_advisor.envelope import EnvelopeSettings

    lengths = tuple(crane.boom_length(quantity(b, "m", "--boom-length")) for b in boom_lengths) if boom_lengths else None
    try:
        return EnvelopeSettings(boom_lengths_m=lengths, **fields)  # type: ignore[arg-type]
    except ValidationError as error:
        raise InputError("; ".join(e["msg"].removeprefix("Value error, ") for e in error.errors())) from None


def _run_envelopes(sweeps: list[tuple["Crane", "EnvelopeSettings"]], jobs: int | None, no_cache: bool,
                   cache_dir: Path | None, scheduler: str | None) -> list["Envelope"]:
    """compute_envelope (compute_envelopes for several sweeps) with a rich progress bar
    on stderr; Ctrl-C keeps what finished, says how to resume and exits 130."""
    from rich.progress import (
        BarColumn,
        Progress,
        TaskProgressColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from crane_advisor.envelope import compute_envelope, compute_envelopes

    cache = cache_folder(no_cache, cache_dir)
    err = err_console()
    warnings: list[str] = []  # cache problems, said once the progress bar is gone
    with Progress(TextColumn("sweep"), BarColumn(), TaskProgressColumn(), TimeElapsedColumn(),
                  TextColumn("eta"), TimeRemainingColumn(), console=err, transient=True,
                  disable=not err.is_terminal) as bar:  # in a pipe: no bar, and no blank line
        task = bar.add_task("sweep", total=None)
        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        try:
            if len(sweeps) == 1:
                results = [compute_envelope(*sweeps[0], jobs=jobs, cache_dir=cache, progress=progress,
                                            warn=warnings.append, scheduler=scheduler)]
            else:
                results = compute_envelopes(sweeps, jobs=jobs, cache_dir=cache, progress=progress,
                                            warn=warnings.append, scheduler=scheduler)
        except KeyboardInterrupt:
            interrupted = True
        else:
            interrupted = False
    if interrupted:  # after the bar is gone, so the message is not drawn over
        if cache:
            message = f"interrupted: finished simulations are kept in {cache}; run the same command again to resume"
        else:
            message = "interrupted: nothing was kept (--no-cache); run the command without --no-cache to be able to resume"
        typer.echo(message, err=True)
        raise typer.Exit(130)
    for message in warnings:
        warning(message)
    run, cached, repeated, early = (sum(getattr(r, name) for r in results)
                                    for name in ("simulations", "cached", "repeated", "ended_early"))
    source = f"{cached} from the cache ({cache})" if cache else "no cache (--no-cache)"
    where = "" if scheduler is None else f" on {'a local cluster' if scheduler == 'local' else scheduler}"
    ended = f"; {early} scanned slews ended once their verdict was decided" if early else ""
    err.print(f"{run} simulations run{where}, {source}, {repeated} repeated within this run{ended}", highlight=False)
    screen = [r for r in results if r.settings.screen_engine is not None]
    if screen:
        engines = ", ".join(sorted({r.settings.engine.value for r in screen}))
        reference, screened, misses = (sum(getattr(r, name) for r in screen)
                                       for name in ("reference_slews", "screen_slews", "screen_misses"))
        err.print(f"screened: {screened} reduced-order slews, {reference} {engines} slews (every number shown is"
                  f" one), {misses} screen {'miss' if misses == 1 else 'misses'} (rescanned on {engines} alone)",
                  highlight=False)
    return results


def _fleet_dict(entries: list[tuple[Path, "Crane", "Envelope"]]) -> dict:
    """A fleet as plain data: each crane (its spec, configuration, digest, settings), and
    one list of rows, each starting with its crane and configuration."""
    cranes, rows = [], []
    for path, crane, result in entries:
        data = result.to_dict()
        rows += [{"crane": result.crane, "configuration": crane.configuration_name, **row} for row in data.pop("rows")]
        cranes.append({"crane": data.pop("crane"), "configuration": crane.configuration_name, "spec": str(path), **data})
    return {"cranes": cranes, "rows": rows}


def _fleet_csv(entries: list[tuple[Path, "Crane", "Envelope"]]) -> str:
    """One CSV of the fleet: the envelope's columns after crane and configuration."""
    import csv

    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    for n, (_, crane, result) in enumerate(entries):
        header, *rows = csv.reader(io.StringIO(result.to_csv()))
        if n == 0:
            writer.writerow(["crane", "configuration", *header])
        writer.writerows([result.crane, crane.configuration_name or "", *row] for row in rows)
    return out.getvalue()


def _print_envelopes(entries: list[tuple[str | None, "Envelope"]], u: "UnitSystem", fleet: bool) -> None:
    """The speed table (one for the fleet, with crane and configuration columns) and each
    envelope's failure map; ``entries`` are (configuration name, envelope)."""
    from rich.table import Table

    from crane_advisor.core.formatting import fmt_length, fmt_mass
    from crane_advisor.envelope.settings import ENGINE_ALLOWANCE

    out = console()
    first = entries[0][1]
    settings = first.settings
    slew = (f"maximum safe slew speed for a {settings.end_deg - settings.start_deg:g} deg slew"
            f" ({settings.start_deg:g} -> {settings.end_deg:g} deg), engine {settings.engine}")
    criterion = ("did not tip (the seed's criterion: a side may have lifted; not advice)" if settings.reserve is None
                 else f"kept the {100 * settings.reserve:g} % stability reserve + {100 * ENGINE_ALLOWANCE:g} % for the"
                 " disagreement between engines, with no lift-off and the boom's side load within its limit (the"
                 " advice's criterion)")
    scan = f"max safe speed: every scanned speed up to it {criterion} ({settings.scan_words}"
    if first.slope is not None:
        slew += f", on {first.slope['statement']} ({_FALL_LINE})"
    if fleet:
        table = Table(title=f"{len(entries)} cranes and configurations: {slew}",
                      caption=f"{scan} of each crane's max); '>=' = safe up to the scan limit, {settings.scan_limit:g} x the max."
                      " Limited by: the outcome of the slowest failed slew above it. Swing and time at that speed.")
        table.add_column("crane")
        table.add_column("configuration")
    else:
        limit = settings.scan_limit * first.max_speed_deg_s
        table = Table(title=f"{first.crane}: {slew}",
                      caption=f"{scan} of the {first.max_speed_deg_s:.1f} deg/s max);"
                      f" '>=' = safe up to the scan limit {limit:.1f} deg/s. Limited by: the outcome of the slowest"
                      " failed slew above it. Swing and time at that speed.")
    for col in (f"boom ({u.length_unit})", f"radius ({u.length_unit})", f"load ({u.mass_unit})",
                "unshaped max (deg/s | rpm)", "shaped max (deg/s | rpm)", "limited by U | S", "peak swing U | S (deg)",
                "90 deg time U | S (s)", "time change"):
        table.add_column(col, justify="right")
    for configuration, result in entries:
        lead = [result.crane, configuration or "-"] if fleet else []
        for n, row in enumerate(result.rows):
            head = [*lead, fmt_length(row.boom_length_m, u), fmt_length(row.radius_m, u)]
            last = fleet and n == len(result.rows) - 1  # a rule under each crane of a fleet
            if row.unshaped is None or row.shaped is None:
                table.add_row(*head, "-", row.note or "", "", "", "", "", "", end_section=last)
                continue
            unshaped, shaped = row.unshaped, row.shaped
            change = row.completion_time_reduction
            table.add_row(*head, fmt_mass(row.load_kg, u), _speed(unshaped), _speed(shaped),
                          f"{_limited_by(unshaped)} |\n{_limited_by(shaped)}",  # one outcome a line
                          _pair(unshaped.peak_swing_deg, shaped.peak_swing_deg, "{:.1f}"),
                          _pair(unshaped.completion_time_s, shaped.completion_time_s, "{:.2f}"),
                          "-" if change is None else f"{-100 * change:+.0f} %", end_section=last)
    out.print(table)
    for configuration, result in entries:
        name = f"{result.crane}, {configuration}" if configuration else result.crane
        out.print(_failure_grid(result, u, f"Failure map of {name}" if fleet else "Failure map"))


#: How the engines tilt gravity on a slope, in the envelope's title.
_FALL_LINE = ("gravity tilted toward the fall line given, or out across the tipping line each slew comes closest to"
              " on level ground")


def _failure_grid(result: "Envelope", u: "UnitSystem", title: str) -> "Table":
    from rich.table import Table
    from rich.text import Text

    from crane_advisor.core.formatting import fmt_length
    from crane_advisor.report import outcome_style

    fractions = [f"{f:g}" for f in result.settings.speed_fractions]
    grid = Table(title=f"{title}: outcome of the unshaped slews at the rated load, per fraction of max slew speed",
                 caption="Only tipped is a tip-over; every outcome but ok is a failure, none of them safe.")
    grid.add_column(f"radius ({u.length_unit})", justify="right")
    lengths = sorted({r.boom_length_m for r in result.rows})
    for length in lengths:
        grid.add_column(f"boom {fmt_length(length, u)}", justify="center")
    for radius in sorted({r.radius_m for r in result.rows}):
        cells: list[Text | str] = []
        for length in lengths:
            found = next((r for r in result.rows if r.radius_m == radius and r.boom_length_m == length), None)
            if found is None or found.failure_map is None:
                cells.append("")
                continue
            points = found.failure_map
            cell = Text()
            for k, f in enumerate(fractions):
                outcome = points[f].outcome
                cell.append(("" if k == 0 else " ") + f"{100 * float(f):g}%:")
                cell.append(outcome.value, style=outcome_style.rich_style(outcome))
            cells.append(cell)
        grid.add_row(fmt_length(radius, u), *cells)
    return grid


def _speed(scan: "ScanResult") -> str:
    mark = ">=" if scan.scan_limited else ""
    return f"{mark}{scan.max_safe_speed_deg_s:.1f} | {scan.max_safe_speed_rpm:.2f}"


def _limited_by(scan: "ScanResult") -> str:
    """What set a scan's max safe speed: the outcome's name, or the scan limit."""
    if scan.limited_by is None:
        return "scan limit" if scan.scan_limited else "-"
    return scan.limited_by.value


def _pair(a: float | None, b: float | None, fmt: str) -> str:
    return f"{'-' if a is None else fmt.format(a)} | {'-' if b is None else fmt.format(b)}"
