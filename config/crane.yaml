# Simulated knuckle-boom truck crane of the Atlas 125.1 class (about 12 m.t), seed case study 1.
#
# Where the numbers come from (the seed gives no geometry or masses, INDEX.md "Gaps"):
# - hydraulics: seed Table 6 (c_d 0.7, rho 870, pilot 30 bar / 300 rad/s / 0.8, relief 270 bar,
#   counterbalance p_s 300 bar, A_in 1, A_out 0.5, pilot ratio 4), 45 l/min constant-flow supply (5.1),
#   spool 15 Hz / 0.85 and dead band 42 % / saturation 87 % (7.5.1), 0-500 bar sensors with 5 ms (Table 5);
# - beta(p) = beta0 + K_beta p (6.39) with beta0 = 1.45 GPa, K_beta = 10: 1.6 GPa (Table 6) at 150 bar,
#   +10 % between 0 and 150 bar as observed in 7.5.4;
# - geometry and masses: chosen for a mid-size knuckle crane with the telescopic boom retracted and
#   lumped into the outer boom: main boom 3.4 m / 600 kg, outer boom 4.5 m / 1100 kg (telescopic boom and its five stages retracted and lumped in), 1000 kg rated
#   load at the outer-boom tip (about 9.5 t.m at full outreach, inside the 12 t.m class); cylinder
#   bores 140/80 and 125/70 mm give 40-160 bar holding pressures, typical for such cranes; the
#   counterbalance blocks sit on the cylinders (0.4-0.7 l dead volume per chamber with their pipes);
# - metering areas: sized so that 45 l/min passes a fully open edge at about 5 bar;
# - outer-boom knuckle angle psi (seed Fig. 1): 180 deg = outer boom in line with the main boom;
#   psi_min (cylinder retracted) = 57 deg, psi_max = 159 deg; main-boom elevation theta from horizontal.
# All keys carry their unit; the loader converts to SI and rejects anything out of range.

name: atlas_125_class_crane
gravity_m_s2: 9.81
stand_pivot_m: [0.0, 2.2]

fluid:
  density_kg_m3: 870
  bulk_modulus_p0_pa: 1.45e9
  bulk_modulus_slope: 10.0
  viscosity_pa_s: 0.04
  discharge_coefficient: 0.7
  vapour_pressure_bar: -0.9
  laminar_transition_bar: 0.5

supply:
  flow_lpm: 45
  relief_pressure_bar: 270
  relief_gain_lpm_per_bar: 5
  volume_l: 2.0
  tank_pressure_bar: 0

load:
  mass_kg: 0
  max_mass_kg: 1000

integration:
  step_s: 1.25e-4

sections:
  - name: main_boom
    link: {length_m: 3.4, mass_kg: 600, com_m: [1.6, 0.1], inertia_kg_m2: 580}
    joint: {angle_name: theta, angle_offset_deg: 0, initial_deg: 45}
    cylinder:
      base_m: [0.45, -1.60]
      rod_end_m: [0.75, -0.25]
      bore_mm: 140
      rod_mm: 80
      stroke_m: 0.9
      retracted_length_m: 1.25
      dead_volume_bore_l: 0.4
      dead_volume_rod_l: 0.4
      viscous_friction_n_s_m: 4.0e5
      leakage_lpm_per_bar: 2.0e-6
      end_stop_stiffness_n_m: 1.0e9
      end_stop_damping_n_s_m: 5.0e6
    valve: &valve
      pilot_frequency_rad_s: 300
      pilot_damping: 0.8
      spool_frequency_hz: 15
      spool_damping: 0.85
      supply_to_workport: {max_area_mm2: 28, start: 0.42, end: 0.87, shape: [0.4, 0.6, 0.0, 0.0]}
      workport_to_tank: {max_area_mm2: 30, start: 0.42, end: 0.87, shape: [0.4, 0.6, 0.0, 0.0]}
      open_centre: {max_area_mm2: 30, start: 0.30, end: 0.80, shape: [0.3, 0.7, 0.0, 0.0]}
      workport_leakage_lpm_per_bar: 0.0002
      anti_cavitation_area_mm2: 20
      anti_cavitation_cracking_bar: 0.5
      port_relief_pressure_bar: 280
      port_relief_gain_lpm_per_bar: 5
    line_raise: {volume_l: 0.4, area_mm2: 40}
    line_lower: {volume_l: 0.3, area_mm2: 40}
    counterbalance: &counterbalance
      spring_setting_bar: 300
      pilot_ratio: 4
      inlet_area_ratio: 1
      outlet_area_ratio: 0.5
      full_open_overpressure_bar: 40
      max_area_mm2: 25
      time_constant_s: 0.01
      check_area_mm2: 40
      check_cracking_bar: 2

  - name: outer_boom
    link: {length_m: 4.5, mass_kg: 1100, com_m: [2.4, 0.0], inertia_kg_m2: 1860}
    joint: {angle_name: psi, angle_offset_deg: 180, initial_deg: 90}
    cylinder:
      base_m: [-1.60, 0.35]
      rod_end_m: [0.22, -0.22]
      bore_mm: 125
      rod_mm: 70
      stroke_m: 0.48
      retracted_length_m: 1.36
      dead_volume_bore_l: 0.7
      dead_volume_rod_l: 0.7
      viscous_friction_n_s_m: 3.0e5
      leakage_lpm_per_bar: 2.0e-6
      end_stop_stiffness_n_m: 1.0e9
      end_stop_damping_n_s_m: 5.0e6
    valve: *valve
    line_raise: {volume_l: 0.5, area_mm2: 40}
    line_lower: {volume_l: 0.4, area_mm2: 40}
    counterbalance: *counterbalance

sensors:
  pressure:
    range_min_bar: 0
    range_max_bar: 500
    noise_bar: 0.3
    offset_bar: 0.0
    resolution_bar: 0.12
    time_constant_s: 0.002
  accelerometers:
    - name: outer_boom_tip
      link: outer_boom
      position_m: [4.3, 0.0]
      range_m_s2: 20
      noise_m_s2: 0.05
      resolution_m_s2: 0.01
