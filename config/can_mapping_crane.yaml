# Which DBC signal feeds which topic field, and which frames drive which valve section.
# A different machine needs a new DBC and a new mapping, not new code (docs/can_bridge.md).
#   topic/type/field: where the value goes (types: FluidPressure, Joy, Imu, JointState, Bool)
#   field: FluidPressure: fluid_pressure; Joy: axes[i]; Imu: linear_acceleration.x|y|z;
#          JointState: position[i] with `name` (the joint's name); Bool: data (true above 0.5)
#   scale/offset: SI = signal * scale + offset (the DBC gives bar, deg; the topics want Pa, rad)
#   timeout_s: no frame with this signal for longer: the topic stops and /diagnostics names it
dbc: crane.dbc
sensors:
  - {topic: /hydrodamp/main_boom/pressure/raise, type: FluidPressure, field: fluid_pressure,
     message: WorkportPressures_MainBoom, signal: p_raise, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/main_boom/pressure/lower, type: FluidPressure, field: fluid_pressure,
     message: WorkportPressures_MainBoom, signal: p_lower, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/outer_boom/pressure/raise, type: FluidPressure, field: fluid_pressure,
     message: WorkportPressures_OuterBoom, signal: p_raise, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/outer_boom/pressure/lower, type: FluidPressure, field: fluid_pressure,
     message: WorkportPressures_OuterBoom, signal: p_lower, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/supply/pressure, type: FluidPressure, field: fluid_pressure,
     message: SupplyTankPressure, signal: p_supply, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/tank/pressure, type: FluidPressure, field: fluid_pressure,
     message: SupplyTankPressure, signal: p_tank, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/operator/joy, type: Joy, field: "axes[0]",
     message: OperatorLevers, signal: lever_main_boom, timeout_s: 0.2}
  - {topic: /hydrodamp/operator/joy, type: Joy, field: "axes[1]",
     message: OperatorLevers, signal: lever_outer_boom, timeout_s: 0.2}
  # the live tuner's dead-man: a button on the lever console (a controller in commissioning mode only)
  - {topic: /hydrodamp/tuning/enable, type: Bool, field: data,
     message: OperatorLevers, signal: tuning_enable, timeout_s: 0.2}
  - {topic: /hydrodamp/outer_boom_tip/imu, type: Imu, field: linear_acceleration.x,
     message: TipAccelerometer, signal: acc_along, timeout_s: 0.05}
  - {topic: /hydrodamp/outer_boom_tip/imu, type: Imu, field: linear_acceleration.y,
     message: TipAccelerometer, signal: acc_across, timeout_s: 0.05}
  - {topic: /hydrodamp/outer_boom_tip/imu, type: Imu, field: linear_acceleration.z,
     message: TipAccelerometer, signal: acc_normal, timeout_s: 0.05}
  - {topic: /hydrodamp/joint_states, type: JointState, field: "position[0]", name: theta,
     message: BoomAngles, signal: theta, scale: 0.017453292519943295, timeout_s: 0.1}
  - {topic: /hydrodamp/joint_states, type: JointState, field: "position[1]", name: psi,
     message: BoomAngles, signal: psi, scale: 0.017453292519943295, timeout_s: 0.1}
valves:
  # i_n > 0 drives the raise coil, i_n < 0 the lower coil (seed 4.1: i_R or i_L), the other 0 mA.
  # feedback: the coil currents the driver measured; missing for timeout_s, a fault code, or further
  # than tolerance_ma from the current sent for mismatch_s sends the section to pass-through
  # (every valve has feedback or none does)
  - {section: main_boom, message: ValveCommand_MainBoom, raise_signal: i_raise, lower_signal: i_lower,
     counter: alive, period_s: 0.01,
     feedback: {message: ValveFeedback_MainBoom, raise_signal: i_raise, lower_signal: i_lower, fault_signal: fault,
                timeout_s: 0.05, tolerance_ma: 300, mismatch_s: 0.1}}
  - {section: outer_boom, message: ValveCommand_OuterBoom, raise_signal: i_raise, lower_signal: i_lower,
     counter: alive, period_s: 0.01,
     feedback: {message: ValveFeedback_OuterBoom, raise_signal: i_raise, lower_signal: i_lower, fault_signal: fault,
                timeout_s: 0.05, tolerance_ma: 300, mismatch_s: 0.1}}
