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
      - - [-0.004517993654988658, -0.0034096160369154276]
        - [-0.06363890854867253, -0.020872397581751967]
      - - [-0.002512789723183673, -0.0016672472013355432]
        - [-0.026106561692534898, -0.014074480943445057]
      - - [-0.0018155404220523911, -0.000847621827281415]
        - [-0.03477968834560362, -0.012686899361907849]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [-6.555195115004936e-05, 6.524404729013825e-06]
        - [-0.0016075477209309894, 0.0015567499190290639]
      - - [-0.00012684154325077286, 0.00017605996057255162]
        - [-0.0035136366393257014, 0.0010356828567871295]
      - - [1.6027658964727363e-05, 0.00018829986727967896]
        - [-0.003337611532250942, -0.00023200974215573363]
    lower:
      P:
      - - [-0.00822410246949911, -0.008159195645162718]
        - [-0.07073608081240577, -0.08727669015669653]
      - - [-0.009647931149651082, 0.0]
        - [-0.07936692242347963, -0.10564699533480366]
      - - [-0.011818739701089789, 0.0]
        - [-0.10747823236163237, -0.1469003393606599]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [-0.00028756125325018214, -0.00031442599092141904]
        - [-0.003561027336864713, -0.0014474376585265185]
      - - [-7.767303118666485e-05, 0.0]
        - [-0.0034989621086141238, 0.0016363133431199987]
      - - [0.00015901569307987705, 0.0]
        - [0.0027615711396718947, 0.0023427767854136204]
tuning:
  plan: tuning_crane.yaml
  section: outer_boom
  cost:
    kind: weighted
    targets: [accelerometer, psi]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.3
  points:
  - episode: raise_100_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.004517993654988658, D: -6.555195115004936e-05}
    cost: 0.24386800648926032
    open_loop_cost: 1.0
    reduction_pct: 75.61
    iterations: 135
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.244 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.711, zeta: 0.1076}
      closed_loop: {f_hz: 2.741, zeta: 0.2196}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0034096160369154276, D: 6.524404729013825e-06}
    cost: 0.35700551403138936
    open_loop_cost: 1.0
    reduction_pct: 64.3
    iterations: 94
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.357 against 0.965'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000116
      open_loop: {f_hz: 3.807, zeta: 0.0402}
      closed_loop: {f_hz: 3.896, zeta: 0.0726}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.06363890854867253, D: -0.0016075477209309894}
    cost: 0.2706548302939834
    open_loop_cost: 1.0
    reduction_pct: 72.93
    iterations: 78
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.712, zeta: 0.1034}
      closed_loop: {f_hz: 2.712, zeta: 0.1034}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.020872397581751967, D: 0.0015567499190290639}
    cost: 0.3382578351428852
    open_loop_cost: 1.0
    reduction_pct: 66.17
    iterations: 140
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.00007
      open_loop: {f_hz: 3.722, zeta: 0.0348}
      closed_loop: {f_hz: 3.722, zeta: 0.0348}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.002512789723183673, D: -0.00012684154325077286}
    cost: 0.7895329994895587
    open_loop_cost: 1.0
    reduction_pct: 21.05
    iterations: 64
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.790 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 8.502, zeta: 0.1249}
      closed_loop: {f_hz: 8.559, zeta: 0.1362}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0016672472013355432, D: 0.00017605996057255162}
    cost: 0.45809276934632587
    open_loop_cost: 1.0
    reduction_pct: 54.19
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.458 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.00031
      open_loop: {f_hz: 1.794, zeta: 0.1242}
      closed_loop: {f_hz: 9.872, zeta: 0.1705}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.026106561692534898, D: -0.0035136366393257014}
    cost: 0.6389720724376987
    open_loop_cost: 1.0
    reduction_pct: 36.1
    iterations: 78
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.000028
      open_loop: {f_hz: 2.79, zeta: 0.0438}
      closed_loop: {f_hz: 2.79, zeta: 0.0438}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.014074480943445057, D: 0.0010356828567871295}
    cost: 0.4014468438004179
    open_loop_cost: 1.0
    reduction_pct: 59.86
    iterations: 139
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.401 against 0.540'
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.000343
      open_loop: {f_hz: 1.779, zeta: 0.1187}
      closed_loop: {f_hz: 1.779, zeta: 0.1187}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.0018155404220523911, D: 1.6027658964727363e-05}
    cost: 0.4509409818368083
    open_loop_cost: 1.0
    reduction_pct: 54.91
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.451 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000047
      open_loop: {f_hz: 1.576, zeta: 0.0996}
      closed_loop: {f_hz: 1.551, zeta: 0.2198}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.000847621827281415, D: 0.00018829986727967896}
    cost: 0.6090916589340758
    open_loop_cost: 1.0
    reduction_pct: 39.09
    iterations: 91
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.609 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000164
      open_loop: {f_hz: 1.299, zeta: 0.072}
      closed_loop: {f_hz: 5.862, zeta: 0.1542}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.03477968834560362, D: -0.003337611532250942}
    cost: 0.6549775619823486
    open_loop_cost: 1.0
    reduction_pct: 34.5
    iterations: 76
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.529741
      open_loop: {f_hz: 1.565, zeta: 0.0947}
      closed_loop: {f_hz: 1.565, zeta: 0.0947}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.012686899361907849, D: -0.00023200974215573363}
    cost: 0.9817800887140798
    open_loop_cost: 1.0
    reduction_pct: 1.82
    iterations: 45
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.982 against 0.990'
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.00018
      open_loop: {f_hz: 1.297, zeta: 0.0702}
      closed_loop: {f_hz: 1.297, zeta: 0.0702}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.00822410246949911, D: -0.00028756125325018214}
    cost: 0.32780104890761447
    open_loop_cost: 1.0
    reduction_pct: 67.22
    iterations: 97
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.328 against 0.649'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000091
      open_loop: {f_hz: 4.42, zeta: 0.0373}
      closed_loop: {f_hz: 10.451, zeta: 0.1311}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.008159195645162718, D: -0.00031442599092141904}
    cost: 0.32448212494340334
    open_loop_cost: 1.0
    reduction_pct: 67.55
    iterations: 126
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.324 against 1.000'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000074
      open_loop: {f_hz: 4.249, zeta: -0.0098}
      closed_loop: {f_hz: 12.084, zeta: 0.0638}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.07073608081240577, D: -0.003561027336864713}
    cost: 0.37322115692482766
    open_loop_cost: 1.0
    reduction_pct: 62.68
    iterations: 121
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000136
      open_loop: {f_hz: 9.005, zeta: 0.1932}
      closed_loop: {f_hz: 9.005, zeta: 0.1932}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.08727669015669653, D: -0.0014474376585265185}
    cost: 0.33785232843029217
    open_loop_cost: 1.0
    reduction_pct: 66.21
    iterations: 88
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 4.381, zeta: 0.0035}
      closed_loop: {f_hz: 4.381, zeta: 0.0035}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.009647931149651082, D: -7.767303118666485e-05}
    cost: 0.34477614445381977
    open_loop_cost: 1.0
    reduction_pct: 65.52
    iterations: 98
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.345 against 0.478'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000181
      open_loop: {f_hz: 2.535, zeta: 0.0715}
      closed_loop: {f_hz: 7.002, zeta: 0.1543}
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
    iterations: 112
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.321 against 0.453; every good candidate was flagged by the
      stability check: zero gains written'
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
    gains: {P: -0.07936692242347963, D: -0.0034989621086141238}
    cost: 0.41402138724358556
    open_loop_cost: 1.0
    reduction_pct: 58.6
    iterations: 76
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000219
      open_loop: {f_hz: 2.537, zeta: 0.0799}
      closed_loop: {f_hz: 2.537, zeta: 0.0799}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.10564699533480366, D: 0.0016363133431199987}
    cost: 0.18659654142041698
    open_loop_cost: 1.0
    reduction_pct: 81.34
    iterations: 62
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000034
      open_loop: {f_hz: 9.174, zeta: 0.054}
      closed_loop: {f_hz: 9.174, zeta: 0.054}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.011818739701089789, D: 0.00015901569307987705}
    cost: 0.29146788197582535
    open_loop_cost: 1.0
    reduction_pct: 70.85
    iterations: 83
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.291 against 0.691'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000146
      open_loop: {f_hz: 2.093, zeta: 0.0293}
      closed_loop: {f_hz: 2.099, zeta: 0.1116}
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
    iterations: 83
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.246 against 0.253; every good candidate was flagged by the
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
    gains: {P: -0.10747823236163237, D: 0.0027615711396718947}
    cost: 0.23776142990555518
    open_loop_cost: 1.0
    reduction_pct: 76.22
    iterations: 90
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000157
      open_loop: {f_hz: 2.107, zeta: 0.0347}
      closed_loop: {f_hz: 2.107, zeta: 0.0347}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.1469003393606599, D: 0.0023427767854136204}
    cost: 0.16358921323192976
    open_loop_cost: 1.0
    reduction_pct: 83.64
    iterations: 70
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000097
      open_loop: {f_hz: 4.417, zeta: 0.2879}
      closed_loop: {f_hz: 4.417, zeta: 0.2879}
    flagged: false
    tuned: true
