# The excavator's boom on a CAN bus (the same layout as the crane's, one section): which DBC signal
# feeds which topic field, which frame drives the boom's valve and which reports its coil currents.
# Keys as in can_mapping_crane.yaml (docs/can_bridge.md).
dbc: excavator.dbc
sensors:
  - {topic: /hydrodamp/boom/pressure/raise, type: FluidPressure, field: fluid_pressure,
     message: WorkportPressures_Boom, signal: p_raise, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/boom/pressure/lower, type: FluidPressure, field: fluid_pressure,
     message: WorkportPressures_Boom, signal: p_lower, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/supply/pressure, type: FluidPressure, field: fluid_pressure,
     message: SupplyTankPressure, signal: p_supply, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/tank/pressure, type: FluidPressure, field: fluid_pressure,
     message: SupplyTankPressure, signal: p_tank, scale: 100000.0, timeout_s: 0.05}
  - {topic: /hydrodamp/operator/joy, type: Joy, field: "axes[0]",
     message: OperatorLevers, signal: lever_boom, timeout_s: 0.2}
valves:
  - {section: boom, message: ValveCommand_Boom, raise_signal: i_raise, lower_signal: i_lower,
     counter: alive, period_s: 0.01,
     feedback: {message: ValveFeedback_Boom, raise_signal: i_raise, lower_signal: i_lower, fault_signal: fault,
                timeout_s: 0.05, tolerance_ma: 300, mismatch_s: 0.1}}
