# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_wheel_loader_accel.yaml.
# Tuned: P*, I*, D* of boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: cnh_621f_class_wheel_loader
feedback: acceleration
hp_cutoff_hz: 0.5
lp_cutoff_hz: 5.0
valve_overlap: 0.05
lowering_balance: {area_ratio: 0.778, margin_bar: 20.0}
sections:
  boom:
    axes:
      load_kg: [0.0, 2250.0, 4500.0]
    raise:
      P: [0.000260635840337399, -0.014298141795437903, -0.009336443212900548]
      I: [2.747330837139283, 2.583852058032143, 2.2308119518725964]
      D: [-0.005672299613935535, -0.004767474755555973, -0.006493796412021158]
    lower:
      P: [0.000260635840337399, -0.014298141795437903, -0.009336443212900548]
      I: [2.747330837139283, 2.583852058032143, 2.2308119518725964]
      D: [-0.005672299613935535, -0.004767474755555973, -0.006493796412021158]
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.5, limit: 0.3}
rest_watch: {travel_deg: 5.0, creep_deg: 1.0, settle_s: 1.0, withdraw_s: 0.2, one_way: false, hold_deg: 5.0}
tuning:
  plan: tuning_wheel_loader_accel.yaml
  section: boom
  cost:
    kind: integral_abs
    targets: [accelerometer.cab]
  tuned_gains: [P, I, D]
  delay_samples: 1
  authority: 0.5
  gain_bounds:
    P: [-0.06, 0.03]
    I: [-1.0, 5.0]
    D: [-0.012, 0.004]
  points:
  - episode: drive_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: 0.000260635840337399, I: 2.747330837139283, D: -0.005672299613935535}
    cost: 12.199209999998782
    open_loop_cost: 17.728319999998217
    reduction_pct: 31.19
    iterations: 43
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.000001
      open_loop: {f_hz: 17.719, zeta: 0.0305}
      closed_loop: {f_hz: 2.067, zeta: 0.0524}
    flagged: false
    tuned: true
  - episode: drive_2250kg
    direction: raise
    load_kg: 2250.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.014298141795437903, I: 2.583852058032143, D: -0.004767474755555973}
    cost: 10.438159999998973
    open_loop_cost: 16.850389999998303
    reduction_pct: 38.05
    iterations: 43
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.000003
      open_loop: {f_hz: 13.495, zeta: 0.0267}
      closed_loop: {f_hz: 1.557, zeta: 0.0396}
    flagged: false
    tuned: true
  - episode: drive_4500kg
    direction: raise
    load_kg: 4500.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.009336443212900548, I: 2.2308119518725964, D: -0.006493796412021158}
    cost: 9.796729999998977
    open_loop_cost: 13.045369999998652
    reduction_pct: 24.9
    iterations: 50
    converged: false
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 11.782, zeta: 0.0242}
      closed_loop: {f_hz: 1.3, zeta: 0.0295}
    flagged: false
    tuned: true
