"""The suite's topic contract: every topic's name, message type, unit, rate, publisher and subscribers.

The nodes take their topic names from here (``PRESSURE_RAISE.name(section="boom")``) and
docs/topics.md's table is generated from :data:`TOPICS` (``python docs/generate.py``),
so a rename is one edit and the page cannot fall behind. Names are under ``/hydrodamp``; ``{section}``
is a section of the machine description (crane ``main_boom``, ``outer_boom``; excavator and wheel
loader ``boom``), ``{accelerometer}`` one of its accelerometers.
"""
from __future__ import annotations

from dataclasses import dataclass

NAMESPACE = "/hydrodamp"


@dataclass(frozen=True)
class Topic:
    pattern: str            # the name, with {section} / {accelerometer} where it has them
    type: str               # package/Message
    unit: str
    rate: str
    publisher: str
    subscribers: str
    content: str

    def name(self, **fields: str) -> str:
        return self.pattern.format(**fields)


def _t(pattern: str, *rest: str) -> Topic:
    """A topic under the suite's namespace."""
    return Topic(NAMESPACE + pattern, *rest)


PRESSURE_RAISE = _t("/{section}/pressure/raise", "sensor_msgs/FluidPressure", "Pa", "500 Hz", "plant / second plant / CAN bridge",
                    "estimator, controller, recorder",
                    "workport pressure p_WR as the transducer reads it (lag, offset, noise, quantisation, range); one "
                    "sample's messages share one stamp; `variance` = noise^2")
PRESSURE_LOWER = _t("/{section}/pressure/lower", "sensor_msgs/FluidPressure", "Pa", "500 Hz", "plant / second plant / CAN bridge",
                    "estimator, controller, recorder", "workport pressure p_WL, as p_WR")
SUPPLY_PRESSURE = _t("/supply/pressure", "sensor_msgs/FluidPressure", "Pa", "500 Hz", "plant / second plant / CAN bridge",
                     "estimator, controller, recorder",
                     "p_P; the controller checks it (the pump running, its plausibility against the workports)")
TANK_PRESSURE = _t("/tank/pressure", "sensor_msgs/FluidPressure", "Pa", "500 Hz", "plant / CAN bridge",
                   "estimator, recorder", "p_T")
IMU = _t("/{accelerometer}/imu", "sensor_msgs/Imu", "m/s^2, rad/s", "500 Hz", "plant / second plant / CAN bridge",
         "controller (acceleration feedback), tuner live, recorder",
         "crane-type: specific force in the link frame (x along, y across; reads +g at rest), angular rate about z; "
         "wheel loader (`cab`, `bucket`): vertical acceleration without gravity in `.z`, forward in `.x`, pitch rate "
         "about y; no orientation (`orientation_covariance[0] = -1`)")
JOINT_STATES = _t("/joint_states", "sensor_msgs/JointState", "rad", "500 Hz",
                  "plant (descriptions with angle sensors) / CAN bridge", "wheel-loader estimator, tuner live, recorder",
                  "the machine's joint angle sensors (excavator `theta`; crane over CAN `theta`, `psi`; loader `beta_rel`)")
OPERATOR_JOY = _t("/operator/joy", "sensor_msgs/Joy", "1", "100 Hz", "operator node / CAN bridge",
                  "controller, estimator, plant (its own lever), recorder", "`axes[k]` = lever C_n of section k")
TUNER_JOY = _t("/tuner/joy", "sensor_msgs/Joy", "1", "100 Hz", "`tuner live`", "controller (commissioning), recorder",
               "the live tuner's lever, taken by a controller in commissioning mode instead of the operator's only "
               "while the enable is held")
TUNING_ENABLE = _t("/tuning/enable", "std_msgs/Bool", "", ">= 10 Hz while held",
                   "the operator's button (CAN), or `tuner live --hold-enable` on the simulator",
                   "controller (commissioning), tuner live, recorder",
                   "the dead-man of live tuning: True while held; older than `enable_timeout_s` counts as released")
VALVE_COMMAND = _t("/valve/command", "std_msgs/Float64MultiArray", "1",
                   "per pressure sample (watchdog 100 Hz without samples)", "controller",
                   "plant / CAN bridge, estimator, recorder", "i_n per section in [-1, 1]")
VALVE_FEEDBACK = _t("/valve/feedback", "std_msgs/Float64MultiArray", "1", "50 Hz",
                    "CAN bridge (mappings with driver feedback)", "controller, recorder",
                    "per section the coil current the valve driver measured, as i_n; NaN for a driver that is missing, "
                    "reports a fault or does not follow the command: the controller's pass-through for that section")
ESTIMATOR_JOINT_STATES = _t("/estimator/joint_states", "sensor_msgs/JointState", "m, m/s, N, rad", "per pressure sample",
                            "estimator", "controller (rod feedback, angle axes, the watch at rest), plant (angle hold), recorder",
                            "per section `<section>_cylinder` stroke (position), rate (velocity), hydraulic force "
                            "(effort); then the joint angles (position rad, velocity rad/s)")
ESTIMATOR_LOAD = _t("/estimator/load_mass", "std_msgs/Float64", "kg", "per pressure sample", "estimator",
                    "controller (load axes), recorder", "load mass M_L")
ESTIMATOR_IMU = _t("/estimator/{accelerometer}/imu", "sensor_msgs/Imu", "m/s^2, rad/s", "per pressure sample",
                   "estimator", "controller (rod feedback: the estimate's validity), recorder",
                   "the estimated accelerometer reading; `linear_acceleration_covariance[0] = -1` while the inputs "
                   "are unusable")
SIM_JOINT_STATES = _t("/sim/joint_states", "sensor_msgs/JointState", "rad, m, N m, N", "500 Hz", "plant / second plant",
                      "tuner live (default angle), benches, recorder",
                      "simulator truth: joint angles (position, velocity, effort = cylinder torque), then the cylinders "
                      "(`<section>_cylinder`: stroke, rate, force)")
SIM_SUPPLY_POWER = _t("/sim/supply_power", "std_msgs/Float64MultiArray", "s, W, J, Pa", "500 Hz", "plant",
                      "reports, recorder", "truth `[stamp_s, supply power, energy since reset, p_P]`")
CLOCK = Topic("/clock", "rosgraph_msgs/Clock", "", "500 Hz", "plant (`clock:=sim`)", "nodes with `use_sim_time`",
           "simulated time for nodes with `use_sim_time`; with `lockstep` the plant steps a sample only once the "
           "controller answered the last")
DIAGNOSTICS = Topic("/diagnostics", "diagnostic_msgs/DiagnosticArray", "", "1 Hz and on change", "every node",
                 "`hydrodamp inspect`, player, benches, recorder",
                 "health: the plant (command timeouts, NaN or wrong-length commands, clamping, overruns, lockstep "
                 "timeouts, samples published), the estimator (invalid inputs, missed samples, implausible "
                 "pressures), the controller one status per section (`hydrodamp_controller: <section>`: mode, "
                 "reason, table, gains in use, correction, commissioning state, the last live changes), the CAN "
                 "bridge (bus state, stale sensors, bad frames, valve drivers), the recorder (written, dropped)")

TOPICS: tuple[Topic, ...] = (
    PRESSURE_RAISE, PRESSURE_LOWER, SUPPLY_PRESSURE, TANK_PRESSURE, IMU, JOINT_STATES, OPERATOR_JOY, TUNER_JOY,
    TUNING_ENABLE, VALVE_COMMAND, VALVE_FEEDBACK, ESTIMATOR_JOINT_STATES, ESTIMATOR_LOAD, ESTIMATOR_IMU,
    SIM_JOINT_STATES, SIM_SUPPLY_POWER, CLOCK, DIAGNOSTICS)

SIM_RESET = NAMESPACE + "/sim/reset"      # std_srvs/Trigger: the simulator back to its initial state
