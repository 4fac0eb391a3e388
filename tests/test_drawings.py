"""The lift drawings, read back from matplotlib's artists (not pixels): the pads at the spec's
pad positions, the mats to size, the pick and set points at (R cos a, R sin a), the boom from
its foot pin to the tip at statics.boom's tip height, the circles' radii, the obstacles'
corners, the scale (the axes' inches x N = the metres shown), the scale bar, the clearances
against hand calculations; the files of ``--drawings`` and the plan PDF's drawing pages."""

from __future__ import annotations

import io
import math
import re
from dataclasses import replace
from xml.etree import ElementTree

import numpy as np
import pytest
from matplotlib.patches import Circle, Polygon, Rectangle, Wedge
from pypdf import PdfReader

from crane_advisor import Crane, load_spec
from crane_advisor.core.formatting import UnitSystem
from crane_advisor.engines import Engine
from crane_advisor.envelope import EnvelopeSettings
from crane_advisor.lift.check import check_lift
from crane_advisor.lift.request import LiftRequest
from crane_advisor.report.drawing_elevation import clearances, elevation_figure
from crane_advisor.report.drawing_plan import plan_figure
from crane_advisor.report.drawing_sheet import INCH_M
from crane_advisor.report.drawings import write_drawings
from crane_advisor.report.lift_pages import render_plan
from crane_advisor.report.lift_scene import EXCLUSION_MARGIN_M, Box, Line, scene_of_lift
from crane_advisor.statics.ground import Mat, Soil

from .conftest import SPECS

LTM = SPECS / "ltm-1050-3.1.yaml"
COARSE = EnvelopeSettings(scan_step=0.25, resolution=0.25, scan_limit=1.0)
SI, IMPERIAL = UnitSystem("si"), UnitSystem("imperial")
FT = 0.3048

#: Coordinates pass through float arithmetic only (a unit factor, sums): 1e-9 m is round-off.
TOL = 1e-9

BUILDING = Box("building A", -4.0, 9.0, 4.0, 16.0, 9.0, "building")
POWER = Line("11 kV line", (-20.0, -12.0, 10.0), (20.0, -14.0, 10.0), 3.0)


@pytest.fixture(scope="module")
def ltm() -> Crane:
    return Crane.from_spec(load_spec(LTM))


@pytest.fixture(scope="module")
def lift(ltm: Crane):
    request = LiftRequest(22.0, 10.0, 5_000.0, start_deg=60.0, end_deg=150.0, mat=Mat(1.2, 1.5), soil=Soil(150e3),
                          engine=Engine.PENDULUM)
    return check_lift(ltm, request, settings=COARSE)


@pytest.fixture(scope="module")
def scene(lift):
    return replace(scene_of_lift(lift), obstacles=(BUILDING, POWER))


def _gid(ax, gid: str):
    found = [a for a in (*ax.patches, *ax.lines, *ax.texts) if a.get_gid() == gid]
    assert len(found) == 1, gid
    return found[0]


@pytest.mark.parametrize("units, k", [(SI, 1.0), (IMPERIAL, 1 / FT)], ids=["si", "imperial"])
def test_plan_view_coordinates(scene, ltm: Crane, units: UnitSystem, k: float):
    fig = plan_figure(scene, units)
    ax = fig.axes[0]
    for x, y in np.asarray(ltm.spec.carrier.outriggers, dtype=float):
        j = int(np.argmin(np.linalg.norm(ltm.pads - (x, y), axis=1))) + 1
        marker = _gid(ax, f"pad-{j}")
        assert marker.get_xydata()[0] == pytest.approx((x * k, y * k), abs=TOL)
        mat = _gid(ax, f"mat-{j}")
        assert (mat.get_width(), mat.get_height()) == pytest.approx((1.2 * k, 1.5 * k), abs=TOL)
        assert (mat.get_x() + mat.get_width() / 2, mat.get_y() + mat.get_height() / 2) == pytest.approx(
            (x * k, y * k), abs=TOL)
    for name, slew in (("pick", 60.0), ("set", 150.0)):
        a = math.radians(slew)
        assert _gid(ax, name).get_xydata()[0] == pytest.approx((10 * k * math.cos(a), 10 * k * math.sin(a)), abs=TOL)
        boom = _gid(ax, f"boom-{name}").get_xydata()
        assert boom[0] == pytest.approx((-1.2 * k * math.cos(a), -1.2 * k * math.sin(a)), abs=TOL)  # foot pin r -1.2
        assert boom[1] == pytest.approx((10 * k * math.cos(a), 10 * k * math.sin(a)), abs=TOL)
    tip_circle = _gid(ax, "boom-tip-circle-10")
    assert isinstance(tip_circle, Circle) and tip_circle.get_radius() == pytest.approx(10 * k)
    tail = 1.15 * 3.0431  # the counterweight's centre of mass r, 15 % beyond it
    assert _gid(ax, "tail-swing").get_radius() == pytest.approx(tail * k, abs=TOL)
    assert _gid(ax, "exclusion-zone").get_radius() == pytest.approx((tail + EXCLUSION_MARGIN_M) * k, abs=TOL)
    sector = _gid(ax, "slew-sector")
    assert isinstance(sector, Wedge) and (sector.theta1, sector.theta2, sector.r) == pytest.approx((60, 150, 10 * k))
    building = _gid(ax, "obstacle-building A")
    assert isinstance(building, Polygon)
    corners = {(round(x / k, 9), round(y / k, 9)) for x, y in building.get_xy()}
    assert corners == {(-4.0, 9.0), (4.0, 9.0), (4.0, 16.0), (-4.0, 16.0)}
    line = _gid(ax, "obstacle-11 kV line").get_xydata()
    np.testing.assert_allclose(line, [[-20 * k, -12 * k], [20 * k, -14 * k]], atol=TOL)
    zone = _gid(ax, "approach-11 kV line").get_xy() / k
    a, b = np.array([-20.0, -12.0]), np.array([20.0, -14.0])
    t = np.clip((zone - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
    distance = np.linalg.norm(zone - (a + t[:, None] * (b - a)), axis=1)
    np.testing.assert_allclose(distance, 3.0, atol=1e-9)  # the zone's edge is the approach distance away
    spread = _gid(ax, "dim-spread-x")
    assert abs(spread.xy[0] - spread.xyann[0]) == pytest.approx((4.526 + 2.895) * k, abs=TOL)
    assert any(t.get_text() == f"{(4.526 + 2.895) * k:.4g} {units.length_unit}" for t in ax.texts)
    # drawn to scale: the axes' width in inches times N is the width shown
    scale = ax.drawing_scale
    width_in = ax.get_position().width * fig.get_size_inches()[0]
    x0, x1 = ax.get_xlim()
    assert width_in * INCH_M * scale == pytest.approx((x1 - x0) / k, rel=1e-9)
    bar = _gid(ax, "scale-bar")
    assert isinstance(bar, Rectangle)
    assert any(t.get_text() == f"{bar.get_width():g} {units.length_unit}" for t in ax.texts)
    assert any(t.get_text() == f"scale 1:{scale} at 100 %" for t in ax.texts)
    front = _gid(ax, "front-arrow")
    assert front.xy[0] > front.xyann[0] and front.xy[1] == pytest.approx(front.xyann[1])  # points along +x


@pytest.mark.parametrize("units, k", [(SI, 1.0), (IMPERIAL, 1 / FT)], ids=["si", "imperial"])
def test_elevation_coordinates(scene, lift, ltm: Crane, units: UnitSystem, k: float):
    fig = elevation_figure(scene, units)
    ax = fig.axes[0]
    tip_z = ltm.tip_height(22.0, 10.0)
    boom = _gid(ax, "boom").get_xydata()
    np.testing.assert_allclose(boom, [[-1.2 * k, 2.8 * k], [10 * k, tip_z * k]], atol=TOL)
    assert _gid(ax, "boom-tip").get_xydata()[0] == pytest.approx((10 * k, tip_z * k))
    side = math.sqrt(lift.wind.projected_area_m2)
    assert side == pytest.approx(math.sqrt(5.5 * 1.0))  # the chart's 1.2 m^2/t of resistance area at c_w 1.2
    hook = tip_z - 6.0 + side / 2  # the 6 m rope reaches the load's centre; the hook sits on the load
    block = _gid(ax, "hook-block")
    assert block.get_y() == pytest.approx(hook * k, abs=TOL)
    rope = _gid(ax, "rope").get_xydata()
    assert rope[0] == pytest.approx((10 * k, tip_z * k)) and rope[1][1] == pytest.approx(
        (hook * k + block.get_height()), abs=TOL)
    load = _gid(ax, "load")
    assert (load.get_width(), load.get_height()) == pytest.approx((side * k, side * k), abs=TOL)
    assert (load.get_x(), load.get_y()) == pytest.approx(((10 - side / 2) * k, (tip_z - 6 - side / 2) * k), abs=TOL)
    dim = _gid(ax, "dim-hook-height")
    assert (dim.xyann[1], dim.xy[1]) == pytest.approx((0.0, hook * k), abs=TOL)
    assert _gid(ax, "dim-radius").xy[0] == pytest.approx(10 * k)
    angle = math.degrees(math.acos((10 + 1.2) / 22.0))
    assert any(t.get_text() == f"{angle:.1f} deg" for t in ax.texts)
    # the building's profile: nearest and farthest distance of its footprint from the slew axis
    near, far = 9.0, math.hypot(4.0, 16.0)
    building = _gid(ax, "obstacle-building A")
    assert (building.get_x(), building.get_width(), building.get_height()) == pytest.approx(
        (near * k, (far - near) * k, 9.0 * k), abs=TOL)
    x0, x1 = ax.get_xlim()
    width_in = ax.get_position().width * fig.get_size_inches()[0]
    assert width_in * INCH_M * ax.drawing_scale == pytest.approx((x1 - x0) / k, rel=1e-9)


def test_clearances_against_hand_calculations(scene, ltm: Crane):
    """Boom to the building's near top corner: the distance of a point from a line,
    |(t - f) x (p - f)| / |t - f|; the power line's nearest point in plan to the slew axis, at
    its height; the load passes over the building (radius 10 m, the footprint from 9 m out)."""
    tip = np.array([10.0, ltm.tip_height(22.0, 10.0)])
    foot = np.array([-1.2, 2.8])
    found = {(c.obstacle, c.part): c for c in clearances(scene)}
    corner = np.array([9.0, 9.0])  # its near edge 9 m out (at 90 deg, in the sector), 9 m up
    d = tip - foot
    hand = abs(d[0] * (corner - foot)[1] - d[1] * (corner - foot)[0]) / np.linalg.norm(d)
    assert found[("building A", "boom")].distance_m == pytest.approx(hand, rel=1e-12)
    load_bottom = tip[1] - 6.0 - scene.load_size_m / 2
    assert found[("building A", "load")].distance_m == pytest.approx(load_bottom - 9.0, rel=1e-12)
    # the line from (-20, -12) to (20, -14): its nearest point to the axis in plan
    a, b = np.array([-20.0, -12.0]), np.array([20.0, -14.0])
    t = -a @ (b - a) / ((b - a) @ (b - a))
    r = np.linalg.norm(a + t * (b - a))
    line = found[("11 kV line", "boom")]
    assert line.start == pytest.approx((r, 10.0)) and line.approach_m == 3.0
    q = np.array([r, 10.0])
    s = np.clip((q - foot) @ d / (d @ d), 0, 1)
    assert line.distance_m == pytest.approx(np.linalg.norm(q - (foot + s * d)), rel=1e-12)
    outside = replace(scene, obstacles=(Box("shed", -30.0, -30.0, -25.0, -25.0, 4.0),))
    assert clearances(outside) == []  # the slew 60 -> 150 deg never passes over it
    tower = Box("tower", -1.0, 5.0, 1.0, 11.0, 30.0)  # 5-11 m out at 90 deg, above the tip: the boom meets it
    struck = {c.part: c for c in clearances(replace(scene, obstacles=(tower,)))}
    assert struck["boom"].distance_m == 0.0
    assert struck["load"].distance_m == pytest.approx(load_bottom - 30.0) and struck["load"].distance_m < 0


def test_drawing_files_are_written_and_repeat_byte_for_byte(scene, tmp_path):
    first = write_drawings(tmp_path / "a", scene, SI)
    second = write_drawings(tmp_path / "b", scene, SI)
    assert [p.name for p in first] == ["plan.png", "plan.svg", "elevation.png", "elevation.svg"]
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes()
    assert first[0].read_bytes().startswith(b"\x89PNG")
    root = ElementTree.fromstring(first[1].read_bytes())
    assert root.tag.endswith("svg") and 'id="pad-1"' in first[1].read_text()


def test_lift_drawings_option(cli, tmp_path):
    code, out, err = cli("lift", LTM, "--boom-length", "22", "--radius", "10", "--load", "5t", "--engine", "pendulum",
                         "--mat", "1.2 m x 1.2 m", "--drawings", tmp_path / "drawings")
    assert code == 0, err
    # the text output's full-turn table: each pad's largest force as t = kN, its angle, its mat's pressure
    rows = re.findall(r"│ +(\d [a-z-]+) │ ([\d.]+) t = ([\d.]+) kN │ +(\d+) deg │ +([\d.]+) kPa │", out)
    assert [r[0] for r in rows] == ["1 front-left", "2 rear-left", "3 rear-right", "4 front-right"]
    for _, tonnes, kilonewtons, _, _ in rows:
        assert float(kilonewtons) == pytest.approx(float(tonnes) * load_spec(LTM).gravity, rel=6e-3)  # 3 digits each
    names = sorted(p.name for p in (tmp_path / "drawings").iterdir())
    assert names == ["elevation.png", "elevation.svg", "plan.png", "plan.svg"]
    assert "wrote" in err and "plan.svg" in err
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, out, err = cli("lift", LTM, "--boom-length", "22", "--radius", "10", "--load", "5t", "--engine", "pendulum",
                         "--drawings", blocker)
    assert code == 2 and "--drawings" in err and "is not a directory" in err and "Traceback" not in err + out


def test_plan_pdf_has_the_drawing_pages(lift, scene):
    pdf = render_plan(lift, SI, __import__("datetime").date(2026, 12, 22), scene)
    reader = PdfReader(io.BytesIO(pdf))
    texts = [page.extract_text() for page in reader.pages]
    headings = {"A.1 Plan view (scale 1:": 2, "A.2 Elevation at the pick (scale 1:": 1,  # the plan with its layout
                "A.3 Outrigger pad forces": 1, "B. The inputs of this plan": 0}
    starts = []
    for heading in headings:
        pages = [i for i, t in enumerate(texts) if heading in t]
        assert len(pages) == 1, heading
        starts.append(pages[0])
    for (heading, images), start, end in zip(headings.items(), starts, starts[1:]):
        assert sum(len(reader.pages[i].images) for i in range(start, end)) == images, heading  # the drawings
    scale = re.search(r"A\.1 Plan view \(scale 1:(\d+)", "\n".join(texts))
    assert scale is not None and int(scale.group(1)) == plan_figure(scene, SI).axes[0].drawing_scale
    assert "Over a full turn" in "\n".join(texts) and "Outrigger layout (scale 1:" in "\n".join(texts)
    assert render_plan(lift, SI, __import__("datetime").date(2026, 12, 22), scene) == pdf


def test_a_scene_of_plain_data_draws_pick_and_set_at_their_own_radii():
    """The lift file will give the scene directly: pick and set at different radii and heights,
    the outrigger layout with its mats at the pads."""
    from crane_advisor.report.drawing_plan import layout_figure
    from crane_advisor.report.lift_scene import Position, Scene, carrier_outline

    pads = ((3.9, -3.6), (3.9, 3.6), (-3.3, 3.6), (-3.3, -3.6))
    scene = Scene("plain", pads, carrier_outline(pads), (-1.5, 2.8), 23.0, 20.0, Position(8.0, 30.0, 12.0),
                  Position(14.0, -40.0, 9.0), 4.1, 1.5, 1.0, 2.8, Mat(1.5, 1.5, 400.0), (BUILDING,))
    ax = plan_figure(scene, SI).axes[0]
    for name, (r, a) in (("pick", (8.0, 30.0)), ("set", (14.0, -40.0))):
        a = math.radians(a)
        assert _gid(ax, name).get_xydata()[0] == pytest.approx((r * math.cos(a), r * math.sin(a)), abs=TOL)
        assert _gid(ax, f"boom-tip-circle-{r:g}").get_radius() == pytest.approx(r)
    sector = _gid(ax, "slew-sector")
    assert (sector.theta1, sector.theta2) == pytest.approx((-40.0, 30.0))
    layout = layout_figure(scene, SI).axes[0]
    assert layout.drawing_scale < ax.drawing_scale  # the footprint alone, larger
    for i, (x, y) in enumerate(pads, 1):
        mat = _gid(layout, f"mat-{i}")
        assert (mat.get_x() + 0.75, mat.get_y() + 0.75, mat.get_width()) == pytest.approx((x, y, 1.5), abs=TOL)
    assert any("400 kg each" in t.get_text() for t in layout.get_figure().legends[0].get_texts())
