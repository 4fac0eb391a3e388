"""``lift``: the check of one planned lift, its lift plan and the operator's cab card."""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from crane_advisor.cli.options import (
    CacheDirOpt,
    ConfigOpt,
    JsonOpt,
    NoCacheOpt,
    SlopeOpt,
    SlopeTowardOpt,
    UncalibratedOpt,
    UnitsOpt,
    cache_folder,
    cache_inputs,
    console,
    err_console,
    load_crane,
    on_slope,
    optional_quantity,
    print_json,
    quantity,
    warning,
    written,
)
from crane_advisor.core.formatting import Units
from crane_advisor.dynamics.outcome import DEFAULT_RESERVE
from crane_advisor.engines import Engine

if TYPE_CHECKING:
    from crane_advisor.cli.lift_file import FileLift
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.lift.outcome import Lift, SpeedLimits
    from crane_advisor.lift.plan_check import PlanChecks
    from crane_advisor.lift.request import LiftRequest
    from crane_advisor.statics.crane import Crane

__all__ = ["lift", "NOT_PERMITTED_EXIT"]

#: Exit code of a lift that is not permitted (2 is bad input).
NOT_PERMITTED_EXIT = 3

LiftArg = Annotated[Path | None, typer.Argument(
    help="Crane spec YAML file (see crane_specs/), or a lift file (see examples/lifts/; lift --init writes one).",
    show_default=False, metavar="SPEC|LIFT")]
EngineOpt = Annotated[Engine, typer.Option("--engine", help="pybullet (the answer), pendulum (fast first pass) or mujoco (a check on the answer; optional extra).")]


def lift(
    spec_file: LiftArg = None,
    boom_length: Annotated[str | None, typer.Option("--boom-length", help="Boom length (m, or with a unit). Required with a crane spec.", metavar="L")] = None,
    radius: Annotated[str | None, typer.Option("--radius", help="Working radius, slew axis to hoist line (m, or with a unit); with a lift file, the pick's and the set's. Required with a crane spec.", metavar="R")] = None,
    load: Annotated[str | None, typer.Option("--load", help="The payload (kg, or with a unit such as '12 t', '26000 lb'); rigging and hook block are added. Required with a crane spec.", metavar="M")] = None,
    rigging: Annotated[str | None, typer.Option("--rigging", help="Slings, spreader and other rigging below the hook (kg, or with a unit). [default: 0]", metavar="M")] = None,
    rope: Annotated[str | None, typer.Option("--rope", help="Actual rope length, boom-tip sheave to the load's centre of mass (m or unit; default: the spec's).", metavar="L")] = None,
    hoist_to: Annotated[str | None, typer.Option("--hoist-to", help="The rope at the end of a hoist during the lift (m or unit): where to re-set the shaper on the way, and the load's clearance at the end.", metavar="L")] = None,
    start: Annotated[str | None, typer.Option("--from", help="Slew sector start: deg, or with a unit (0 = boom over the front); with a lift file, the pick's slew. [default: 90]", metavar="ANGLE")] = None,
    end: Annotated[str | None, typer.Option("--to", help="Slew sector end: deg, or with a unit; with a lift file, the set's slew. [default: 180]", metavar="ANGLE")] = None,
    wind: Annotated[str | None, typer.Option("--wind", help="The 3-second gust at boom-tip height, the chart's basis, e.g. '9 m/s', '32 km/h' (default: still air).", metavar="V")] = None,
    wind_mean: Annotated[str | None, typer.Option("--wind-mean", help="Instead: the 10-minute mean wind at 10 m (anemometer, forecast, Beaufort); turned into the gust at the tip and at the load by the makers' profile V(z) = [(z/10 m)^0.14 + 0.4] v.", metavar="V")] = None,
    sail_area: Annotated[str | None, typer.Option("--sail-area", help="The load's projected area facing the wind (m^2, or with a unit; default: the chart's 1.2 m^2/t of wind resistance area).", metavar="A")] = None,
    drag: Annotated[float | None, typer.Option("--cw", help="Drag coefficient c_w of the load. [default: 1.2]", metavar="CW")] = None,
    mat: Annotated[str | None, typer.Option("--mat", help="Outrigger mat under each pad, e.g. '1.2 m x 1.2 m' or '4 ft x 6 ft'.", metavar="W x L")] = None,
    soil: Annotated[str | None, typer.Option("--soil", help="Allowable ground pressure ('200 kPa') or a soil class: soft-clay, firm-clay, stiff-clay, hard-clay, loose-sand, compact-sand, loose-gravel, medium-gravel, dense-gravel.", metavar="P|CLASS")] = None,
    reserve: Annotated[float, typer.Option("--reserve", help="Stability reserve of the advice: the dynamic margin keeps at least this fraction of the static margin.", metavar="F")] = DEFAULT_RESERVE,
    engine: EngineOpt = Engine.PYBULLET,
    units: UnitsOpt = Units.SI,
    as_json: JsonOpt = False,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="Write the lift plan PDF (static and dynamic results, assumptions, sign-off).", metavar="PLAN.pdf")] = None,
    card: Annotated[Path | None, typer.Option("--card", help="Write the one-page cab card PDF for the operator.", metavar="CARD.pdf")] = None,
    drawings: Annotated[Path | None, typer.Option("--drawings", help="Write the lift drawings into this folder: plan.png/.svg (footprint, mats, slew sector, exclusion zone) and elevation.png/.svg (boom, rope, load, heights), to scale.", metavar="DIR")] = None,
    date: Annotated[str | None, typer.Option("--date", help="Date printed on the PDFs, YYYY-MM-DD (default: today).", metavar="YYYY-MM-DD")] = None,
    config: ConfigOpt = None,
    interpolate: Annotated[bool, typer.Option("--interpolate", help="Also show each chart's rating interpolated between listed radii and boom lengths, labelled (only where the manufacturer permits it, e.g. through the LMI). The decision uses the trade's rule either way: the smallest bracketing listed rating.")] = False,
    uncalibrated: UncalibratedOpt = False,
    slope: SlopeOpt = None,
    slope_toward: SlopeTowardOpt = None,
    init: Annotated[Path | None, typer.Option("--init", help="Write a commented lift-file template to PATH (never over a file): for the SPEC given, or the LTM 1050-3.1.", metavar="PATH")] = None,
    no_cache: NoCacheOpt = False,
    cache_dir: CacheDirOpt = None,
) -> None:
    """Check one planned lift: the gross load against the chart, the pad loads and mat
    pressures over the slew sector, the wind limit for this load, and the highest slew
    speed with and without the shaper at which no pad lifts off and the stability reserve
    is kept. The rating is the maker's chart read by the trade's rule: between listed radii
    or boom lengths, the smallest bracketing listed rating (a boom extended between listed
    lengths is rated so). Exit code 0 when the lift is permitted, 3 when it is not (every
    reason is listed), 2 for bad input or an uncalibrated spec without --uncalibrated. With
    --slope beyond the spec's level tolerance the lift is rated from the slope's chart.

    The first argument may be a lift file instead (YAML: job, crane spec and configuration,
    pick and set, load, rigging, reeving, obstacles, ground, wind; `lift --init PATH` writes
    a template): the check then covers the path from the pick to the set, the clearances to
    every obstacle, the slings and the reeving; every option given overrides the file.
    """
    from crane_advisor.core.errors import InputError
    from crane_advisor.core.files import check_output, check_output_dir, output_errors, write_atomic
    from crane_advisor.core.formatting import UnitSystem
    from crane_advisor.lift.plan_check import lift_checks, with_plan
    from crane_advisor.report.advisory import parse_date

    if init is not None:
        from crane_advisor.cli.lift_file import write_template

        write_template(init, spec_file, config)
        return
    if spec_file is None:
        raise InputError("SPEC: give a crane spec (with --boom-length, --radius and --load) or a lift file"
                         " (lift --init PATH writes a template)")
    cache = cache_folder(no_cache, cache_dir)
    inputs = [spec_file, *cache_inputs(cache)]
    for path, what in ((output, "-o"), (card, "--card")):
        if path is not None:
            check_output(path, inputs, what)
    if drawings is not None:
        check_output_dir(drawings, inputs, "--drawings", (".png", ".svg"))
    if output is not None and card is not None and output.resolve() == card.resolve():
        raise InputError("--card: must be another file than -o")
    given = {"--boom-length": boom_length, "--radius": radius, "--load": load, "--rigging": rigging, "--rope": rope,
             "--from": start, "--to": end, "--wind": wind, "--wind-mean": wind_mean, "--sail-area": sail_area,
             "--cw": None if drag is None else repr(drag), "--mat": mat, "--soil": soil, "--config": config,
             "--date": date, "--slope": slope, "--slope-toward": slope_toward}
    settings = {"reserve": reserve, "engine": engine, "interpolate": interpolate, "hoist_to_m":
                optional_quantity(hoist_to, "m", "--hoist-to")}
    with _cells_kept(cache):  # the model's chart cells from the result cache: a rerun rates no cell again
        when = parse_date(date)  # --date (default today; a lift file's job.date below)
        data = _lift_file_data(spec_file)
        if data is None:
            crane = on_slope(load_crane(spec_file, config), slope, slope_toward)
            request = _spec_request(given, uncalibrated=uncalibrated, **settings)
            load_given = load
            from_file = None
        else:
            from crane_advisor.cli.lift_file import file_lift

            from_file = file_lift(spec_file, data, given)
            for path, what in ((output, "-o"), (card, "--card")):
                if path is not None:  # nor the spec the lift file names
                    check_output(path, [*inputs, from_file.spec_path], what)
            crane = from_file.crane
            plan = from_file.plan
            when = when if date is not None or plan.job.date is None else plan.job.date
            request = _file_request(from_file, uncalibrated=uncalibrated or plan.crane.uncalibrated, **settings)
            load_given = load if load is not None else str(data.get("load", {}).get("weight"))
        result = replace(_check(crane, request, cache), load_given=load_given)
        checks = lift_checks(result) if from_file is None else from_file.checks
        result = with_plan(result, checks)
        u = UnitSystem(units)
        file_plan, file_data = (None, None) if from_file is None else (from_file.plan, from_file.data)
        scene = None
        if output is not None or drawings is not None:
            from crane_advisor.report.lift_scene import scene_of_lift

            scene = scene_of_lift(result, file_plan)  # the plan's drawings and --drawings' files alike
        if output is not None:
            from crane_advisor.report.lift_pages import render_plan

            with output_errors(output, "-o"):
                write_atomic(output, render_plan(result, u, when, scene, plan=file_plan, checks=checks,
                                                 lift_file=file_data))
            written(output)
        if card is not None:
            from crane_advisor.report.lift_card import render_card

            with output_errors(card, "--card"):
                write_atomic(card, render_card(result, u, when))
            written(card)
        if drawings is not None and scene is not None:
            from crane_advisor.report.drawings import write_drawings

            with output_errors(drawings, "--drawings"):
                for path in write_drawings(drawings, scene, u):
                    written(drawings / path.name)  # as given, not resolved
        if as_json:
            from crane_advisor.report.plan_render import plan_json
            from crane_advisor.report.render import lift_json

            print_json({**lift_json(result), **plan_json(result, checks)})
        else:
            _print_lift(result, u)
            _print_plan(checks, u)
        if not result.permitted:
            raise typer.Exit(NOT_PERMITTED_EXIT)


@contextmanager
def _cells_kept(cache: Path | None) -> Iterator[None]:
    """Within the block, the model's chart cells come from and go to the cache at ``cache``."""
    from crane_advisor.envelope.cell_cache import CellCache
    from crane_advisor.statics.rating import cells_kept_in

    store = CellCache(cache, warn=warning)
    try:
        with cells_kept_in(store):
            yield
    finally:
        store.close()


def _lift_file_data(path: Path) -> dict[str, Any] | None:
    """The data of ``lift``'s first argument when it is a lift file, else None (a crane spec)."""
    from crane_advisor.lift.plan_loading import read_input

    data = read_input(path)
    return data if isinstance(data, dict) else None


def _spec_request(given: dict[str, str | None], **settings: Any) -> "LiftRequest":
    """The lift of a crane spec and the options (the command line of old)."""
    from crane_advisor.core.errors import InputError
    from crane_advisor.lift.request import LiftRequest
    from crane_advisor.statics.ground import parse_mat, parse_soil
    from crane_advisor.statics.wind import DRAG_COEFFICIENT

    missing = [o for o in ("--boom-length", "--radius", "--load") if given[o] is None]
    if missing:
        raise InputError(f"{missing[0]}: missing: a lift on a crane spec needs --boom-length, --radius and --load"
                         " (or give a lift file)")

    def option(name: str, unit: str, default: str | None = None) -> float:
        text = given[name] if given[name] is not None else default
        assert text is not None
        return quantity(text, unit, name)

    mat, soil, drag = given["--mat"], given["--soil"], given["--cw"]
    with _named_options():
        return LiftRequest(
            boom_length_m=option("--boom-length", "m"),
            radius_m=option("--radius", "m"),
            load_kg=option("--load", "kg"),
            rigging_kg=option("--rigging", "kg", "0"),
            rope_m=optional_quantity(given["--rope"], "m", "--rope"),
            start_deg=option("--from", "deg", "90"),
            end_deg=option("--to", "deg", "180"),
            wind_m_s=_wind(given["--wind"], "--wind"),
            wind_mean_m_s=_wind(given["--wind-mean"], "--wind-mean"),
            sail_area_m2=optional_quantity(given["--sail-area"], "m**2", "--sail-area"),
            drag_coefficient=DRAG_COEFFICIENT if drag is None else float(drag),
            mat=None if mat is None else parse_mat(mat),
            soil=None if soil is None else parse_soil(soil),
            **settings,
        )


def _file_request(lift: "FileLift", **settings: Any) -> "LiftRequest":
    """The lift of a lift file (the options laid over it): checked at the path's governing
    radius over the sector from the pick's slew to the set's."""
    from crane_advisor.core.errors import InputError
    from crane_advisor.lift.request import LiftRequest
    from crane_advisor.statics.ground import parse_mat, parse_soil

    plan = lift.plan
    assert lift.checks.path is not None

    def ground(name: str, text: str | None, parse: Any) -> Any:
        try:
            return None if text is None else parse(text)
        except InputError as error:
            raise InputError(f"ground.{name}: {str(error).partition(': ')[2]}") from None

    with _named_options():
        return LiftRequest(
            boom_length_m=plan.crane.boom_length,
            radius_m=lift.checks.path.governing_radius_m,
            load_kg=plan.load.weight,
            rigging_kg=plan.rigging.weight,
            rope_m=plan.crane.rope if plan.crane.rope is not None else lift.checks.rope_m,
            start_deg=plan.pick.slew,
            end_deg=plan.set.slew,
            wind_m_s=plan.wind.gust,
            wind_mean_m_s=plan.wind.mean,
            sail_area_m2=plan.load.sail_area,
            drag_coefficient=plan.load.drag_coefficient,
            mat=ground("mat", plan.ground.mat, parse_mat),
            soil=ground("soil", plan.ground.soil, parse_soil),
            **settings,
        )


def _print_plan(checks: "PlanChecks", u: "UnitSystem") -> None:
    """The lift file's checks as a table (a lift on the command line: whether it is critical)."""
    from rich.table import Table

    from crane_advisor.report.plan_render import plan_rows

    rows = plan_rows(checks, u)
    if checks.path is None:
        console().print(f"critical lift: {rows[0][1]}", markup=False, highlight=False)
        return
    table = Table(title="Lift file: pick to set, clearances, rigging", show_header=False)
    for label, value in rows:
        table.add_row(label, value)
    console().print(table)


#: The names a LiftRequest's messages start with, and the options that set them.
_REQUEST_OPTIONS = {"load": "--load", "rigging": "--rigging", "reserve": "--reserve", "sail area": "--sail-area",
                    "drag coefficient": "--cw", "slew": "--from/--to", "mat": "--mat", "soil": "--soil"}


@contextmanager
def _named_options() -> Iterator[None]:
    """A LiftRequest's refusal made in the block names the option (``--load``, not ``load``)."""
    from crane_advisor.core.errors import InputError

    try:
        yield
    except InputError as error:
        name, _, rest = str(error).partition(": ")
        if name in _REQUEST_OPTIONS:
            raise InputError(f"{_REQUEST_OPTIONS[name]}: {rest}") from None
        raise


def _wind(text: str | None, option: str) -> float | None:
    from crane_advisor.core.errors import InputError

    value = optional_quantity(text, "m/s", option)
    if value is not None and not (math.isfinite(value) and 0 <= value <= 100):
        raise InputError(f"{option}: must lie in 0 to 100 m/s, got {text!r}")
    return value


def _check(crane: "Crane", request: "LiftRequest", cache: Path | None) -> "Lift":
    """check_lift with a progress bar on stderr, its slews in the result cache at ``cache``
    (None: none kept); Ctrl-C exits 130."""
    from rich.progress import BarColumn, Progress, TaskProgressColumn, TextColumn, TimeElapsedColumn

    from crane_advisor.lift.check import check_lift

    err = err_console()
    warnings: list[str] = []  # cache problems, said once the progress bar is gone
    with Progress(TextColumn("slews"), BarColumn(), TaskProgressColumn(), TimeElapsedColumn(),
                  console=err, transient=True, disable=not err.is_terminal) as bar:  # in a pipe: no bar
        task = bar.add_task("slews", total=None)
        try:
            result = check_lift(crane, request,
                                progress=lambda done, total: bar.update(task, completed=done, total=total),
                                cache_dir=cache, warn=warnings.append)
        except KeyboardInterrupt:
            result = None
    for message in warnings:
        warning(message)
    if result is not None:
        return result
    typer.echo("interrupted: the lift was not checked", err=True)
    raise typer.Exit(130)


def _print_pads_360(result: "Lift", u: "UnitSystem") -> None:
    """The largest force of each pad over a full turn, with its mat's pressure."""
    from rich.table import Table

    from crane_advisor.report.pad_forces import pad_rows

    around = result.pads_360
    assert around is not None
    slope = f", on the {around.slope_deg:g} deg slope" if around.slope_deg else ""
    table = Table(title=f"Outrigger pads over a full turn (0-359 deg at rest{slope}): the largest force")
    for col in ("pad", "largest force", "at slew", "under mat, mat weight in", "ground"):
        table.add_column(col, justify="right")
    for row in pad_rows(around, u):
        table.add_row(*row)
    console().print(table)
    if around.tipping_deg:
        console().print(f"the crane tips at rest at slew angles {around.tipping_deg[0]:g} to"
                        f" {around.tipping_deg[-1]:g} deg ({len(around.tipping_deg)} of the turn's angles)",
                        markup=False, highlight=False)


def _print_lift(result: "Lift", u: "UnitSystem") -> None:
    from rich.table import Table
    from rich.text import Text

    from crane_advisor.core.display import fmt_angle, fmt_area, fmt_fixed, fmt_pressure, fmt_reaction, fmt_seconds
    from crane_advisor.core.formatting import fmt_length, fmt_mass
    from crane_advisor.lift.speeds import reserve_statement
    from crane_advisor.report import outcome_style
    from crane_advisor.report.lift_text import (
        band_text,
        ground_text,
        limit_outcome,
        limit_text,
        resets_text,
        side_load_texts,
        speed_text,
    )
    from crane_advisor.report.lift_wind import wind_text
    from crane_advisor.report.render import finding_text, gross_text, load_text, note_text, rated_text

    out = console()
    r = result.request
    crane = result.crane
    if crane.provenance.kind.banner is not None:
        out.print(crane.provenance.kind.banner, style="bold", markup=False, highlight=False)
    config = f", configuration {crane.configuration_name}" if crane.configuration_name else ""
    out.print(f"{crane.name}{config}: boom {fmt_length(r.boom_length_m, u)}, radius {fmt_length(r.radius_m, u)},"
              f" rope {fmt_length(crane.rope_length, u)}, slew {r.start_deg:g} -> {r.end_deg:g} deg,"
              f" engine {r.engine.value}", markup=False, highlight=False)
    if result.slope_note is not None:
        out.print(result.slope_note[0].upper() + result.slope_note[1:], style="bold", markup=False, highlight=False)
    if result.permitted:
        out.print("LIFT PERMITTED", style="bold green", markup=False)
    else:
        out.print("LIFT NOT PERMITTED", style="bold red", markup=False)
        for finding in result.reasons:
            out.print(f"  - {finding_text(finding, u)}", markup=False, highlight=False)

    static = Table(title="Static", show_header=False)
    static.add_row("load as given", load_text(result, u))
    static.add_row(*gross_text(result, u))
    static.add_row("rated load here", rated_text(result, u))
    for reading in result.rating.readings if result.rating.interpolate else ():
        if reading.interpolated_kg is not None:
            static.add_row(f"{reading.source}, interpolated", f"{fmt_mass(reading.interpolated_kg, u)}"
                           " (only where the manufacturer permits it, e.g. through the LMI; not used)")
    static.add_row("utilisation", "-" if result.utilisation is None else f"{100 * result.utilisation:.0f} %")
    w = result.wind
    static.add_row("wind (3-s gust at the tip)", wind_text(w, u))
    governing = ground_text(result, u)
    if governing is not None:
        static.add_row("pad reaction for the mats", governing)
    if result.needed_mat_area_m2 is not None:
        static.add_row("mat area needed", f"{fmt_area(result.needed_mat_area_m2, u)} per pad")
    out.print(static)

    pads = Table(title=f"Outrigger pads: the largest reaction over {r.start_deg:g} -> {r.end_deg:g} deg"
                 " (rigid carrier, wind outward)")
    for col in ("pad", f"x ({u.length_unit})", f"y ({u.length_unit})", "reaction", "at slew", "under mat",
                "ground"):
        pads.add_column(col, justify="right")
    for i, p in enumerate(result.pads, 1):
        pads.add_row(str(i), f"{u.length(p.x_m):.2f}", f"{u.length(p.y_m):.2f}", fmt_reaction(p.reaction_n, u),
                     fmt_angle(p.slew_angle_deg, 0), fmt_pressure(p.pressure_pa, u),
                     "-" if p.ok is None else ("ok" if p.ok else "TOO HIGH"))
    out.print(pads)
    if result.pads_360 is not None:
        _print_pads_360(result, u)

    if result.unshaped is not None and result.shaped is not None:
        dyn = Table(title=f"Slew speed ({result.drive_max_deg_s:g} deg/s drive max; {reserve_statement(r.reserve)},"
                    " no lift-off)")
        dyn.add_column("")
        dyn.add_column("shaper OFF", justify="right")
        dyn.add_column("shaper ON" if crane.spec.slew.input_shaper else "with a shaper (none fitted)", justify="right")
        limits = (result.unshaped, result.shaped)

        def above(value: float | None, limit: float) -> str:
            return f"none up to {limit:.1f} deg/s" if value is None else f"{value:.1f} deg/s"

        def limited(s: SpeedLimits) -> Text:  # what set the limit, in its outcome's colour
            by = limit_outcome(s, result.drive_max_deg_s)
            return Text(limit_text(s, result.drive_max_deg_s).removeprefix("limited by: "),
                        style="" if by is None else outcome_style.rich_style(by))

        rows: list[tuple[str, list[str | Text]]] = [
            ("RECOMMENDED max", [f"{s.joystick_percent} % = {speed_text(s.recommended_deg_s)}" for s in limits]),
            ("max speed keeping the reserve", [("up to the scan limit " if s.limited else "")
                                               + f"{s.max_safe_deg_s:.1f} deg/s" for s in limits]),
            ("limited by", [limited(s) for s in limits]),
            ("lowest lift-off speed", [above(s.lift_off_deg_s, s.scan_limit_deg_s) for s in limits]),
            ("lowest tip-over speed", [above(s.tip_over_deg_s, s.scan_limit_deg_s) for s in limits]),
        ]
        at = [s.at_recommended for s in limits]
        rows += [
            ("at the recommended speed: peak swing", [fmt_angle(a.peak_swing_deg) if a else "-" for a in at]),
            ("  swing left after the stop", [fmt_angle(a.residual_swing_deg) if a else "-" for a in at]),
            ("  slew time", [fmt_seconds(a.completion_time_s, 1) if a else "-" for a in at]),
            ("  min stability margin", [fmt_fixed(a.min_stability_margin, 2) if a else "-" for a in at]),
            ("  peak boom side load at the tip", [side_load_texts(s, u)[0] for s in limits]),
            ("side-load limit at the tip", [side_load_texts(s, u)[1] for s in limits]),
        ]
        for label, values in rows:
            dyn.add_row(label, *values)
        out.print(dyn)

    band = result.rope_band_m
    sh = result.shaper
    impulses = ", ".join(f"{a:.3f} at {t:.3f} s" for a, t in zip(sh.amplitudes, sh.times))
    out.print(f"shaper {sh.name.upper()} for the {fmt_length(crane.rope_length, u)} rope: swing frequency"
              f" {sh.omega_n:.3f} rad/s ({sh.omega_n / (2 * math.pi):.3f} Hz); impulses {impulses}",
              markup=False, highlight=False)
    if band is not None:
        out.print(f"re-set the shaper if the rope leaves {band_text(band, u)}"
                  f" (residual swing within {100 * result.band.level:.0f} % of unshaped)", markup=False,
                  highlight=False)
    resets = resets_text(result, u)
    if resets is not None:
        out.print(resets, markup=False, highlight=False)
    for note in result.notes:
        out.print(f"note: {note_text(note, u)}", markup=False, highlight=False, style="dim")
