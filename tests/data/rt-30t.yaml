# A 30 t rough-terrain crane as a new user wrote it from the README (issue: the engines
# disagreed on it); kept as a regression case for the engines' agreement.
name: RT-30 rough-terrain crane (new user's spec)
carrier:
  mass: 18000
  center_of_mass: [0.0, 0.0, 1.3]
  outriggers:
    - [3.0, -2.9]
    - [3.0, 2.9]
    - [-3.0, 2.9]
    - [-3.0, -2.9]
superstructure:
  mass: 11000
  center_of_mass: [-1.6, 2.2]
boom:
  mass: 5500
  foot: [-0.8, 2.6]
  lengths: [9.5, 17.5, 25.5, 31.0]
  center_of_mass_fraction: 0.42
  elevation_limits: [0, 78]
hoist:
  rope_length: 6.0
  hook_mass: 300
slew:
  max_speed: 22 deg/s
  max_torque: 120 kN*m
  inertia: 20000
limits:
  turntable_moment: 1200 kN*m
  max_load: 30000
chart:
  radii: [3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 16, 18, 20, 22, 24]
