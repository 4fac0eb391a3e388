"""The commented lift-file template that ``crane-advisor lift --init PATH`` writes: every
section of :mod:`crane_advisor.lift.plan_file` with its units, filled in with a rooftop unit
lifted over a parapet by the LTM 1050-3.1 (the same lift as ``examples/lifts/rooftop-unit.yaml``)
so that the template loads and checks as written.
"""

from __future__ import annotations

import json

__all__ = ["TEMPLATE", "template"]

#: The template; ``{spec}`` is the crane spec's path relative to the lift file, ``{configuration}``
#: its configuration (the numbers are the LTM 1050-3.1's lift: adjust them for another crane).
TEMPLATE = """\
# Lift file for crane-advisor: `crane-advisor lift THIS.yaml` checks the lift, every option of
# `crane-advisor lift --help` overrides the value here. Units: a bare number is in the field's
# unit (m, kg, deg, N, V); or write the unit: "12 ft", "2.4 t", "55 kN", "11 kV" ("ton" is
# ambiguous and refused: write t, short_ton or long_ton). Coordinates are the crane's: origin on
# the slew axis at ground level, x forward along the carrier, y to the left, z up; slew angles
# anticlockwise from forward, seen from above. Replace every value with the job's own.
job:
  name: Rooftop unit RTU-2 onto the east roof
  location: 14 Example Street, unit B
  date: 2027-01-15            # YYYY-MM-DD (--date overrides)
  planner: A. Planner
  appointed_person: B. Appointed
  over_people: false          # true: the load passes over people (a critical lift)
  tandem: false               # true: a tandem lift (critical; the share per crane is not checked)
crane:
  spec: {spec}   # the crane spec, relative to this file
  configuration: {configuration}   # one of the spec's configurations (--config)
  boom_length: 27.3 m         # --boom-length
  uncalibrated: false         # true: decide on a spec whose ratings are a model's guess
pick:                         # the hook at the pick (on the delivery truck)
  radius: 9 m                 # slew axis to the hoist line (--radius sets pick and set)
  slew: -90 deg               # --from
  hook_height: 6.5 m          # above ground, the hook (bottom of the hook block)
set:                          # the hook over the landing, the load at the minimum clearance
  radius: 14 m
  slew: 0 deg                 # --to
  hook_height: 18.5 m
travel_height: 20 m           # the hook during the slew (default: the higher of pick and set)
load:
  weight: 2400 kg             # --load
  weight_source: maker's submittal, 2,400 kg operating weight (confirm on the data plate)
  dimensions: [4.2 m, 2.2 m, 1.6 m]   # length (along the attachment line), width, height
  cog_offset: [0 m, -0.8 m]   # the centre of gravity from the middle along the length, its height above the
                              # attachment points on the load's top (default: the middle of the load)
  sail_area: 7 m^2            # facing the wind (--sail-area; default the chart's 1.2 m^2/t)
rigging:
  weight: 60 kg               # slings, shackles (counts as load; --rigging)
  equalised: false            # false: a rigid load on 3 or 4 legs hangs on two of them
  legs:                       # each leg's WLL at the angle, and its angle from horizontal
    - {{wll: 2 t, angle: 60 deg}}
    - {{wll: 2 t, angle: 60 deg}}
    - {{wll: 2 t, angle: 60 deg}}
    - {{wll: 2 t, angle: 60 deg}}
  # a two-leg bridle with the centre of gravity off the middle: give each leg's attach point
  # (m along the load from its middle) and length instead of the angle, e.g.
  #   - {{wll: 2 t, attach: -1.8 m, length: 3 m}}
reeving:
  parts: 2                    # parts of line reeved
  line_pull: 50 kN            # the permitted single-line pull (ASSUMED here: take the crane's data sheet)
obstacles:
  min_clearance: 1 m          # site rule: boom, rope, hook block and load to every box
  boxes:                      # upright boxes: footprint = two opposite corners (x, y), top (and bottom) heights
    - {{name: building, kind: building, footprint: [[10.3, -12], [30, 12]], top: 12 m}}
    - {{name: front parapet, kind: parapet, footprint: [[10, -12], [10.3, 12]], bottom: 12 m, top: 13.1 m}}
  power_lines: []             # spans at their lowest sag, e.g.
  #   - {{name: 11 kV feeder, start: [-20, 25], end: [40, 25], height: 9 m, voltage: 11 kV}}
  #     (approach_distance: default by voltage, OSHA 1926.1408 Table A)
ground:
  soil: stiff-clay            # a class (soft-clay ... dense-gravel) or a pressure, "200 kPa" (--soil)
  mat: 1.5 m x 1.5 m          # under each pad (--mat)
wind:
  gust: 5 m/s                 # the 3-s gust at the boom tip (--wind), or mean: the 10-min mean at 10 m (--wind-mean)
# slope_deg: 0.5              # out of level, deg or a grade "1 %" (--slope); slope_toward_deg (--slope-toward)
"""


def template(spec: str = "crane_specs/ltm-1050-3.1.yaml",
             configuration: str | None = "9 t, full outriggers, 360 deg") -> str:
    """The template naming the crane spec ``spec`` and its ``configuration``.

    Parameters
    ----------
    spec : str
        The spec's path relative to the lift file.
    configuration : str or None
        One of its configurations (None: the spec has none; the line is left out).

    Returns
    -------
    str

    Examples
    --------
    >>> 'spec: "crane_specs/ltm-1050-3.1.yaml"' in template("crane_specs/ltm-1050-3.1.yaml")
    True
    """
    text = TEMPLATE.format(spec=json.dumps(spec), configuration=json.dumps(configuration))
    return text if configuration is not None else "\n".join(line for line in text.split("\n")
                                                           if not line.startswith("  configuration: "))
