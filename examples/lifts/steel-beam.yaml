# examples/lifts/steel-beam.yaml: a 12 m steel beam (HEB 600) lifted from a trailer with a
# two-leg bridle and set onto the columns of an existing steel frame by the AT-60
# (crane_specs/at-60t.yaml: an ILLUSTRATIVE crane, its ratings a model's guess, so the lift is
# checked with `crane.uncalibrated: true` and every output says NOT CALIBRATED).
# Where the numbers come from: HEB 600 weighs 212 kg/m (section tables, EN 10365), 12.0 m:
# 2,544 kg, with the end plates and cleats of the fabrication drawing 2,600 kg; the cleats at
# the +x end put the centre of gravity 0.4 m that way, 0.3 m below the top-flange beam clamps
# the legs are shackled to; the bridle is a two-leg 10 mm grade 80 chain sling (3.15 t per leg),
# its legs 7.4 m and 7.15 m so that the beam hangs nearly level; the frame's height and the
# trailer bed (1.5 m) are the site survey's (illustrative).
job:
  name: Roof beam B4 onto grid line C
  location: Warehouse extension, plot 7
  date: 2027-02-03
  planner: A. Planner
  appointed_person: B. Appointed
crane:
  spec: ../../crane_specs/at-60t.yaml
  configuration: 12 t, full outriggers, 360 deg
  boom_length: 23 m
  uncalibrated: true
pick:
  radius: 12 m
  slew: 90 deg
  hook_height: 7.7 m
set:
  radius: 14 m
  slew: 180 deg
  hook_height: 15.5 m
load:
  weight: 2600 kg
  weight_source: section tables (HEB 600, 212 kg/m x 12 m = 2,544 kg) + end plates and cleats (fabrication drawing)
  dimensions: [12 m, 0.3 m, 0.6 m]
  cog_offset: [0.4 m, -0.3 m]
  sail_area: 7.2 m^2          # the web face, 12 m x 0.6 m
rigging:
  weight: 40 kg
  legs:
    - {wll: 3.15 t, attach: -4.5 m, length: 7.4 m}
    - {wll: 3.15 t, attach: 5.0 m, length: 7.15 m}
reeving:
  parts: 2
  line_pull: 40 kN            # ASSUMED: the AT-60 spec gives none
obstacles:
  boxes:
    - {name: steel frame, kind: structure, footprint: [[-22, -4], [-6, 4]], top: 8 m}
ground:
  soil: dense-gravel
  mat: 1.2 m x 1.2 m
wind:
  gust: 5 m/s                  # the beam's 8.64 m^2 of wind resistance area permits 5.9 m/s at the tip
