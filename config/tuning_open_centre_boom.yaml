# Tuning plan of the second plant's boom as its data sheet describes it (config/open_centre_boom.yaml):
# the schedule a commissioning engineer gets from the suite for a machine it has no model of. Its
# motions and its stops, tuned in-process on the description; bench/rest_hold.py runs the result on
# the plant itself (hydrodamp_second_plant), which the description does not describe exactly. Run
# (about 4 minutes on 2 cores):
#     tuner offline tuning_open_centre_boom --out out/tuning_open_centre_boom --write config/gain_schedule_open_centre_boom.yaml --force
description: >-
  Boom on an open-centre valve without counterbalance valves, pressure feedback (p_WR - p_WL, MPa).
  The stop: the lever back to zero after a second at full lever; the rest tables are tuned on it
  over 2.5 s from the lever's return to zero, the moving tables on the full-lever motion. Target: the
  tip accelerometer high-passed at 0.5 Hz, plus for a stop where the boom ends against the open loop
  beyond 0.2 deg and how far it moves over the last second beyond the open loop's own drift.
machine: open_centre_boom
section: boom
feedback: pressure
hp_cutoff_hz: 1.0
supervisor: {authority: 0.3, slew_rate: 20.0}
delay_samples: 1
gains:
  P: {lower: -0.3, upper: 0.1, scale: 0.02}
  D: {lower: -0.004, upper: 0.004, scale: 0.0005}
extremum_seeking: {alpha: 0.4, gamma: 2.0, phi: -0.3, alpha_decay: 0.97, alpha_min: 0.03, max_step: 0.15}
iterations: {max: 100, min: 40, window: 20, tolerance: 0.01}
on_flagged: safe
directions: [raise, lower, rest_after_raise, rest_after_lower]
cost:
  kind: weighted
  terms:
  - [1.0, {kind: integral_abs, target: accelerometer, highpass_hz: 0.5}]
  - [20.0, {kind: travel_loss, target: angle, tolerance: 0.01}]
axes:
  load_kg: [0, 400]
  angle_deg: [35]
episodes:
  raise_35:
    direction: raise
    angle_deg: 35
    profile: {duration_s: 1.8, commands: {boom: [[0.0, 0.0], [0.3, 1.0]]}}
  lower_35:
    direction: lower
    angle_deg: 35
    profile: {duration_s: 1.3, commands: {boom: [[0.0, 0.0], [0.3, -1.0]]}}
  stop_after_raise_35:
    direction: rest_after_raise
    angle_deg: 35
    profile: {duration_s: 3.8, commands: {boom: [[0.0, 0.0], [0.3, 1.0], [1.3, 0.0]]}}
    cost: &stop_cost
      kind: weighted
      terms:
      - [1.0, {kind: integral_abs, target: accelerometer, highpass_hz: 0.5}]
      - [5.0, {kind: final_offset, target: angle, tolerance: 0.2}]
  stop_after_lower_35:
    direction: rest_after_lower
    angle_deg: 35
    profile: {duration_s: 3.8, commands: {boom: [[0.0, 0.0], [0.3, -1.0], [1.3, 0.0]]}}
    cost: *stop_cost
