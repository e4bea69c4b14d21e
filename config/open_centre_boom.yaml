# The second plant's boom (hydrodamp_second_plant.open_centre_boom) as its data sheets describe it:
# the description a commissioning engineer writes for a machine the suite has no model of. The
# numbers are the plant's own where a data sheet gives them; what the suite's schema cannot say is
# lumped the way a data sheet would lump it:
# - one supply edge and one tank edge for both ports: the raise port's meter-in (P->A, 24 mm^2 from
#   0.27) and the bore's meter-out (A->T, 34 mm^2 from 0.31), the edges that move the load; the rod
#   side's edges, the notches and the progressive opening are not in the data sheet (a shape of
#   0.3 u + 0.7 u^2);
# - the open centre closing linearly by 0.55 (the plant's closes with (1 - x / 0.55)^2);
# - the hoses as one volume behind one orifice per port (the plant: three volumes, laminar and
#   turbulent resistance), no pilot play, no flow forces, no stick-slip (a viscous friction), a rigid
#   boom with the arm and bucket lumped in (the plant: the tip on the boom's bending, 5.5 Hz).
name: open_centre_boom_datasheet
gravity_m_s2: 9.81
stand_pivot_m: [0.0, 1.3]

fluid:
  density_kg_m3: 870
  bulk_modulus_p0_pa: 0.8e9
  bulk_modulus_slope: 4.0
  viscosity_pa_s: 0.035
  discharge_coefficient: 0.65
  vapour_pressure_bar: -0.9
  laminar_transition_bar: 0.8

supply:
  flow_lpm: 60
  relief_pressure_bar: 210
  relief_gain_lpm_per_bar: 4
  volume_l: 0.4
  tank_pressure_bar: 1.5

load:
  mass_kg: 0
  max_mass_kg: 500

integration:
  step_s: 1.25e-4

sections:
  - name: boom
    link: {length_m: 3.4, mass_kg: 1000, com_m: [2.35, 0.0], inertia_kg_m2: 1270}
    joint: {angle_name: theta, angle_offset_deg: 0, initial_deg: 35}
    cylinder:
      base_m: [0.35, -0.80]
      rod_end_m: [1.25, -0.25]
      bore_mm: 105
      rod_mm: 60
      stroke_m: 0.75
      retracted_length_m: 1.10
      dead_volume_bore_l: 0.08
      dead_volume_rod_l: 0.08
      viscous_friction_n_s_m: 4.0e4
      leakage_lpm_per_bar: 1.0e-6
      end_stop_stiffness_n_m: 2.0e8
      end_stop_damping_n_s_m: 2.0e6
    valve:
      pilot_frequency_rad_s: 300
      pilot_damping: 0.8
      spool_frequency_hz: 18
      spool_damping: 0.75
      supply_to_workport: {max_area_mm2: 24, start: 0.27, end: 0.92, shape: [0.3, 0.7, 0.0, 0.0]}
      workport_to_tank: {max_area_mm2: 34, start: 0.31, end: 0.90, shape: [0.3, 0.7, 0.0, 0.0]}
      open_centre: {max_area_mm2: 70, start: 0.0, end: 0.55, shape: [1.0, 0.0, 0.0, 0.0]}
      workport_leakage_lpm_per_bar: 0.0002
      anti_cavitation_area_mm2: 15
      anti_cavitation_cracking_bar: 0.3
      port_relief_pressure_bar: 260
      port_relief_gain_lpm_per_bar: 5
    line_raise: {volume_l: 0.3, area_mm2: 50}
    line_lower: {volume_l: 0.3, area_mm2: 50}

sensors:
  pressure:
    range_min_bar: 0
    range_max_bar: 500
    noise_bar: 0.3
    offset_bar: 0.0
    resolution_bar: 0.12
    time_constant_s: 0.002
  accelerometers:
    - name: tip
      link: boom
      position_m: [3.4, 0.0]
      range_m_s2: 20
      noise_m_s2: 0.05
      resolution_m_s2: 0.01
  angles:
    noise_deg: 0.05
    resolution_deg: 0.01
