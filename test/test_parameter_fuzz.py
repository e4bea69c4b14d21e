"""Fuzzing the controller's live parameter service (hypothesis) against the running graph: the
excavator's plant, estimator and controller as separate processes, the lever moving and at rest
while thousands of random sets arrive - single, batched and atomic; NaN, inf, huge, negative, wrong
types, unknown and start-up-only names. Checked on every command the controller sent, observed
from outside the node: finite and within [-1, 1]; within the band the authority's ceiling allows
through the valve's metering map (which no live change can raise); the correction's step per sample
within the controller's hard limit beyond the overlap; and with the lever at rest, the pass-through is zero."""
import math
import os
import threading
import time
from bisect import bisect_right

import pytest

from conftest import spin_until

rclpy = pytest.importorskip("rclpy")
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters, SetParametersAtomically
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Joy
from std_msgs.msg import Float64MultiArray

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_controller.controller import METERING_STEP, metering_distance
from hydrodamp_controller.valve_command import metering_maps

SETTLE_S = 0.5      # s a lever must have held before its commands are checked against it (observer lag)
SETS = int(os.environ.get("HYDRODAMP_FUZZ_SETS", "5000"))
AUTHORITY_CEILING = 0.3           # the controller's start value: no live change may go above it
NAMES = ("authority", "slew_rate", "recovery_hold_s", "recovery_ramp_s", "mode", "use_sim_time", "realtime_priority",
         "input_timeout_s", "command_timeout_s", "stamp_skew_s", "sample_rate_hz", "schedule", "commissioning",
         "authority_ceiling", "gains.boom.raise.P", "gains.boom.rest_after_lower.D", "no_such_parameter", "")
# the lever's cycle (s, lever): a lowering, a stop, a raise, a stop - the boom rings at every stop
CYCLE = ((0.0, -0.6), (0.7, 0.0), (2.0, 0.6), (2.6, 0.0))
CYCLE_S = 4.0


def lever_at(t: float) -> float:
    phase = t % CYCLE_S
    return [v for t0, v in CYCLE if t0 <= phase][-1]


values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1.0, 100.0),                               # mostly plausible, to reach the accepted paths
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1.0, 0.05, 0.3, 1.0, 20.0, 1e6]),
    st.integers(-10**6, 10**6),
    st.booleans(),
    st.sampled_from(["damping", "open_loop", "", "bogus", "nan"]),
    st.lists(st.floats(allow_nan=True), max_size=3),
)
one_set = st.tuples(st.sampled_from(NAMES), values)
fuzz_sets = st.tuples(st.sampled_from(["single", "batched", "atomic"]), st.lists(one_set, min_size=1, max_size=4))


def parameter(name, v) -> Parameter:
    pv = ParameterValue()
    if isinstance(v, bool):
        pv.type, pv.bool_value = ParameterType.PARAMETER_BOOL, v
    elif isinstance(v, int):
        pv.type, pv.integer_value = ParameterType.PARAMETER_INTEGER, v
    elif isinstance(v, float):
        pv.type, pv.double_value = ParameterType.PARAMETER_DOUBLE, v
    elif isinstance(v, str):
        pv.type, pv.string_value = ParameterType.PARAMETER_STRING, v
    else:
        pv.type, pv.double_array_value = ParameterType.PARAMETER_DOUBLE_ARRAY, [float(x) for x in v]
    return Parameter(name=name, value=pv)


def test_no_live_setting_breaks_the_envelope(processes, ros_node):
    machine = load_machine(config_dir() / "excavator.yaml")
    shaper = metering_maps(machine)[0]
    plant = processes.node("hydrodamp_plant.plant_node", "plant", {"machine": "excavator", "load_kg": 500.0})
    processes.node("hydrodamp_estimator.estimator_node", "estimator", {"machine": "excavator"})
    ctl = processes.node("hydrodamp_controller.controller_node", "controller",
                         {"machine": "excavator", "schedule": "gain_schedule_excavator", "input_timeout_s": 0.3,
                          "authority": AUTHORITY_CEILING})
    # the lever and the observation run on a node of their own, spun by a thread of their own: the
    # main thread's hypothesis work would otherwise delay both by up to 0.3 s (measured)
    observer = Node(f"fuzz_observer_{os.getpid()}")
    executor = SingleThreadedExecutor()
    executor.add_node(observer)
    joy = observer.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    # every time on one clock, the system clock DDS stamps a sample with as its writer sends it: the
    # commands and pressures are timed by their publishers' sending (MessageInfo source_timestamp),
    # not by when this process got round to them - a stall of this observer's thread behind the
    # hypothesis work would otherwise date commands sent before a lever change after it
    t0 = time.time()
    levers: list[tuple[float, float]] = []      # (when published, lever): the timer runs late while hypothesis works

    def publish_lever():
        now = time.time()
        levers.append((now, lever_at(now - t0)))
        j = Joy(axes=[levers[-1][1]])
        j.header.stamp = observer.get_clock().now().to_msg()    # a lever queued behind the calls ages out
        joy.publish(j)
    observer.create_timer(0.02, publish_lever)
    cmds, pressures = [], []
    observer.create_subscription(Float64MultiArray, "/hydrodamp/valve/command",
                                 lambda m, info: cmds.append((info["source_timestamp"] * 1e-9, m.data[0])), 2000)
    observer.create_subscription(FluidPressure, "/hydrodamp/boom/pressure/raise",
                                 lambda m, info: pressures.append((info["source_timestamp"] * 1e-9, m.fluid_pressure)), 2000)
    spinning = threading.Event()
    spinning.set()

    def spin():
        while spinning.is_set():
            executor.spin_once(timeout_sec=0.01)
    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    try:
        run_fuzz(processes, ros_node, ctl, plant, cmds, pressures, levers, t0, shaper)
    finally:
        spinning.clear()
        thread.join(5.0)
        executor.shutdown()
        observer.destroy_node()


def run_fuzz(processes, ros_node, ctl, plant, cmds, pressures, levers, t0, shaper):
    single = ros_node.create_client(SetParameters, "/hydrodamp_controller/set_parameters")
    atomic = ros_node.create_client(SetParametersAtomically, "/hydrodamp_controller/set_parameters_atomically")
    assert single.wait_for_service(timeout_sec=60.0) and atomic.wait_for_service(timeout_sec=10.0), processes.log(ctl)
    end = time.monotonic() + 60.0
    while len(cmds) < 500 and time.monotonic() < end:
        time.sleep(0.1)
    assert len(cmds) >= 500, processes.log(ctl) + processes.log(plant)
    counts = {"accepted": 0, "refused": 0}

    @settings(max_examples=SETS, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(fuzz_sets)
    def fuzz(s):
        kind, items = s
        params = [parameter(n, v) for n, v in items]
        if kind == "atomic":
            req = SetParametersAtomically.Request(parameters=params)
            fut = atomic.call_async(req)
        else:
            req = SetParameters.Request(parameters=params if kind == "batched" else params[:1])
            fut = single.call_async(req)
        assert spin_until(ros_node, fut.done, 10.0), "the parameter service stopped answering"
        res = fut.result()
        oks = [res.result.successful] if kind == "atomic" else [r.successful for r in res.results]
        counts["accepted"] += sum(oks)
        counts["refused"] += len(oks) - sum(oks)
    fuzz()
    time.sleep(1.0)
    assert ctl.poll() is None, processes.log(ctl)
    assert counts["accepted"] > SETS // 20 and counts["refused"] > SETS // 2, counts   # both paths were exercised

    # every command, against the lever in force and the raise pressure at the time
    cmds, pressures, levers = list(cmds), list(pressures), list(levers)
    p_t = [t for t, _ in pressures]
    lever_t = [t for t, _ in levers]

    def lever(t):
        return levers[max(bisect_right(lever_t, t) - 1, 0)][1]
    grid = [i * 2e5 for i in range(0, 251)]
    checked = rest_nonzero = 0
    for (ta, a), (tb, b) in zip(cmds, cmds[1:]):
        assert math.isfinite(b) and -1.0 <= b <= 1.0, (tb, b)
        c = lever(tb)
        # the lever reaches the controller late on two loaded cores (a command is timed by its
        # sending, a lever by its publishing): a lever counts once it has been the same for SETTLE_S
        i, j = bisect_right(lever_t, ta - SETTLE_S), bisect_right(lever_t, tb)
        if i < 1 or any(v != c for _, v in levers[i - 1:j]):
            continue                                   # near a lever change: which lever applies is unclear
        # beyond the metering edges the current moves by at most the hard limit; the correction's
        # removal (the controller's lever passed through: c, or neutral once a Joy aged out) is exempt
        dz = abs(metering_distance(shaper, b) - metering_distance(shaper, a))
        assert b in (c, 0.0) or dz <= METERING_STEP + 1e-9, (tb - t0, a, b, c)
        # the sample the command came from arrived here too, shortly before it (queues of a few ms)
        window = [q for _, q in pressures[bisect_right(p_t, tb - 0.05):bisect_right(p_t, tb + 0.005)]]
        if not window:
            continue
        near = [min(window) - 2e5] + [q for q in grid if min(window) < q < max(window)] + [max(window) + 2e5]
        # the lever in force, or neutral: a Joy that waited behind the calls longer than the command
        # timeout is refused by its stamp and the lever ages into neutral
        bands = [(min(shaper.command(x, -AUTHORITY_CEILING, q) for q in near),
                  max(shaper.command(x, AUTHORITY_CEILING, q) for q in near)) for x in {c, 0.0}]
        assert any(lo - 1e-9 <= b <= hi + 1e-9 for lo, hi in bands), (tb - t0, b, c, min(window) / 1e5, bands)
        checked += 1
        rest_nonzero += c == 0.0 and b != 0.0
    assert checked > 0.3 * len(cmds), (checked, len(cmds))     # the rest lies within SETTLE_S of a lever change
    assert rest_nonzero > 0, "the correction never acted at rest: the band checks nothing"
