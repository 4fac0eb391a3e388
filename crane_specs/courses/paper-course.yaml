# An obstacle course like the seed paper's human study (Kaur, Adams, Singhose & Devasia):
# the lab crane slews its payload 90 -> 180 deg at R = 0.7 m past posts on both sides of
# the payload's path. The paper does not give the course's dimensions: the layout below
# is ASSUMED. Three gates, at a third, half and five sixths of the slew, each a post
# inside and a post outside the path with 0.09 m of clearance on either side of the
# payload's centre line (a gap of 0.18 m between the contact circles, i.e. a swing of
# about 9 deg across the path touches one).
name: paper-like obstacle course (assumed layout)
start_deg: 90
target_deg: 180
target_tolerance_deg: 2      # done: boom within 2 deg of the target ...
settle_swing_deg: 2          # ... and the swing below 2 deg, to the end of the record
time_limit_s: 60
payload_radius_m: 0.025      # the load: a 0.5 kg mass of about 5 cm
obstacles:
  - {name: gate 1 inside,  angle_deg: 120, distance_m: 0.595, radius_m: 0.02}
  - {name: gate 1 outside, angle_deg: 120, distance_m: 0.805, radius_m: 0.02}
  - {name: gate 2 inside,  angle_deg: 135, distance_m: 0.595, radius_m: 0.02}
  - {name: gate 2 outside, angle_deg: 135, distance_m: 0.805, radius_m: 0.02}
  - {name: gate 3 inside,  angle_deg: 165, distance_m: 0.595, radius_m: 0.02}
  - {name: gate 3 outside, angle_deg: 165, distance_m: 0.805, radius_m: 0.02}
