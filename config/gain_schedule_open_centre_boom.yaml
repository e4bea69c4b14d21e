# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_open_centre_boom.yaml.
# Tuned: P*, D* of boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: open_centre_boom_datasheet
feedback: pressure
hp_cutoff_hz: 1.0
sections:
  boom:
    axes:
      load_kg: [0.0, 400.0]
      angle_deg: [35.0]
    raise:
      P:
      - [-0.17189367830585556]
      - [-0.09355322669746587]
      I:
      - [0.0]
      - [0.0]
      D:
      - [0.003899879374039999]
      - [0.003982650043502801]
    lower:
      P:
      - [-0.07101950889397682]
      - [0.0]
      I:
      - [0.0]
      - [0.0]
      D:
      - [-0.0005165995951797691]
      - [0.0]
    rest_after_raise:
      P:
      - [-0.06342274060378222]
      - [-0.10385134949922606]
      I:
      - [0.0]
      - [0.0]
      D:
      - [-0.0007644681399997727]
      - [-0.0007070746033979612]
    rest_after_lower:
      P:
      - [-0.019801054530955292]
      - [-0.05673788410869195]
      I:
      - [0.0]
      - [0.0]
      D:
      - [-0.001807122970136732]
      - [-0.0016499003133939093]
tuning:
  plan: tuning_open_centre_boom.yaml
  section: boom
  cost:
    kind: weighted
    targets: [accelerometer, angle]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.3
  gain_bounds:
    P: [-0.3, 0.1]
    D: [-0.004, 0.004]
  points:
  - episode: raise_35_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: -0.17189367830585556, D: 0.003899879374039999}
    cost: 0.7240393308340213
    open_loop_cost: 1.0
    reduction_pct: 27.6
    iterations: 83
    converged: true
    stability:
      lever: 0.919
      stable: true
      flagged: false
      max_abs_z: 1.000085
      open_loop: {f_hz: 4.721, zeta: 0.1124}
      closed_loop: {f_hz: 4.658, zeta: 0.1402}
    flagged: false
    tuned: true
  - episode: raise_35_400kg
    direction: raise
    load_kg: 400.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: -0.09355322669746587, D: 0.003982650043502801}
    cost: 0.7561619910761119
    open_loop_cost: 1.0
    reduction_pct: 24.38
    iterations: 87
    converged: true
    stability:
      lever: 0.919
      stable: true
      flagged: false
      max_abs_z: 1.000388
      open_loop: {f_hz: 3.714, zeta: 0.1259}
      closed_loop: {f_hz: 3.676, zeta: 0.145}
    flagged: false
    tuned: true
  - episode: lower_35_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: -0.07101950889397682, D: -0.0005165995951797691}
    cost: 0.836453975293782
    open_loop_cost: 1.0
    reduction_pct: 16.35
    iterations: 40
    converged: true
    note: 'the best gains were flagged by the stability check and so were the next 11: the best backed off to 0.5
      x, which passes, written'
    stability:
      lever: -0.899
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 5.963, zeta: 0.4081}
      closed_loop: {f_hz: 16.48, zeta: 0.4939}
    flagged: false
    tuned: true
  - episode: lower_35_400kg
    direction: lower
    load_kg: 400.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 53
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: -0.899
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 18.0, zeta: 0.75}
      closed_loop: {f_hz: 18.0, zeta: 0.75}
    flagged: false
    tuned: true
  - episode: stop_after_raise_35_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: -0.06342274060378222, D: -0.0007644681399997727}
    cost: 0.18320214643841548
    open_loop_cost: 1.0
    reduction_pct: 81.68
    iterations: 76
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.359253
      open_loop: {f_hz: 7.238, zeta: 0.0525}
      closed_loop: {f_hz: 1.641, zeta: 0.2889}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.2095
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_35_400kg
    direction: rest_after_raise
    load_kg: 400.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: -0.10385134949922606, D: -0.0007070746033979612}
    cost: 0.2591545382746676
    open_loop_cost: 1.0
    reduction_pct: 74.08
    iterations: 56
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.259 against 0.260'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.423185
      open_loop: {f_hz: 5.589, zeta: 0.0569}
      closed_loop: {f_hz: 1.126, zeta: 0.3059}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.0583
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_35_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: -0.019801054530955292, D: -0.001807122970136732}
    cost: 0.15970892111468535
    open_loop_cost: 1.0
    reduction_pct: 84.03
    iterations: 85
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.408489
      open_loop: {f_hz: 7.238, zeta: 0.0525}
      closed_loop: {f_hz: 1.725, zeta: 0.2775}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.5021
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_35_400kg
    direction: rest_after_lower
    load_kg: 400.0
    current: 1.0
    angle_deg: 35.0
    gains: {P: -0.05673788410869195, D: -0.0016499003133939093}
    cost: 0.2158941029691709
    open_loop_cost: 1.0
    reduction_pct: 78.41
    iterations: 100
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.216 against 0.229'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.457786
      open_loop: {f_hz: 5.589, zeta: 0.0569}
      closed_loop: {f_hz: 1.14, zeta: 0.3074}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.1326
      linear_flagged: true
    flagged: false
    tuned: true
