# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_wheel_loader_transport.yaml.
# Tuned: P*, D* of boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: cnh_621f_class_wheel_loader
feedback: raise_pressure
hp_cutoff_hz: 0.5
lp_cutoff_hz: 2.0
valve_overlap: 0.05
sections:
  boom:
    axes:
      load_kg: [0.0, 2250.0, 4500.0]
    raise:
      P: [-0.3480562673224036, -0.3770824547161153, -0.3476612869938611]
      I: [0.0, 0.0, 0.0]
      D: [-0.0009782919832681926, -0.000726487313640533, 0.0019361432726888034]
    lower:
      P: [-0.3480562673224036, -0.3770824547161153, -0.3476612869938611]
      I: [0.0, 0.0, 0.0]
      D: [-0.0009782919832681926, -0.000726487313640533, 0.0019361432726888034]
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.1, limit: 0.15}
rest_watch: {travel_deg: 5.0, creep_deg: 1.0, settle_s: 1.0, withdraw_s: 0.2, one_way: false, hold_deg: 5.0}
tuning:
  plan: tuning_wheel_loader_transport.yaml
  section: boom
  cost:
    kind: integral_abs
    targets: [accelerometer.bucket]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.5
  gain_bounds:
    P: [-0.6, 0.1]
    D: [-0.004, 0.004]
  points:
  - episode: drive_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.3480562673224036, D: -0.0009782919832681926}
    cost: 22.183839999997755
    open_loop_cost: 26.908209999997233
    reduction_pct: 17.56
    iterations: 46
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 17.719, zeta: 0.0305}
      closed_loop: {f_hz: 17.631, zeta: 0.0313}
    flagged: false
    tuned: true
  - episode: drive_2250kg
    direction: raise
    load_kg: 2250.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.3770824547161153, D: -0.000726487313640533}
    cost: 12.538909999998717
    open_loop_cost: 19.714159999997936
    reduction_pct: 36.4
    iterations: 42
    converged: true
    note: 'the best gains were flagged by the stability check: iteration 28''s, the best that passes, written'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 13.495, zeta: 0.0267}
      closed_loop: {f_hz: 13.311, zeta: 0.0219}
    flagged: false
    tuned: true
  - episode: drive_4500kg
    direction: raise
    load_kg: 4500.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.3476612869938611, D: 0.0019361432726888034}
    cost: 8.935089999999079
    open_loop_cost: 14.026089999998522
    reduction_pct: 36.3
    iterations: 49
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.00001
      open_loop: {f_hz: 11.782, zeta: 0.0242}
      closed_loop: {f_hz: 11.55, zeta: 0.0227}
    flagged: false
    tuned: true
