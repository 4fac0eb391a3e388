"""``simulate``: one slew (or the unshaped vs shaped pair) in either engine."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from crane_advisor.cli.options import (
    ConfigOpt,
    DlOpt,
    JsonOpt,
    ShaperTypeOpt,
    SlopeOpt,
    SlopeTowardOpt,
    SpecArg,
    check_plot,
    console,
    load_crane,
    load_label,
    named_option,
    on_slope,
    optional_quantity,
    print_json,
    quantity,
    typed_load,
    warning,
    written,
)
from crane_advisor.dynamics.commands import CommandKind, ShaperRope
from crane_advisor.dynamics.outcome import DEFAULT_RESERVE
from crane_advisor.engines import Engine

if TYPE_CHECKING:
    from crane_advisor.statics.subgrade import PadGround

__all__ = ["simulate"]

EngineOpt = Annotated[
    Engine, typer.Option("--engine", help="pybullet (whole crane on its pads), pendulum (fast reduced-order model) or mujoco (whole crane, a second build; optional extra).")
]


def simulate(
    spec_file: SpecArg,
    radius: Annotated[str, typer.Option("--radius", help="Working radius, slew axis to hoist line (m, or with a unit).", metavar="R")],
    boom_length: Annotated[str | None, typer.Option("--boom-length", help="Boom length (m or unit; default: the longest that reaches the radius).", metavar="L")] = None,
    load: Annotated[str | None, typer.Option("--load", help="Hanging load incl. hook block (kg, or with a unit such as '1100 lb'; default: the chart's rated load). With rigging (--rigging or the spec's hoist.rigging_length): the payload below the hook block.", metavar="M")] = None,
    speed: Annotated[str | None, typer.Option("--speed", help="Commanded peak slew speed (deg/s, or '1.1 rpm'; default: the spec's max).", metavar="V")] = None,
    speed_fraction: Annotated[float | None, typer.Option("--speed-fraction", help="Peak slew speed as a fraction of the spec's max.", metavar="F")] = None,
    command: Annotated[CommandKind, typer.Option("--command", help="unshaped (velocity step), shaped (input-shaped rest-to-rest) or profile (--profile CSV).")] = CommandKind.UNSHAPED,
    compare: Annotated[bool, typer.Option("--compare", help="Run unshaped and shaped and overlay them (the seed's Fig. 9).")] = False,
    profile: Annotated[Path | None, typer.Option("--profile", help="CSV slew-rate profile (time_s, slew_rate_deg_s) for --command profile.", metavar="PATH")] = None,
    shaper: ShaperTypeOpt = None,
    dl: DlOpt = None,
    engine: EngineOpt = Engine.PYBULLET,
    start: Annotated[str, typer.Option("--from", help="Start slew angle: deg, or with a unit ('1.57 rad'; 0 = boom over the front).", metavar="ANGLE")] = "90",
    end: Annotated[str, typer.Option("--to", help="Target slew angle: deg, or with a unit.", metavar="ANGLE")] = "180",
    dt: Annotated[str | None, typer.Option("--dt", help="Time step: s, or with a unit ('1 ms'; default: the spec's, 1/240 s).", metavar="DT")] = None,
    as_json: JsonOpt = False,
    trace: Annotated[Path | None, typer.Option("--trace", help="Write the time histories as CSV.", metavar="PATH")] = None,
    plot: Annotated[Path | None, typer.Option("--plot", help="Plot slew rate, swing and margin against time (.png, .pdf or .svg).", metavar="PATH")] = None,
    gui: Annotated[bool, typer.Option("--gui", help="Show the PyBullet GUI (needs a display).")] = False,
    config: ConfigOpt = None,
    rigging: Annotated[str | None, typer.Option("--rigging", help="Hook block to payload centre of mass (m, or with a unit; overrides hoist.rigging_length): the hook block hangs on the rope and the payload this far below it, a double pendulum.", metavar="L")] = None,
    hook_mass: Annotated[str | None, typer.Option("--hook-mass", help="Hook block mass (kg, or with a unit; overrides hoist.hook_mass).", metavar="M")] = None,
    hoist_rate: Annotated[str, typer.Option("--hoist-rate", help="Hoist while slewing (m/s, or with a unit such as '12 m/min'): the rope's length follows L0 + V t from the slew's start through the settling; positive lowers the load (the rope lengthens), negative hoists it up. One pendulum only (not with rigging).", metavar="V")] = "0",
    shaper_rope: Annotated[ShaperRope, typer.Option("--shaper-rope", help="While hoisting, the shaped command's shaper: adaptive (re-designed at every sample's rope length) or fixed (designed on the initial rope).")] = ShaperRope.ADAPTIVE,
    ground: Annotated[str | None, typer.Option("--ground", help="Elastic ground under the pads instead of rigid contact (the default): a soil class (soft-clay, firm-clay, stiff-clay, hard-clay, loose-sand, compact-sand, loose-gravel, medium-gravel, dense-gravel: its modulus of subgrade reaction on a 0.3 m plate after Bowles, size-corrected to the mat after Terzaghi) or a modulus for the mat itself ('30 MN/m^3'); each pad a spring k = k_s x mat area. Needs --mat.", metavar="CLASS|K")] = None,
    mat: Annotated[str | None, typer.Option("--mat", help="With --ground: the mat under each pad, e.g. '1.5 m x 1.5 m' or '5 ft x 5 ft'.", metavar="W x L")] = None,
    reserve: Annotated[float, typer.Option("--reserve", help="Stability reserve the slew must keep, a fraction of the static margin (0: none, the seed's criterion; default: the advice's 0.25): below it the outcome is reserve_lost.", metavar="F")] = DEFAULT_RESERVE,
    slope: SlopeOpt = None,
    slope_toward: SlopeTowardOpt = None,
) -> None:
    """Simulate a 90 deg slew (by default 90 -> 180 deg, boom ending over the rear) and
    report how it ended (its outcome: ok, reserve_lost, lifted, tipped, drive_overpowered,
    target_not_reached or not_finished), the payload swing and the stability margin.

    Tip-over: one side of the carrier lifted (the ground reaction's centre of pressure
    on a tipping line) and the carrier tilted past the tip-over threshold; the
    simulation stops there (what follows a tip-over is not a slew any more).

    With rigging (``--rigging`` or the spec's ``hoist.rigging_length``) the hook block
    (``--hook-mass`` or ``hoist.hook_mass``) hangs at the end of the rope and the payload
    the rigging length below it: ``--load`` is then the payload alone, and the slew is
    simulated with payload + hook block as the hanging load (the chart's rated load, the
    default, is that sum). The payload swing is the rigging's inclination from vertical.

    With ``--hoist-rate V`` the rope's length is ``L0 + V t`` from the slew's start to the
    end of the settling, in every engine, and a shaped command's shaper is re-designed at
    every sample's rope length (``--shaper-rope adaptive``, the default) or kept at the
    initial rope's (``fixed``). A rate that would take the rope below a tenth of its length
    or put the load on the ground is refused.

    With ``--ground`` and ``--mat`` the pads stand on springs (the soil's modulus of subgrade
    reaction times the mat's area) in every engine: the carrier settles and tilts under the
    ground reaction's moment, which moves every weight's lever (the P-delta effect).

    With ``--slope B`` the crane stands B deg out of level on its pads: every engine tilts
    gravity by B toward the fall line, ``--slope-toward`` or, by default, the least
    favourable: out across the tipping line the same slew comes closest to on level ground.
    The stability margin is then the centre of pressure's distance over the static one on the
    slope.
    """
    from rich.table import Table

    from crane_advisor.core.errors import InputError
    from crane_advisor.core.files import check_output, output_errors, write_atomic
    from crane_advisor.dynamics.defaults import resolve_case
    from crane_advisor.dynamics.outcome import TIP_TILT_DEG
    from crane_advisor.dynamics.profiles import read_slew_profile
    from crane_advisor.dynamics.result import traces_csv
    from crane_advisor.engines import fall_line
    from crane_advisor.engines import simulate as run
    from crane_advisor.envelope.settings import MAX_RESERVE, slope_data
    from crane_advisor.shapers import ShaperType, shaper_params

    if trace is not None:
        check_output(trace, [spec_file, profile], "--trace")
    if plot is not None:
        check_plot(plot, [spec_file, profile], "--plot")
    if not 0.0 <= reserve <= MAX_RESERVE:
        raise InputError(f"--reserve: a fraction of the static margin in [0, {MAX_RESERVE:g}], got {reserve:g}")
    time_step = optional_quantity(dt, "s", "--dt")
    if time_step is not None and not time_step > 0:
        raise InputError(f"--dt: must be a positive time step, got {dt!r}")
    start_deg, end_deg = quantity(start, "deg", "--from"), quantity(end, "deg", "--to")
    crane = load_crane(spec_file, config).with_ground(_ground(ground, mat))
    if rigging is not None or hook_mass is not None:
        names = {field: option for field, option, text in (("rigging_length", "--rigging", rigging),
                                                           ("hook_mass", "--hook-mass", hook_mass)) if text is not None}
        crane = crane.with_hoist(names=names, rigging_length=optional_quantity(rigging, "m", "--rigging"),
                                 hook_mass=optional_quantity(hook_mass, "kg", "--hook-mass"))
    crane = on_slope(crane, slope, slope_toward)
    load_kg = optional_quantity(load, "kg", "--load")
    if load_kg is not None and crane.rigging_length is not None:
        load_kg += crane.hook_mass  # --load is the payload below the hook block
    if command is CommandKind.PROFILE and profile is None:
        raise InputError("--command profile: give the slew-rate profile with --profile FILE.csv")
    shaper_type = shaper or ShaperType.MUMZV
    with named_option("load", None if load is None else "--load"):  # "--load: 1.5 kg is more than ..."
        case = resolve_case(
            crane, quantity(radius, "m", "--radius"),
            boom_length_m=optional_quantity(boom_length, "m", "--boom-length"),
            load_kg=load_kg,
            speed_deg_s=optional_quantity(speed, "deg/s", "--speed"),
            speed_fraction=speed_fraction,
            command=command, shaper=shaper_type, shaper_params=tuple(shaper_params(shaper_type, dl=dl).items()),
            start_deg=start_deg, end_deg=end_deg, time_step_s=time_step,
            hoist_rate_m_s=quantity(hoist_rate, "m/s", "--hoist-rate"), shaper_rope=shaper_rope,
            profile=read_slew_profile(profile).pairs() if profile else None,
        ).with_(thresholds=(reserve,))
        commands = [CommandKind.UNSHAPED, CommandKind.SHAPED] if compare else [command]
        results = [run(crane, case.with_(command=c), engine, keep_trace=True, gui=gui) for c in commands]
    if crane.ground is not None:
        warning("elastic ground is not validated for decisions: the three engines' lift-off speeds on the AT-60"
                " agree within 2 % on 15 of 18 soil cells, but their tip-over speeds differ by up to 12 % and their"
                " reserve speeds by up to 2x (docs/models.md, 'Elastic ground under the pads'); lift, envelope and"
                " report stand the crane on rigid pads")
    for r in results:
        if r.not_finished_reason is not None:
            warning(f"{r.case['command']}: the simulation did not finish ({r.not_finished_reason}): no verdict")
        if r.unresolved:
            warning(f"{r.case['command']}: the verdict is near its threshold and could not be re-run at a finer"
                    " step (too many steps): no verdict; shorten the slew or give a smaller --dt")
    if trace is not None:
        with output_errors(trace, "--trace"):
            write_atomic(trace, traces_csv(results))
        written(trace)
    if plot is not None:
        from crane_advisor.report.plots import save_figure, slew_comparison_figure

        title = (f"{crane.name}: R = {case.radius_m:g} m, boom {case.boom_length_m:g} m, load {load_label(load, case.load_kg)},"
                 f" {start_deg:g} -> {end_deg:g} deg ({engine.value})")
        figure = slew_comparison_figure(results, title)
        with output_errors(plot, "--plot"):
            save_figure(figure, plot)
        written(plot)
    falls = [fall_line(crane, case.with_(command=c)) for c in commands]  # the engines' own rule
    if as_json:
        data = [_with_load_given(r.to_dict(), load) for r in results]
        if crane.ground is not None:
            for run_data in data:
                run_data["ground"] = {"name": crane.ground.name, "modulus_n_m3": crane.ground.modulus_n_m3,
                                      "mat_m": [crane.ground.mat.width_m, crane.ground.mat.length_m],
                                      "pad_stiffness_n_m": crane.ground.stiffness_n_m, "source": crane.ground.source}
        if not crane.slope.level:  # a level run's JSON is as it was
            for run_data, fall in zip(data, falls):
                run_data["slope"] = {**(slope_data(crane.slope) or {}), "fall_line_deg": fall}
        print_json(data[0] if len(data) == 1 else {"runs": data})
        return
    hanging = f"load {load_label(load, case.load_kg)} (hook block included)"
    if crane.rigging_length is not None:
        hanging += (f": payload {case.load_kg - crane.hook_mass:.4g} kg on {crane.rigging_length:g} m of rigging"
                    f" below a {crane.hook_mass:.4g} kg hook block")
    on = "" if crane.slope.level else f", on {crane.slope.describe()}"
    table = Table(title=f"{crane.name}: slew {start_deg:g} -> {end_deg:g} deg, R = {case.radius_m:g} m, boom"
                  f" {case.boom_length_m:g} m, {hanging}, engine {engine.value}{on}")
    table.add_column("")
    for r in results:
        table.add_column(f"{r.case['command']} {r.case['speed_deg_s']:.1f} deg/s", justify="right")
    for key, label, fmt in _metrics(TIP_TILT_DEG, crane.rigging_length is not None, bool(case.hoist_rate_m_s)):
        table.add_row(label, *[fmt(getattr(r, key)) for r in results])
    if not crane.slope.level:
        table.add_row("gravity tilted toward (fall line)", *[f"{fall:g} deg" for fall in falls])
    console().print(table)
    if crane.ground is not None:
        console().print(f"ground: {crane.ground.describe()}")


def _ground(ground: str | None, mat: str | None) -> "PadGround | None":
    """The elastic ground of ``--ground`` on the mats of ``--mat`` (None: rigid, neither given)."""
    from crane_advisor.core.errors import InputError
    from crane_advisor.statics.ground import parse_mat
    from crane_advisor.statics.subgrade import parse_ground

    if ground is None and mat is None:
        return None
    if ground is None:
        raise InputError("--mat: the mat under each pad of elastic ground; give the ground with --ground")
    if mat is None:
        raise InputError("--ground: elastic ground needs the mat under each pad (--mat W x L)")
    with named_option("mat", "--mat"):
        mats = parse_mat(mat)
    return parse_ground(ground, mats, "--ground")


def _with_load_given(data: dict, load: str | None) -> dict:
    """``data`` (a result's :meth:`~crane_advisor.dynamics.result.SlewResult.to_dict`) with
    ``load_given`` after ``load_kg``: the ``--load`` as given, its unit included (None: the
    chart's rated load)."""
    out: dict = {}
    for key, value in data.items():
        out[key] = value
        if key == "load_kg":
            out["load_given"] = typed_load(load)
    return out


def _metrics(tip_tilt_deg: float, double: bool, hoisting: bool) -> list:
    """The table's rows (field, label, format); with ``double`` (rigging) the payload's swing
    too, with ``hoisting`` the rope's length at the start and the end."""
    from crane_advisor.core.display import fmt_fixed, fmt_reaction
    from crane_advisor.core.formatting import UnitSystem, fmt_number

    def force(newtons: float) -> str:
        return fmt_reaction(newtons, UnitSystem())

    payload = [
        ("peak_payload_swing_deg", "peak payload swing (rigging from vertical)", lambda v: f"{v:.2f} deg"),
        ("residual_payload_swing_deg", "residual payload swing after stop",
         lambda v: "-" if v is None else f"{v:.2f} deg"),
    ] if double else []
    rope = "; rope, tip to hook" if double else ""
    lengths = [
        ("rope_length_m", "rope length at the start", lambda v: f"{v:.4g} m"),
        ("final_rope_length_m", "rope length at the end (hoisting)", lambda v: f"{v:.4g} m"),
    ] if hoisting else []
    return [
        ("outcome", "outcome", lambda v: v.words),
        ("tip_time_s", "tipped at", lambda v: "-" if v is None else f"{v:.2f} s"),
        ("peak_swing_deg", f"peak swing (total{rope})", lambda v: f"{v:.2f} deg"),
        ("peak_swing_tangential_deg", "peak swing, tangential", lambda v: f"{v:.2f} deg"),
        ("peak_swing_radial_deg", "peak swing, radial", lambda v: f"{v:.2f} deg"),
        ("completion_time_s", "completion time (at rest at the target)",
         lambda v: "not completed" if v is None else f"{v:.2f} s"),
        ("residual_swing_deg", "residual swing after stop" + (" (rope)" if double else ""),
         lambda v: "-" if v is None else f"{v:.2f} deg"),
        *payload,
        ("min_stability_margin", "min stability margin (CoP / static)", fmt_fixed),
        ("min_margin_m", "  as distance to tipping line", lambda v: f"{round(1000 * v, 1) + 0.0:.1f} mm"),
        ("min_margin_time_s", "  at time", lambda v: f"{v:.2f} s"),
        ("lift_off_time_s", "a side lifted (CoP on a tipping line) at", lambda v: "never" if v is None else f"{v:.2f} s"),
        ("max_carrier_tilt_deg", f"max carrier tilt (tip-over above {tip_tilt_deg:g} deg)", lambda v: f"{v:.3f} deg"),
        ("peak_pad_reaction_n", "peak pad reaction (rigid carrier)", lambda v: "-" if v is None else force(v)),
        ("peak_drive_torque_n_m", "peak drive torque", lambda v: fmt_number(v, "N m")),
        ("peak_slew_rate_deg_s", "peak slew rate", lambda v: f"{v:.2f} deg/s"),
        ("final_slew_angle_deg", "final slew angle", lambda v: f"{v:.2f} deg"),
        ("final_angle_error_deg", "final angle error (short of the target)", lambda v: f"{round(v, 3) + 0.0:.3f} deg"),
        ("drive_saturated_s", "drive at its torque limit for", lambda v: f"{v:.2f} s"),
        ("dragged_s", "  the load dragging the drive for", lambda v: f"{v:.3f} s"),
        ("peak_side_load_n", "peak boom side load at the tip", force),
        *lengths,
        ("time_step_s", "time step (refined: near a threshold, re-run at 1/4)", lambda v: f"{1000 * v:.4g} ms"),
        ("refined", "refined", lambda v: "yes" if v else "no"),
    ]
