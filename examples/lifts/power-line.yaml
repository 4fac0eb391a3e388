# examples/lifts/power-line.yaml: a lift that must be refused. A 3.2 t generator set is lifted
# from a truck in the street and slewed over the pavement onto a plinth behind the building
# line with the LTM 1050-3.1; an 11 kV overhead line runs along the pavement, 9 m up at its
# lowest sag. The load's path crosses under the line well inside OSHA 1926.1408 Table A's
# 10 ft (3.05 m) for 11 kV: the check refuses it (re-plan: a route clear of the line, or
# the line made dead by the utility).
# Where the numbers come from: the generator's 3,200 kg and its 3.4 x 1.2 x 1.8 m from its data
# plate (illustrative); a spreader beam with two vertical legs (5 t WLL each), the hook 3.5 m
# above the top of the set; the line's height from the site survey (illustrative).
job:
  name: Standby generator onto plinth P1
  location: 3 Example Road
  date: 2027-03-10
  planner: A. Planner
  appointed_person: B. Appointed
crane:
  spec: ../../crane_specs/ltm-1050-3.1.yaml
  configuration: 9 t, full outriggers, 360 deg
  boom_length: 22 m
pick:
  radius: 8 m
  slew: 90 deg
  hook_height: 7.5 m
set:
  radius: 10 m
  slew: 180 deg
  hook_height: 6 m
travel_height: 9 m
load:
  weight: 3200 kg
  weight_source: data plate of the generator set (illustrative)
  dimensions: [3.4 m, 1.2 m, 1.8 m]
  sail_area: 6.1 m^2
rigging:
  weight: 150 kg              # spreader beam, two slings, shackles
  spreader: true
  height: 3.5 m
  legs:
    - {wll: 5 t, angle: 90 deg}
    - {wll: 5 t, angle: 90 deg}
reeving:
  parts: 2
  line_pull: 50 kN            # ASSUMED: the spec gives none
obstacles:
  power_lines:
    - {name: 11 kV overhead line, start: [-5, -40], end: [-5, 40], height: 9 m, voltage: 11 kV}
ground:
  soil: 200 kPa
  mat: 1.2 m x 1.2 m
wind:
  gust: 6 m/s
