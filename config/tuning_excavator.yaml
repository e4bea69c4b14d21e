# Tuning plan of the excavator's boom (config/excavator.yaml): its motions and, above all, its stops.
#
# Every load_kg x angle_deg of `axes` is one scheduling point per tuned table, tuned on its own
# episode by extremum seeking from zero gains. Run (about 8 minutes on 2 cores):
#     tuner offline tuning_excavator --out out/tuning_excavator --write config/gain_schedule_excavator.yaml --force
description: >-
  Boom of the compact excavator (the arm and bucket lumped into it), pressure feedback (p_WR - p_WL, MPa). The stop is what an operator
  feels: the lever goes back to zero after a second at full lever and the boom rings on its oil
  springs (4-7 Hz). The rest tables (rest_after_raise, rest_after_lower) are tuned on those stops,
  their cost over 2.5 s from the lever's return to zero; the moving tables (raise, lower) on the
  full-lever motion itself, as the crane's are. Target: the bucket accelerometer's reading high-passed
  at 0.5 Hz (Eq. 9.3), plus, for a stop, where the boom ends against the open loop beyond 0.3 deg
  (a damped stop must leave the boom where the operator stopped it), and for a motion the travel
  lost beyond 1 %. The valve has no counterbalance valves between it and the cylinder, so the
  workport sensors see the chambers ring.
machine: excavator
section: boom
feedback: pressure
hp_cutoff_hz: 1.0
supervisor: {authority: 0.3, slew_rate: 20.0}
# sample-to-command latency of the node graph: 1 sample (2 ms) more than in-process
delay_samples: 1
# the rest tables were tuned before the controller held a stop to its release angle: held at 0.3 deg
# (the default hold_deg), the 45 deg / 0 kg stop after a lowering ended 0.35 deg off the open loop's
# angle (0.3 allowed) and the 45 deg / 500 kg one after a raise restarted for two samples 2.6 s after
# the release; the hold stays at its ceiling until the plan is tuned again with it
rest_watch: {hold_deg: 5.0}
# share of the valve's full opening per MPa (P*), per MPa/s (D*); start 0. `scale`: a second search
# in asinh(gain / scale) units, fine near zero; each point keeps the better search.
gains:
  P: {lower: -0.3, upper: 0.1, scale: 0.02}
  D: {lower: -0.004, upper: 0.004, scale: 0.0005}
extremum_seeking: {alpha: 0.4, gamma: 2.0, phi: -0.3, alpha_decay: 0.97, alpha_min: 0.03, max_step: 0.15}
iterations: {max: 120, min: 40, window: 20, tolerance: 0.01}
on_flagged: safe
directions: [raise, lower, rest_after_raise, rest_after_lower]
# a motion's cost: its vibration and the travel lost beyond 1 %: a lowering at full lever from 45 deg
# moves the boom about 25 deg in an episode, so 1 % keeps what a damped motion loses below the 0.3 deg
# a stop after it may end off the open loop's angle (with 2 % the lowering's gains alone took 0.5 deg)
cost:
  kind: weighted
  terms:
  - [1.0, {kind: integral_abs, target: accelerometer, highpass_hz: 0.5}]
  - [20.0, {kind: travel_loss, target: angle, tolerance: 0.01}]
axes:
  load_kg: [0, 250, 500]
  angle_deg: [25, 45]
episodes:
  raise_25:
    direction: raise
    angle_deg: 25
    profile: {duration_s: 1.8, commands: {boom: [[0.0, 0.0], [0.3, 1.0]]}}
  raise_45:
    direction: raise
    angle_deg: 45
    profile: {duration_s: 1.8, commands: {boom: [[0.0, 0.0], [0.3, 1.0]]}}
  lower_25:
    direction: lower
    angle_deg: 25
    profile: {duration_s: 1.1, commands: {boom: [[0.0, 0.0], [0.3, -1.0]]}}
  lower_45:
    direction: lower
    angle_deg: 45
    profile: {duration_s: 1.8, commands: {boom: [[0.0, 0.0], [0.3, -1.0]]}}
  stop_after_raise_25: &stop_raise
    direction: rest_after_raise
    angle_deg: 25
    profile: {duration_s: 3.8, commands: {boom: [[0.0, 0.0], [0.3, 1.0], [1.3, 0.0]]}}
    cost: &stop_cost
      kind: weighted
      terms:
      - [1.0, {kind: integral_abs, target: accelerometer, highpass_hz: 0.5}]
      - [5.0, {kind: final_offset, target: angle, tolerance: 0.3}]
  stop_after_raise_45:
    <<: *stop_raise
    angle_deg: 45
  stop_after_lower_25:         # half a second: a second's lowering from 25 deg would end near the end stop
    direction: rest_after_lower
    angle_deg: 25
    profile: {duration_s: 3.3, commands: {boom: [[0.0, 0.0], [0.3, -1.0], [0.8, 0.0]]}}
    cost: *stop_cost
  stop_after_lower_45:
    direction: rest_after_lower
    angle_deg: 45
    profile: {duration_s: 3.8, commands: {boom: [[0.0, 0.0], [0.3, -1.0], [1.3, 0.0]]}}
    cost: *stop_cost
