# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_wheel_loader.yaml.
# Tuned: P*, D* of boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: cnh_621f_class_wheel_loader
feedback: raise_pressure
hp_cutoff_hz: 0.5
sections:
  boom:
    axes:
      load_kg: [0.0, 2250.0, 4500.0]
    raise:
      P: [0.006906017745797299, 0.030617708894865817, 0.00027446497272232487]
      I: [0.0, 0.0, 0.0]
      D: [-0.0028295359691763453, -0.002793053777703616, -0.001914227366262799]
    lower:
      P: [0.006906017745797299, 0.030617708894865817, 0.00027446497272232487]
      I: [0.0, 0.0, 0.0]
      D: [-0.0028295359691763453, -0.002793053777703616, -0.001914227366262799]
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.1, limit: 0.15}
rest_watch: {travel_deg: 5.0, creep_deg: 1.0, settle_s: 1.0, withdraw_s: 0.2, one_way: false, hold_deg: 5.0}
tuning:
  plan: tuning_wheel_loader.yaml
  section: boom
  cost:
    kind: integral_abs
    targets: [accelerometer.cab]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.5
  gain_bounds:
    P: [-0.08, 0.04]
    D: [-0.004, 0.004]
  points:
  - episode: drive_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: 0.006906017745797299, D: -0.0028295359691763453}
    cost: 17.393079999998253
    open_loop_cost: 17.731699999998217
    reduction_pct: 1.91
    iterations: 32
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.000001
      open_loop: {f_hz: 17.719, zeta: 0.0305}
      closed_loop: {f_hz: 22.189, zeta: 0.0314}
    flagged: false
    tuned: true
  - episode: drive_2250kg
    direction: raise
    load_kg: 2250.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: 0.030617708894865817, D: -0.002793053777703616}
    cost: 15.97034999999839
    open_loop_cost: 16.854879999998303
    reduction_pct: 5.25
    iterations: 37
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.000005
      open_loop: {f_hz: 13.495, zeta: 0.0267}
      closed_loop: {f_hz: 1.566, zeta: 0.0273}
    flagged: false
    tuned: true
  - episode: drive_4500kg
    direction: raise
    load_kg: 4500.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: 0.00027446497272232487, D: -0.001914227366262799}
    cost: 11.856159999998772
    open_loop_cost: 13.054199999998652
    reduction_pct: 9.18
    iterations: 45
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 11.782, zeta: 0.0242}
      closed_loop: {f_hz: 1.311, zeta: 0.0303}
    flagged: false
    tuned: true
