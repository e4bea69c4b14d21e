# Operator command profiles (normalised lever C_n per section, step-and-hold between breakpoints).
# Times in s; each section's list is [[t, C_n], ...], held until the next breakpoint.
# Initial angles are published joint angles (psi for the outer boom, theta for the main boom).

seed_7_1:
  description: >-
    Seed 7.1 / Fig. 50-51 validation cycle on the outer boom, no load, at full lever: lower from
    psi = 90 deg to the end stop psi_min, sudden stop there, raise back to about 90 deg, sudden stop.
    Breakpoints chosen on this model: the end stop is reached at 2.55 s, psi = 89 deg at 7.12 s.
  duration_s: 12.0
  load_kg: 0
  initial_deg: {main_boom: 45, outer_boom: 90}
  commands:
    outer_boom: [[0.0, 0.0], [1.0, -1.0], [2.6, 0.0], [5.0, 1.0], [7.15, 0.0]]
  stops_s: [2.6, 7.15]

seed_7_3_raise_step:
  description: >-
    Seed 7.3 / Fig. 53 (and 7.4 test condition 1): outer-boom raise step C_n 0 -> 100 % from psi_min.
  duration_s: 6.0
  load_kg: 0
  initial_deg: {main_boom: 45, outer_boom: 57}
  commands:
    outer_boom: [[0.0, 0.0], [0.5, 1.0], [2.5, 0.0]]
  stops_s: [2.5]
