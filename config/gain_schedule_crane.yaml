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
      - - [-0.002121722019760066, -0.0023610336925996346]
        - [-0.06047497118683947, -0.032199418780432594]
      - - [0.0, -0.0005450818795094464]
        - [0.0, -0.014951571160069422]
      - - [-0.0012085760001408266, -0.0009121528326658529]
        - [-0.01405570813254358, -0.01469131687431631]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [-2.875639214552932e-05, -4.118221510647144e-05]
        - [0.000721927696963732, -0.0008185098940668743]
      - - [0.0, 1.911181971997276e-06]
        - [0.0, 0.0015617451004081788]
      - - [1.4347471042304964e-05, 2.1192698045367223e-05]
        - [0.0018371312858839167, 0.0005284453709723752]
    lower:
      P:
      - - [-0.0030755518241630153, -0.0036153814172787285]
        - [-0.04044829437006338, -0.0707716502640986]
      - - [-0.001059816740691315, -9.473708558252907e-05]
        - [-0.0361972380589158, -0.03265868966153878]
      - - [0.0, -0.0010592086244556576]
        - [-0.030516139233848612, -0.01865463293473709]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [-9.753022274676451e-05, -7.565489020274391e-05]
        - [0.00033279452691394154, -0.0028451611553596706]
      - - [5.423096163562608e-05, -7.470459704946507e-06]
        - [-0.0013981400902161386, 3.4250231450684816e-05]
      - - [0.0, 3.1184196733162632e-06]
        - [0.000337240534271621, 0.0008391692597361565]
    rest_after_raise:
      P:
      - [-0.1224815039089946, 0.025]
      - [0.0, 0.0125]
      - [0.002122599846729648, 0.0]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.002094446587151943, -0.002]
      - [0.0, -0.004]
      - [-0.0034315521979088478, -0.004]
    rest_after_lower:
      P:
      - [0.05, -0.1925248696529266]
      - [0.002404825406411893, -0.061843939785210224]
      - [0.015971368259592996, 0.0125]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.004, -0.002575998702415234]
      - [-0.0036434147467241367, -0.0014103442175125585]
      - [-0.00010204422921134729, -0.004]
rest_watch: {travel_deg: 3.0, creep_deg: 0.2, settle_s: 2.0, withdraw_s: 0.2, one_way: true, hold_deg: 5.0}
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
    gains: {P: -0.002121722019760066, D: -2.875639214552932e-05}
    cost: 0.8204909563660374
    open_loop_cost: 1.0
    reduction_pct: 17.95
    iterations: 78
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.820 against 0.851'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.711, zeta: 0.1076}
      closed_loop: {f_hz: 2.715, zeta: 0.1243}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0023610336925996346, D: -4.118221510647144e-05}
    cost: 0.8876295361728512
    open_loop_cost: 1.0
    reduction_pct: 11.24
    iterations: 63
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.888 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000116
      open_loop: {f_hz: 3.807, zeta: 0.0402}
      closed_loop: {f_hz: 3.814, zeta: 0.0498}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.06047497118683947, D: 0.000721927696963732}
    cost: 0.7014175075420904
    open_loop_cost: 1.0
    reduction_pct: 29.86
    iterations: 79
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.711, zeta: 0.1023}
      closed_loop: {f_hz: 2.685, zeta: 0.1065}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.032199418780432594, D: -0.0008185098940668743}
    cost: 0.869030256720397
    open_loop_cost: 1.0
    reduction_pct: 13.1
    iterations: 93
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000089
      open_loop: {f_hz: 3.787, zeta: 0.0367}
      closed_loop: {f_hz: 3.771, zeta: 0.0366}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 118
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.897 against 1.000; zero gains: the stop after it (stop_after_raise_100_500kg)
      was no better than the open loop after tuning (J/J_ol 1.032): zero gains here and at the raise table''s point
      of the same load and angle'
    tuned: true
  - episode: raise_130_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0005450818795094464, D: 1.911181971997276e-06}
    cost: 0.9154316909256102
    open_loop_cost: 1.0
    reduction_pct: 8.46
    iterations: 98
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.915 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000311
      open_loop: {f_hz: 1.794, zeta: 0.1242}
      closed_loop: {f_hz: 1.794, zeta: 0.1335}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 88
    converged: true
    note: 'zero gains: the stop after it (stop_after_raise_100_500kg) was no better than the open loop after tuning
      (J/J_ol 1.032): zero gains here and at the raise table''s point of the same load and angle'
    tuned: true
  - episode: raise_130_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.014951571160069422, D: 0.0015617451004081788}
    cost: 0.8567224938285469
    open_loop_cost: 1.0
    reduction_pct: 14.33
    iterations: 75
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000329
      open_loop: {f_hz: 1.782, zeta: 0.1155}
      closed_loop: {f_hz: 1.767, zeta: 0.1234}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.0012085760001408266, D: 1.4347471042304964e-05}
    cost: 0.9060018613200858
    open_loop_cost: 1.0
    reduction_pct: 9.4
    iterations: 97
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.906 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000047
      open_loop: {f_hz: 1.576, zeta: 0.0996}
      closed_loop: {f_hz: 1.573, zeta: 0.1239}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0009121528326658529, D: 2.1192698045367223e-05}
    cost: 0.9530909779263683
    open_loop_cost: 1.0
    reduction_pct: 4.69
    iterations: 129
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.953 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000164
      open_loop: {f_hz: 1.299, zeta: 0.072}
      closed_loop: {f_hz: 1.296, zeta: 0.0905}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.01405570813254358, D: 0.0018371312858839167}
    cost: 0.7876603977732288
    open_loop_cost: 1.0
    reduction_pct: 21.23
    iterations: 111
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.788 against 0.952'
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000055
      open_loop: {f_hz: 1.569, zeta: 0.0951}
      closed_loop: {f_hz: 1.558, zeta: 0.1007}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.01469131687431631, D: 0.0005284453709723752}
    cost: 0.9845551327701021
    open_loop_cost: 1.0
    reduction_pct: 1.54
    iterations: 73
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.985 against 0.988'
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000179
      open_loop: {f_hz: 1.298, zeta: 0.0697}
      closed_loop: {f_hz: 1.294, zeta: 0.0695}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.0030755518241630153, D: -9.753022274676451e-05}
    cost: 0.9093640488948262
    open_loop_cost: 1.0
    reduction_pct: 9.06
    iterations: 81
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.909 against 0.930'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000091
      open_loop: {f_hz: 4.42, zeta: 0.0373}
      closed_loop: {f_hz: 4.424, zeta: 0.0587}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0036153814172787285, D: -7.565489020274391e-05}
    cost: 0.8621909749734707
    open_loop_cost: 1.0
    reduction_pct: 13.78
    iterations: 78
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.862 against 0.872'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000074
      open_loop: {f_hz: 4.249, zeta: -0.0098}
      closed_loop: {f_hz: 4.287, zeta: 0.0064}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.04044829437006338, D: 0.00033279452691394154}
    cost: 0.8485015379776562
    open_loop_cost: 1.0
    reduction_pct: 15.15
    iterations: 99
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.849 against 0.857'
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000105
      open_loop: {f_hz: 3.94, zeta: 0.0483}
      closed_loop: {f_hz: 3.896, zeta: 0.0578}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.0707716502640986, D: -0.0028451611553596706}
    cost: 0.7694608940526678
    open_loop_cost: 1.0
    reduction_pct: 23.05
    iterations: 42
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000013
      open_loop: {f_hz: 4.411, zeta: -0.0015}
      closed_loop: {f_hz: 4.334, zeta: 0.0008}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.001059816740691315, D: 5.423096163562608e-05}
    cost: 0.9622608830607587
    open_loop_cost: 1.0
    reduction_pct: 3.77
    iterations: 76
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.962 against 1.000'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000182
      open_loop: {f_hz: 2.535, zeta: 0.0715}
      closed_loop: {f_hz: 2.542, zeta: 0.0748}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -9.473708558252907e-05, D: -7.470459704946507e-06}
    cost: 0.9931790692544653
    open_loop_cost: 1.0
    reduction_pct: 0.68
    iterations: 42
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.993 against 1.000'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000059
      open_loop: {f_hz: 2.272, zeta: 0.0643}
      closed_loop: {f_hz: 2.272, zeta: 0.0645}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.0361972380589158, D: -0.0013981400902161386}
    cost: 0.9312298082465365
    open_loop_cost: 1.0
    reduction_pct: 6.88
    iterations: 67
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000212
      open_loop: {f_hz: 2.539, zeta: 0.0778}
      closed_loop: {f_hz: 2.529, zeta: 0.0753}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.03265868966153878, D: 3.4250231450684816e-05}
    cost: 0.9004834658866612
    open_loop_cost: 1.0
    reduction_pct: 9.95
    iterations: 81
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.894 against 0.900; the best gains were flagged by the stability
      check: iteration 75''s, the best that passes, written'
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000034
      open_loop: {f_hz: 9.223, zeta: 0.0575}
      closed_loop: {f_hz: 9.331, zeta: 0.0588}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 121
    converged: true
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000147
      open_loop: {f_hz: 2.093, zeta: 0.0293}
      closed_loop: {f_hz: 2.093, zeta: 0.0293}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0010592086244556576, D: 3.1184196733162632e-06}
    cost: 0.9682593399780544
    open_loop_cost: 1.0
    reduction_pct: 3.17
    iterations: 74
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.968 against 1.000'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000005
      open_loop: {f_hz: 4.457, zeta: 0.306}
      closed_loop: {f_hz: 4.452, zeta: 0.3054}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.030516139233848612, D: 0.000337240534271621}
    cost: 0.9357588508708077
    open_loop_cost: 1.0
    reduction_pct: 6.42
    iterations: 87
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000155
      open_loop: {f_hz: 2.103, zeta: 0.0323}
      closed_loop: {f_hz: 2.096, zeta: 0.0324}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.01865463293473709, D: 0.0008391692597361565}
    cost: 0.9697939644229243
    open_loop_cost: 1.0
    reduction_pct: 3.02
    iterations: 86
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000071
      open_loop: {f_hz: 4.421, zeta: 0.286}
      closed_loop: {f_hz: 4.39, zeta: 0.2845}
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.1224815039089946, D: -0.002094446587151943}
    cost: 1.4609382691151018
    open_loop_cost: 1.5
    reduction_pct: 2.6
    iterations: 83
    converged: true
    note: 'the kept schedule''s gains scored better than the search''s: J/J_ol 0.974 against 0.991; kept'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.157138
      open_loop: {f_hz: 4.616, zeta: 0.047}
      closed_loop: {f_hz: 22.818, zeta: -0.509}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.9476
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.025, D: -0.002}
    cost: 0.8930974830288418
    open_loop_cost: 1.5
    reduction_pct: 40.46
    iterations: 87
    converged: true
    note: 'the stop grid''s best (of 76) scored better than the search''s: J/J_ol 0.595 against 0.597'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.089838
      open_loop: {f_hz: 4.02, zeta: 0.0432}
      closed_loop: {f_hz: 20.961, zeta: -0.3266}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.5547
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.5
    open_loop_cost: 1.5
    reduction_pct: 0.0
    iterations: 94
    converged: false
    note: 'the stop grid''s best (of 76) scored better than the search''s: J/J_ol 0.942 against 1.032; the best
      gains were flagged by the stability check: iteration 39''s, the best that passes, written; no better than
      the open loop after tuning (J/J_ol 1.032): zero gains here and at the raise table''s point of the same load
      and angle'
    tuned: true
  - episode: stop_after_raise_130_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0125, D: -0.004}
    cost: 0.7104519605379969
    open_loop_cost: 1.5
    reduction_pct: 52.64
    iterations: 150
    converged: false
    note: 'the kept schedule''s gains scored better than the search''s: J/J_ol 0.434 against 0.474; kept; the best
      gains were flagged by the stability check: iteration 42''s, the best that passes, written'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.160261
      open_loop: {f_hz: 2.823, zeta: 0.0293}
      closed_loop: {f_hz: 24.575, zeta: -0.4813}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.3525
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_1000kg
    direction: rest_after_raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.002122599846729648, D: -0.0034315521979088478}
    cost: 0.8513073098423708
    open_loop_cost: 1.5
    reduction_pct: 43.25
    iterations: 104
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.568 against 0.598'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.148796
      open_loop: {f_hz: 2.612, zeta: 0.0249}
      closed_loop: {f_hz: 23.788, zeta: -0.464}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.388
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_1000kg
    direction: rest_after_raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0, D: -0.004}
    cost: 1.2811600770785072
    open_loop_cost: 1.5
    reduction_pct: 14.59
    iterations: 42
    converged: true
    note: 'the stop grid''s best (of 76) scored better than the search''s: J/J_ol 0.709 against 0.947; the best
      gains were flagged by the stability check: iteration 36''s, the best that passes, written'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.163893
      open_loop: {f_hz: 2.309, zeta: 0.0235}
      closed_loop: {f_hz: 24.669, zeta: -0.4896}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.8941
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.05, D: -0.004}
    cost: 1.2808293392222159
    open_loop_cost: 1.5
    reduction_pct: 14.61
    iterations: 77
    converged: true
    note: 'the stop grid''s best (of 76) scored better than the search''s: J/J_ol 0.854 against 0.932'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.149013
      open_loop: {f_hz: 4.616, zeta: 0.047}
      closed_loop: {f_hz: 24.337, zeta: -0.4542}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.8498
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.1925248696529266, D: -0.002575998702415234}
    cost: 1.222919439491639
    open_loop_cost: 1.5
    reduction_pct: 18.47
    iterations: 79
    converged: true
    note: 'the best gains were flagged by the stability check: iteration 0''s, the best that passes, written'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.18733
      open_loop: {f_hz: 4.02, zeta: 0.0432}
      closed_loop: {f_hz: 24.574, zeta: -0.556}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.7999
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.002404825406411893, D: -0.0036434147467241367}
    cost: 0.7815811058628919
    open_loop_cost: 1.5
    reduction_pct: 47.89
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.521 against 0.794'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.15431
      open_loop: {f_hz: 3.202, zeta: 0.0312}
      closed_loop: {f_hz: 24.12, zeta: -0.4735}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.2145
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.061843939785210224, D: -0.0014103442175125585}
    cost: 0.9409430961265118
    open_loop_cost: 1.5
    reduction_pct: 37.27
    iterations: 114
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.627 against 0.637'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.112933
      open_loop: {f_hz: 2.823, zeta: 0.0293}
      closed_loop: {f_hz: 20.227, zeta: -0.4209}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.6135
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_1000kg
    direction: rest_after_lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.015971368259592996, D: -0.00010204422921134729}
    cost: 0.9704945672157995
    open_loop_cost: 1.5
    reduction_pct: 35.3
    iterations: 132
    converged: true
    note: 'the kept schedule''s gains scored better than the search''s: J/J_ol 0.647 against 0.718; kept'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.054961
      open_loop: {f_hz: 2.612, zeta: 0.0249}
      closed_loop: {f_hz: 2.612, zeta: 0.0249}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.2093
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_1000kg
    direction: rest_after_lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0125, D: -0.004}
    cost: 1.0325236031542668
    open_loop_cost: 1.5
    reduction_pct: 31.17
    iterations: 40
    converged: true
    note: 'the stop grid''s best (of 76) scored better than the search''s: J/J_ol 0.688 against 0.906'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.160261
      open_loop: {f_hz: 2.309, zeta: 0.0235}
      closed_loop: {f_hz: 24.575, zeta: -0.4813}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.5743
      linear_flagged: true
    flagged: false
    tuned: true
