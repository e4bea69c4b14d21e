# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_excavator.yaml.
# Tuned: P*, D* of boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: compact_excavator_5t_class
feedback: pressure
hp_cutoff_hz: 1.0
sections:
  boom:
    axes:
      load_kg: [0.0, 250.0, 500.0]
      angle_deg: [25.0, 45.0]
    raise:
      P:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, -0.08730762531610431]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0015422857809592706]
    lower:
      P:
      - [0.0, -0.02717426100089642]
      - [-0.014660352007601324, -0.048369983895428084]
      - [-0.025126651365352044, 0.0]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [0.0, -0.0007524514501862851]
      - [-5.0776966180903034e-05, -8.176348356589667e-05]
      - [-0.00030485144873790716, 0.0]
    rest_after_raise:
      P:
      - [-0.0633286108690152, -0.0643078575487367]
      - [-0.13240042466589774, -0.08173705500269743]
      - [-0.13557218215365893, -0.10244817827293379]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.0030956814479383104, -0.0016277034906935612]
      - [-0.0019227920930307897, -0.0013608060409812989]
      - [-0.0013442418775224377, -0.001031051652499273]
    rest_after_lower:
      P:
      - [0.04004133014554963, -0.032639050781087364]
      - [-0.017474207512805442, -0.10060140987143176]
      - [-0.09234256025483505, -0.1078683719698398]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.0028182918568894545, -0.002815464349396369]
      - [-0.0037605454956035774, -0.002667829122029231]
      - [-0.002756987056239649, -0.0012962690974038338]
rest_watch: {travel_deg: 3.0, creep_deg: 0.1, settle_s: 1.0, withdraw_s: 0.2, one_way: true, hold_deg: 5.0}
tuning:
  plan: tuning_excavator.yaml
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
  - episode: raise_25_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 86
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.737 against 0.740; every good candidate was flagged by the
      stability check: zero gains written'
    stability:
      lever: 0.849
      stable: true
      flagged: false
      max_abs_z: 1.000139
      open_loop: {f_hz: 6.674, zeta: 0.4785}
      closed_loop: {f_hz: 6.674, zeta: 0.4785}
    flagged: false
    tuned: true
  - episode: raise_45_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 60
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: 0.849
      stable: true
      flagged: false
      max_abs_z: 1.00027
      open_loop: {f_hz: 4.555, zeta: 0.3262}
      closed_loop: {f_hz: 4.555, zeta: 0.3262}
    flagged: false
    tuned: true
  - episode: raise_25_250kg
    direction: raise
    load_kg: 250.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 98
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.678 against 0.689; every good candidate was flagged by the
      stability check: zero gains written'
    stability:
      lever: 0.849
      stable: true
      flagged: false
      max_abs_z: 1.000154
      open_loop: {f_hz: 5.524, zeta: 0.175}
      closed_loop: {f_hz: 5.524, zeta: 0.175}
    flagged: false
    tuned: true
  - episode: raise_45_250kg
    direction: raise
    load_kg: 250.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 81
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: 0.849
      stable: true
      flagged: false
      max_abs_z: 1.000217
      open_loop: {f_hz: 2.581, zeta: 0.411}
      closed_loop: {f_hz: 2.581, zeta: 0.411}
    flagged: false
    tuned: true
  - episode: raise_25_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 72
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: 0.849
      stable: true
      flagged: false
      max_abs_z: 1.000129
      open_loop: {f_hz: 3.173, zeta: 0.4167}
      closed_loop: {f_hz: 3.173, zeta: 0.4167}
    flagged: false
    tuned: true
  - episode: raise_45_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.08730762531610431, D: 0.0015422857809592706}
    cost: 0.7149216424075571
    open_loop_cost: 1.0
    reduction_pct: 28.51
    iterations: 81
    converged: true
    note: 'the best gains were flagged by the stability check: iteration 68''s, the best that passes, written'
    stability:
      lever: 0.849
      stable: true
      flagged: false
      max_abs_z: 1.000195
      open_loop: {f_hz: 2.131, zeta: 0.3407}
      closed_loop: {f_hz: 11.32, zeta: 0.341}
    flagged: false
    tuned: true
  - episode: lower_25_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 93
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.820 against 0.833; every good candidate was flagged by the
      stability check: zero gains written'
    stability:
      lever: -0.849
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 9.078, zeta: 0.3143}
      closed_loop: {f_hz: 9.078, zeta: 0.3143}
    flagged: false
    tuned: true
  - episode: lower_45_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.02717426100089642, D: -0.0007524514501862851}
    cost: 0.8397598544535794
    open_loop_cost: 1.0
    reduction_pct: 16.02
    iterations: 66
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.840 against 0.861'
    stability:
      lever: -0.849
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 6.279, zeta: 0.286}
      closed_loop: {f_hz: 21.179, zeta: 0.3777}
    flagged: false
    tuned: true
  - episode: lower_25_250kg
    direction: lower
    load_kg: 250.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: -0.014660352007601324, D: -5.0776966180903034e-05}
    cost: 0.929611605862175
    open_loop_cost: 1.0
    reduction_pct: 7.04
    iterations: 64
    converged: true
    note: 'the best gains were flagged by the stability check: iteration 2''s, the best that passes, written'
    stability:
      lever: -0.849
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 6.89, zeta: 0.3693}
      closed_loop: {f_hz: 7.529, zeta: 0.464}
    flagged: false
    tuned: true
  - episode: lower_45_250kg
    direction: lower
    load_kg: 250.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.048369983895428084, D: -8.176348356589667e-05}
    cost: 0.7307862564269753
    open_loop_cost: 1.0
    reduction_pct: 26.92
    iterations: 81
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.731 against 0.737'
    stability:
      lever: -0.849
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 4.743, zeta: 0.3014}
      closed_loop: {f_hz: 17.607, zeta: 0.6104}
    flagged: false
    tuned: true
  - episode: lower_25_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: -0.025126651365352044, D: -0.00030485144873790716}
    cost: 0.8902512881210536
    open_loop_cost: 1.0
    reduction_pct: 10.97
    iterations: 83
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.890 against 0.911'
    stability:
      lever: -0.849
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 5.747, zeta: 0.414}
      closed_loop: {f_hz: 19.002, zeta: 0.5282}
    flagged: false
    tuned: true
  - episode: lower_45_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 52
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: -0.849
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 3.911, zeta: 0.3339}
      closed_loop: {f_hz: 3.911, zeta: 0.3339}
    flagged: false
    tuned: true
  - episode: stop_after_raise_25_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: -0.0633286108690152, D: -0.0030956814479383104}
    cost: 0.19627158388155944
    open_loop_cost: 1.0
    reduction_pct: 80.37
    iterations: 66
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 8.363, zeta: 0.0445}
      closed_loop: {f_hz: 8.008, zeta: 0.2584}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.7095
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_raise_45_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.0643078575487367, D: -0.0016277034906935612}
    cost: 0.1337474743423437
    open_loop_cost: 1.0
    reduction_pct: 86.63
    iterations: 72
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 7.183, zeta: 0.038}
      closed_loop: {f_hz: 7.057, zeta: 0.2868}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.1608
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_raise_25_250kg
    direction: rest_after_raise
    load_kg: 250.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: -0.13240042466589774, D: -0.0019227920930307897}
    cost: 0.1427066464810052
    open_loop_cost: 1.0
    reduction_pct: 85.73
    iterations: 51
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 6.454, zeta: 0.0341}
      closed_loop: {f_hz: 6.657, zeta: 0.2018}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.1327
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_raise_45_250kg
    direction: rest_after_raise
    load_kg: 250.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.08173705500269743, D: -0.0013608060409812989}
    cost: 0.11640873954189594
    open_loop_cost: 1.0
    reduction_pct: 88.36
    iterations: 73
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.116 against 0.117'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 5.536, zeta: 0.0292}
      closed_loop: {f_hz: 5.506, zeta: 0.262}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.0448
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_raise_25_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: -0.13557218215365893, D: -0.0013442418775224377}
    cost: 0.12061414333567844
    open_loop_cost: 1.0
    reduction_pct: 87.94
    iterations: 55
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.121 against 0.121'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 5.454, zeta: 0.0287}
      closed_loop: {f_hz: 5.614, zeta: 0.1664}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.0547
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_raise_45_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.10244817827293379, D: -0.001031051652499273}
    cost: 0.10553057814169019
    open_loop_cost: 1.0
    reduction_pct: 89.45
    iterations: 64
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.106 against 0.106'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 4.672, zeta: 0.0246}
      closed_loop: {f_hz: 4.744, zeta: 0.3039}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.0257
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_25_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: 0.04004133014554963, D: -0.0028182918568894545}
    cost: 0.16580333691538718
    open_loop_cost: 1.0
    reduction_pct: 83.42
    iterations: 62
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 8.363, zeta: 0.0445}
      closed_loop: {f_hz: 7.564, zeta: 0.1445}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.939
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_45_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.032639050781087364, D: -0.002815464349396369}
    cost: 0.1796024743478378
    open_loop_cost: 1.0
    reduction_pct: 82.04
    iterations: 40
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 7.183, zeta: 0.038}
      closed_loop: {f_hz: 6.109, zeta: 0.2529}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.7051
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_25_250kg
    direction: rest_after_lower
    load_kg: 250.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: -0.017474207512805442, D: -0.0037605454956035774}
    cost: 0.1435869709875945
    open_loop_cost: 1.0
    reduction_pct: 85.64
    iterations: 45
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 6.454, zeta: 0.0341}
      closed_loop: {f_hz: 5.907, zeta: 0.1347}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.2112
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_45_250kg
    direction: rest_after_lower
    load_kg: 250.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.10060140987143176, D: -0.002667829122029231}
    cost: 0.13330850591506066
    open_loop_cost: 1.0
    reduction_pct: 86.67
    iterations: 59
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 5.536, zeta: 0.0292}
      closed_loop: {f_hz: 4.924, zeta: 0.3196}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.1043
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_25_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 25.0
    gains: {P: -0.09234256025483505, D: -0.002756987056239649}
    cost: 0.12821571812170082
    open_loop_cost: 1.0
    reduction_pct: 87.18
    iterations: 65
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 5.454, zeta: 0.0287}
      closed_loop: {f_hz: 5.282, zeta: 0.1471}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.0732
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_45_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 45.0
    gains: {P: -0.1078683719698398, D: -0.0012962690974038338}
    cost: 0.1265748762795857
    open_loop_cost: 1.0
    reduction_pct: 87.34
    iterations: 70
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.127 against 0.127'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 4.672, zeta: 0.0246}
      closed_loop: {f_hz: 4.628, zeta: 0.3222}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.042
      linear_flagged: false
    flagged: false
    tuned: true
