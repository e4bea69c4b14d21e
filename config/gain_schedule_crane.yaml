# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_crane.yaml.
# Tuned: P*, D* of outer_boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: atlas_125_class_crane
feedback: pressure
hp_cutoff_hz: 1.0
sections:
  main_boom:
    axes: {}
    raise: {P: 0.0, I: 0.0, D: 0.0}
    lower: {P: 0.0, I: 0.0, D: 0.0}
  outer_boom:
    axes:
      load_kg: [0.0, 500.0, 1000.0]
      current: [0.8, 1.0]
      angle_deg: [100.0, 130.0]
    raise:
      P:
      - - [-0.013923476206230682, -0.00994378934784458]
        - [-0.18677591779292402, -0.12484235418995158]
      - - [-0.0037918840227961323, -0.005164554583308849]
        - [-0.06897459025716036, -0.1391297996998557]
      - - [-0.005197390180844628, 0.0004797785098489939]
        - [-0.12021391558175064, -0.07086572810667706]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [-0.00043078829878383186, -5.0776966180903034e-05]
        - [0.0005625479141071856, -0.00031695383922151446]
      - - [0.00010555015470751765, 0.0004985123031411026]
        - [0.000861793658118709, 0.0008337126559303497]
      - - [0.00011703836678820526, 0.0008681755402500595]
        - [0.001629262811770695, 0.003840597528704864]
    lower:
      P:
      - - [-0.025032952518912008, -0.03217604204826416]
        - [-0.15224023671912554, -0.13143875883692194]
      - - [-0.030587342966950128, 0.0]
        - [-0.19916680137261933, -0.19946471173679828]
      - - [-0.03574349935455234, 0.0]
        - [-0.19995038617067612, 0.0]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [-0.0006955403413105283, -0.0007814793685532586]
        - [-0.0011619570957210272, -0.001040611053731343]
      - - [-0.00036129343704073986, 0.0]
        - [0.0016595916114159235, -0.0008963515576253484]
      - - [0.0007340485716456284, 0.0]
        - [0.000664568105208272, 0.0]
    rest_after_raise:
      P:
      - [0.014581907173742123, 0.0207297267359377]
      - [0.01307134819691093, 0.0]
      - [0.028376881016787987, -0.014182644431395292]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.0008456554059592703, 0.0006766952386956572]
      - [-0.0010273080405829558, 0.0]
      - [-0.0038100187687371994, -0.00020002730749188485]
    rest_after_lower:
      P:
      - [0.024185157731486467, 0.0076252109715164666]
      - [-0.005892083092194233, 0.04389471344435436]
      - [0.0, 0.010554222068043661]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [0.00032368760711225, -0.0010601969126462192]
      - [3.822770177720869e-05, -0.002406987266329685]
      - [0.0, -4.209111297933538e-05]
tuning:
  plan: tuning_crane.yaml
  section: outer_boom
  cost:
    kind: weighted
    targets: [accelerometer, angle]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.3
  gain_bounds:
    P: [-0.2, 0.2]
    D: [-0.004, 0.004]
  points:
  - episode: raise_100_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.013923476206230682, D: -0.00043078829878383186}
    cost: 0.26960148781008364
    open_loop_cost: 1.0
    reduction_pct: 73.04
    iterations: 91
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.270 against 0.296'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.711, zeta: 0.1076}
      closed_loop: {f_hz: 2.656, zeta: 0.2255}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.00994378934784458, D: -5.0776966180903034e-05}
    cost: 0.3616726825305703
    open_loop_cost: 1.0
    reduction_pct: 63.83
    iterations: 88
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.362 against 0.387'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000116
      open_loop: {f_hz: 3.807, zeta: 0.0402}
      closed_loop: {f_hz: 3.87, zeta: 0.0743}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.18677591779292402, D: 0.0005625479141071856}
    cost: 0.3353328886692672
    open_loop_cost: 1.0
    reduction_pct: 66.47
    iterations: 83
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.711, zeta: 0.1023}
      closed_loop: {f_hz: 2.631, zeta: 0.1099}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.12484235418995158, D: -0.00031695383922151446}
    cost: 0.35828073702956786
    open_loop_cost: 1.0
    reduction_pct: 64.17
    iterations: 63
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000089
      open_loop: {f_hz: 3.787, zeta: 0.0367}
      closed_loop: {f_hz: 3.742, zeta: 0.0417}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.0037918840227961323, D: 0.00010555015470751765}
    cost: 0.4844994579704038
    open_loop_cost: 1.0
    reduction_pct: 51.55
    iterations: 91
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.484 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 8.502, zeta: 0.1249}
      closed_loop: {f_hz: 8.51, zeta: 0.1219}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.005164554583308849, D: 0.0004985123031411026}
    cost: 0.4556812711068228
    open_loop_cost: 1.0
    reduction_pct: 54.43
    iterations: 103
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.456 against 0.476'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.00031
      open_loop: {f_hz: 1.794, zeta: 0.1242}
      closed_loop: {f_hz: 9.886, zeta: 0.1722}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.06897459025716036, D: 0.000861793658118709}
    cost: 0.35760935766336077
    open_loop_cost: 1.0
    reduction_pct: 64.24
    iterations: 85
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.358 against 0.373'
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000017
      open_loop: {f_hz: 2.788, zeta: 0.0647}
      closed_loop: {f_hz: 2.772, zeta: 0.0682}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.1391297996998557, D: 0.0008337126559303497}
    cost: 0.42877337086459166
    open_loop_cost: 1.0
    reduction_pct: 57.12
    iterations: 74
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000329
      open_loop: {f_hz: 1.782, zeta: 0.1155}
      closed_loop: {f_hz: 1.677, zeta: 0.115}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.005197390180844628, D: 0.00011703836678820526}
    cost: 0.3912439740509272
    open_loop_cost: 1.0
    reduction_pct: 60.88
    iterations: 129
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.391 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000047
      open_loop: {f_hz: 1.576, zeta: 0.0996}
      closed_loop: {f_hz: 4.863, zeta: 0.2062}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: 0.0004797785098489939, D: 0.0008681755402500595}
    cost: 0.5782609106922619
    open_loop_cost: 1.0
    reduction_pct: 42.17
    iterations: 98
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.578 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000164
      open_loop: {f_hz: 1.299, zeta: 0.072}
      closed_loop: {f_hz: 1.549, zeta: 0.1116}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.12021391558175064, D: 0.001629262811770695}
    cost: 0.2584494753097675
    open_loop_cost: 1.0
    reduction_pct: 74.16
    iterations: 89
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000055
      open_loop: {f_hz: 1.569, zeta: 0.0951}
      closed_loop: {f_hz: 1.504, zeta: 0.0926}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.07086572810667706, D: 0.003840597528704864}
    cost: 0.5084304113306328
    open_loop_cost: 1.0
    reduction_pct: 49.16
    iterations: 74
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000179
      open_loop: {f_hz: 1.298, zeta: 0.0697}
      closed_loop: {f_hz: 1.278, zeta: 0.0704}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.025032952518912008, D: -0.0006955403413105283}
    cost: 0.31993002207844407
    open_loop_cost: 1.0
    reduction_pct: 68.01
    iterations: 83
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.320 against 0.358'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000091
      open_loop: {f_hz: 4.42, zeta: 0.0373}
      closed_loop: {f_hz: 10.312, zeta: 0.1251}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.03217604204826416, D: -0.0007814793685532586}
    cost: 0.29952736314105477
    open_loop_cost: 1.0
    reduction_pct: 70.05
    iterations: 114
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.300 against 0.309'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000074
      open_loop: {f_hz: 4.249, zeta: -0.0098}
      closed_loop: {f_hz: 12.064, zeta: 0.0639}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.15224023671912554, D: -0.0011619570957210272}
    cost: 0.7101427895435084
    open_loop_cost: 1.0
    reduction_pct: 28.99
    iterations: 72
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000105
      open_loop: {f_hz: 3.94, zeta: 0.0483}
      closed_loop: {f_hz: 3.763, zeta: 0.0606}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.13143875883692194, D: -0.001040611053731343}
    cost: 0.6615768224631574
    open_loop_cost: 1.0
    reduction_pct: 33.84
    iterations: 60
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000013
      open_loop: {f_hz: 4.411, zeta: -0.0015}
      closed_loop: {f_hz: 4.331, zeta: 0.0102}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.030587342966950128, D: -0.00036129343704073986}
    cost: 0.3514471857276278
    open_loop_cost: 1.0
    reduction_pct: 64.86
    iterations: 125
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.351 against 0.353'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000181
      open_loop: {f_hz: 2.535, zeta: 0.0715}
      closed_loop: {f_hz: 7.043, zeta: 0.1732}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 114
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000059
      open_loop: {f_hz: 2.272, zeta: 0.0643}
      closed_loop: {f_hz: 2.272, zeta: 0.0643}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.19916680137261933, D: 0.0016595916114159235}
    cost: 0.5916532600196716
    open_loop_cost: 1.0
    reduction_pct: 40.83
    iterations: 97
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000212
      open_loop: {f_hz: 2.539, zeta: 0.0778}
      closed_loop: {f_hz: 2.497, zeta: 0.0779}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.19946471173679828, D: -0.0008963515576253484}
    cost: 0.5587573351356427
    open_loop_cost: 1.0
    reduction_pct: 44.12
    iterations: 97
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000034
      open_loop: {f_hz: 9.223, zeta: 0.0575}
      closed_loop: {f_hz: 2.25, zeta: 0.0593}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.03574349935455234, D: 0.0007340485716456284}
    cost: 0.2826475467441469
    open_loop_cost: 1.0
    reduction_pct: 71.74
    iterations: 102
    converged: true
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000146
      open_loop: {f_hz: 2.093, zeta: 0.0293}
      closed_loop: {f_hz: 5.913, zeta: 0.1034}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 102
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.246 against 0.267; every good candidate was flagged by the
      stability check: zero gains written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000005
      open_loop: {f_hz: 4.457, zeta: 0.306}
      closed_loop: {f_hz: 4.457, zeta: 0.306}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.19995038617067612, D: 0.000664568105208272}
    cost: 0.4539022608887293
    open_loop_cost: 1.0
    reduction_pct: 54.61
    iterations: 97
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000155
      open_loop: {f_hz: 2.103, zeta: 0.0323}
      closed_loop: {f_hz: 2.069, zeta: 0.0308}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 94
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000071
      open_loop: {f_hz: 4.421, zeta: 0.286}
      closed_loop: {f_hz: 4.421, zeta: 0.286}
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.014581907173742123, D: -0.0008456554059592703}
    cost: 0.6401708531117328
    open_loop_cost: 1.0
    reduction_pct: 35.98
    iterations: 106
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.640 against 0.901'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.025664
      open_loop: {f_hz: 4.616, zeta: 0.047}
      closed_loop: {f_hz: 17.921, zeta: -0.1125}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.7459
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0207297267359377, D: 0.0006766952386956572}
    cost: 0.6217516299760445
    open_loop_cost: 1.0
    reduction_pct: 37.82
    iterations: 86
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.622 against 0.912'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.114061
      open_loop: {f_hz: 4.02, zeta: 0.0432}
      closed_loop: {f_hz: 4.02, zeta: 0.0432}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.4824
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.01307134819691093, D: -0.0010273080405829558}
    cost: 0.6881418978601288
    open_loop_cost: 1.0
    reduction_pct: 31.19
    iterations: 61
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.688 against 0.707'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.041641
      open_loop: {f_hz: 3.202, zeta: 0.0312}
      closed_loop: {f_hz: 18.412, zeta: -0.1763}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.6157
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 150
    converged: false
    note: 'zero gains written by hand: with the moving tables in force (bench/stop_damping.py) the tuned gains limit-cycled
      at the metering edge after the stop (207 non-zero commands and 0.31 deg of creep in the 10 s at rest)'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.823, zeta: 0.0293}
      closed_loop: {f_hz: 2.823, zeta: 0.0293}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 1.0
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_1000kg
    direction: rest_after_raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.028376881016787987, D: -0.0038100187687371994}
    cost: 0.41617263246428665
    open_loop_cost: 1.0
    reduction_pct: 58.38
    iterations: 150
    converged: false
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.150585
      open_loop: {f_hz: 2.612, zeta: 0.0249}
      closed_loop: {f_hz: 24.188, zeta: -0.4615}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.1652
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_1000kg
    direction: rest_after_raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.014182644431395292, D: -0.00020002730749188485}
    cost: 0.7004491711859577
    open_loop_cost: 1.0
    reduction_pct: 29.96
    iterations: 85
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.700 against 0.724'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.309, zeta: 0.0235}
      closed_loop: {f_hz: 12.679, zeta: 0.0015}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.8163
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.024185157731486467, D: 0.00032368760711225}
    cost: 0.6968942173101789
    open_loop_cost: 1.0
    reduction_pct: 30.31
    iterations: 41
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.697 against 0.814'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.098358
      open_loop: {f_hz: 4.616, zeta: 0.047}
      closed_loop: {f_hz: 4.616, zeta: 0.047}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.6717
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0076252109715164666, D: -0.0010601969126462192}
    cost: 0.8224207921579109
    open_loop_cost: 1.0
    reduction_pct: 17.76
    iterations: 77
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.822 against 0.835'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.048451
      open_loop: {f_hz: 4.02, zeta: 0.0432}
      closed_loop: {f_hz: 18.42, zeta: -0.2044}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.7105
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.005892083092194233, D: 3.822770177720869e-05}
    cost: 0.8244771100660041
    open_loop_cost: 1.0
    reduction_pct: 17.55
    iterations: 75
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.824 against 0.854'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 3.202, zeta: 0.0312}
      closed_loop: {f_hz: 3.202, zeta: 0.0312}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.8121
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.04389471344435436, D: -0.002406987266329685}
    cost: 0.7846343525867242
    open_loop_cost: 1.0
    reduction_pct: 21.54
    iterations: 87
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.098473
      open_loop: {f_hz: 2.823, zeta: 0.0293}
      closed_loop: {f_hz: 21.785, zeta: -0.3431}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.7286
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_1000kg
    direction: rest_after_lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 57
    converged: true
    note: 'zero gains written by hand: with the moving tables in force (bench/stop_damping.py) the tuned gains limit-cycled
      at the metering edge after the stop (441 non-zero commands and 0.72 deg of creep in the 10 s at rest)'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.612, zeta: 0.0249}
      closed_loop: {f_hz: 2.612, zeta: 0.0249}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 1.0
      linear_flagged: false
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_1000kg
    direction: rest_after_lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.010554222068043661, D: -4.209111297933538e-05}
    cost: 0.6883176036568909
    open_loop_cost: 1.0
    reduction_pct: 31.17
    iterations: 108
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.688 against 1.000'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.043054
      open_loop: {f_hz: 2.309, zeta: 0.0235}
      closed_loop: {f_hz: 2.309, zeta: 0.0235}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.4762
      linear_flagged: true
    flagged: false
    tuned: true
