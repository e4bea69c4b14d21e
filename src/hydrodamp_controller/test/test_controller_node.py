"""The controller node in its own process: supervisor paths, live parameters, refused schedules (the
closed loop with plant and estimator: test/test_crane_graph.py)."""
import math
import subprocess
import sys
import time

import pytest

from conftest import CONFIG, REPO, Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from sensor_msgs.msg import FluidPressure, JointState, Joy
from std_msgs.msg import Float64, Float64MultiArray

from hydrodamp_common.ros_runtime import stamp_of

SECTIONS = ("main_boom", "outer_boom")
TOPICS = [f"/hydrodamp/{s}/pressure/{side}" for side in ("raise", "lower") for s in SECTIONS]



def ctl_status(diag, section="outer_boom"):
    return [s for d in diag for s in d.status if s.name == f"hydrodamp_controller: {section}"]


def values(status):
    return {kv.key: kv.value for kv in status.values}


def set_params(node, client, **params):
    req = SetParameters.Request()
    for k, v in params.items():
        pv = (ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=v) if isinstance(v, str)
              else ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(v)))
        req.parameters.append(Parameter(name=k, value=pv))
    fut = client.call_async(req)
    assert spin_until(node, fut.done, 10.0)
    return [r.successful for r in fut.result().results]


def test_supervisor_paths_and_live_parameters(processes, ros_node):
    proc = processes.node("hydrodamp_controller.controller_node", "controller",
                          {"recovery_hold_s": 0.2, "recovery_ramp_s": 0.2, "input_timeout_s": 0.1})
    pubs = [ros_node.create_publisher(FluidPressure, t, 10) for t in TOPICS]
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    load = ros_node.create_publisher(Float64, "/hydrodamp/estimator/load_mass", 10)   # the shipped schedule is over M_L
    est = ros_node.create_publisher(JointState, "/hydrodamp/estimator/joint_states", 10)   # ... and the boom angle
    cmd, diag = Inbox(), Inbox()
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", cmd, 200)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 200)
    client = ros_node.create_client(SetParameters, "/hydrodamp_controller/set_parameters")
    k = [0]

    def send(seconds, lever=1.0, p_raise=None, angles=True):   # full lever: the shipped schedule damps there
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            k[0] += 1
            t = k[0] * 0.002
            stamp = ros_node.get_clock().now().to_msg()     # the sensors stamp on the machine clock
            ring = 100e5 + 30e5 * math.sin(2 * math.pi * 3.0 * t)    # ringing on the raise side
            # TOPICS order: raise main, raise outer, lower...; the lower sides carry a transducer's
            # noise, or the plausibility check would rightly call them frozen: +-0.3 bar, beyond the
            # description's 0.12 bar step from any anchor (+-0.1 bar stayed within it of a mid value)
            noise = 0.3e5 * math.sin(2 * math.pi * 37.0 * t)
            vals = [ring if p_raise is None else p_raise, ring, 20e5 + noise, 20e5 - noise]
            for pub, v in zip(pubs, vals):
                m = FluidPressure(fluid_pressure=float(v))
                m.header.stamp = stamp
                pub.publish(m)
            j = Joy(axes=[0.0, lever])
            j.header.stamp = ros_node.get_clock().now().to_msg()
            joy.publish(j)
            if k[0] % 5 == 0:
                load.publish(Float64(data=500.0))
            if angles:      # strokes, then the joint angles theta, psi
                est.publish(JointState(name=["main_boom_cylinder", "outer_boom_cylinder", "theta", "psi"],
                                       position=[0.3, 0.4, 0.8, math.radians(115)]))
            rclpy.spin_once(ros_node, timeout_sec=0.002)

    def settled(mode, section="outer_boom", seconds=5.0):
        """The newest status once it shows ``mode``, or at the deadline: diagnostics come at 1 Hz, and
        on a loaded machine one may catch the supervisor still ramping in after a stalled input."""
        end = time.monotonic() + seconds
        while values(ctl_status(diag, section)[-1])["mode"] != mode and time.monotonic() < end:
            send(0.1)
        return ctl_status(diag, section)[-1]

    deadline = time.monotonic() + 30
    while not cmd and time.monotonic() < deadline:
        send(0.2)
    assert cmd, processes.log(proc)
    assert client.wait_for_service(timeout_sec=10.0)
    send(2.0)
    st = settled("damping")
    assert values(st)["mode"] == "damping", (st.message, processes.log(proc))
    corr = [m.data[1] - 1.0 for m in cmd[-200:]]
    assert max(abs(c) for c in corr) > 0.02        # damping (the correction is an opening: at the saturated top it closes)
    assert all(-1.0 <= v <= 1.0 for m in cmd for v in m.data)

    # a node on the machine's network cannot retune it: live gains only in commissioning mode, the
    # authority and slew rate only up to their ceilings (the start values), every change reported
    assert set_params(ros_node, client, **{"gains.outer_boom.raise.P": 0.2}) == [False]
    assert set_params(ros_node, client, authority=1.0) == [False]
    assert set_params(ros_node, client, slew_rate=1000.0) == [False]
    send(0.3)
    assert "refused: slew_rate 1000 above its ceiling 20" in values(ctl_status(diag)[-1])["last_live_change"]
    assert set_params(ros_node, client, authority=0.2) == [True]
    send(0.5)
    st = ctl_status(diag)[-1]
    assert values(st)["authority"] == "0.2" and "accepted: authority = 0.2" in values(st)["last_live_change"]
    assert set_params(ros_node, client, mode="bogus") == [False]

    assert set_params(ros_node, client, mode="open_loop") == [True]
    n = len(cmd)
    send(0.5)
    assert len(cmd) - n > 100 and all(m.data[1] == pytest.approx(1.0, abs=1e-6) for m in cmd[-100:])   # Joy axes are float32
    assert values(ctl_status(diag)[-1])["mode"] == "open_loop"
    assert set_params(ros_node, client, mode="damping") == [True]
    send(1.0)
    assert values(settled("damping"))["mode"] == "damping"

    n = len(cmd)
    send(0.3, p_raise=float("nan"))                                     # NaN on main boom raise
    bad = ctl_status(diag, "main_boom")[-1]
    assert values(bad)["mode"] == "fallback" and "NaN" in bad.message
    assert len(cmd) - n > 50 and all(m.data[0] == 0.0 for m in cmd[-50:])   # pass-through of the lever (0)

    send(0.8)                                                           # recovers after the hold
    assert values(settled("damping", "main_boom"))["mode"] == "damping"

    send(0.4, angles=False)                                             # the estimator's angle goes stale
    st = ctl_status(diag)[-1]
    assert values(st)["mode"] == "fallback" and "joint angle" in st.message and "stale" in st.message
    send(0.8)
    assert values(settled("damping"))["mode"] == "damping"

    n = len(cmd)                                                        # the pressures stop: stale
    end = time.monotonic() + 0.6
    while time.monotonic() < end:
        j = Joy(axes=[0.0, 0.4])
        joy.publish(j)
        rclpy.spin_once(ros_node, timeout_sec=0.01)
    late = cmd[n:]
    assert len(late) > 20                                               # the watchdog keeps publishing
    assert late[-1].data[1] == pytest.approx(0.4, abs=1e-6)             # the operator's lever, passed through
    st = ctl_status(diag)[-1]
    assert values(st)["mode"] == "fallback" and "stale" in st.message and st.level == DiagnosticStatus.ERROR
    assert processes.stop(proc) == 0, processes.log(proc)


def test_a_malformed_schedule_is_refused_at_start(tmp_path):
    import yaml
    d = yaml.safe_load((CONFIG / "gain_schedule_crane.yaml").read_text())
    d["sections"]["outer_boom"]["raise"]["P"] = d["sections"]["outer_boom"]["raise"]["P"][:1]   # one row short
    bad = tmp_path / "bad_schedule.yaml"
    bad.write_text(yaml.safe_dump(d))
    r = subprocess.run([sys.executable, "-m", "hydrodamp_controller.controller_node", "--ros-args",
                        "-p", f"schedule:={bad}"], capture_output=True, text=True, timeout=60, cwd=REPO)
    assert r.returncode == 2
    assert "sections.outer_boom.raise.P" in r.stderr and "shape" in r.stderr


def test_a_schedule_with_a_flagged_point_is_refused_at_start(tmp_path):
    import yaml
    d = yaml.safe_load((CONFIG / "gain_schedule_crane.yaml").read_text())
    d["tuning"]["points"][3]["flagged"] = True          # the tuner's stability check failed there
    bad = tmp_path / "flagged.yaml"
    bad.write_text(yaml.safe_dump(d))
    r = subprocess.run([sys.executable, "-m", "hydrodamp_controller.controller_node", "--ros-args",
                        "-p", f"schedule:={bad}"], capture_output=True, text=True, timeout=60, cwd=REPO)
    assert r.returncode == 2
    assert "tuning.points[3]" in r.stderr and "allow_flagged_gains" in r.stderr


def test_commissioning_takes_live_gains_inside_the_bounds_only_while_the_enable_is_held(processes, ros_node):
    """Commissioning mode: the live tuner's gains and lever act only while the dead-man (the enable)
    is held; a gain outside the schedule's recorded bounds is refused; released, the gains are
    withdrawn and the operator's lever passes through."""
    from std_msgs.msg import Bool
    proc = processes.node("hydrodamp_controller.controller_node", "controller_c",
                          {"commissioning": True, "recovery_hold_s": 0.1, "recovery_ramp_s": 0.1, "input_timeout_s": 0.2})
    pubs = [ros_node.create_publisher(FluidPressure, t, 10) for t in TOPICS]
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    tuner = ros_node.create_publisher(Joy, "/hydrodamp/tuner/joy", 10)
    enable = ros_node.create_publisher(Bool, "/hydrodamp/tuning/enable", 10)
    load = ros_node.create_publisher(Float64, "/hydrodamp/estimator/load_mass", 10)
    est = ros_node.create_publisher(JointState, "/hydrodamp/estimator/joint_states", 10)
    cmd, diag = Inbox(), Inbox()
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", cmd, 200)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 200)
    client = ros_node.create_client(SetParameters, "/hydrodamp_controller/set_parameters")
    k = [0]

    def send(seconds, held, operator=0.5, tuner_lever=0.8):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            k[0] += 1
            t = k[0] * 0.002
            stamp = ros_node.get_clock().now().to_msg()     # the sensors stamp on the machine clock
            ring = 100e5 + 30e5 * math.sin(2 * math.pi * 3.0 * t)
            noise = 0.3e5 * math.sin(977.0 * t)          # live sensors, not frozen ones
            for pub, v in zip(pubs, [ring, ring, 20e5 + noise, 20e5 - noise]):
                m = FluidPressure(fluid_pressure=float(v))
                m.header.stamp = stamp
                pub.publish(m)
            joy.publish(Joy(axes=[0.0, operator]))
            tuner.publish(Joy(axes=[0.0, tuner_lever]))
            enable.publish(Bool(data=held))
            if k[0] % 5 == 0:
                load.publish(Float64(data=500.0))
            est.publish(JointState(name=["main_boom_cylinder", "outer_boom_cylinder", "theta", "psi"],
                                   position=[0.3, 0.4, 0.8, math.radians(115)]))
            rclpy.spin_once(ros_node, timeout_sec=0.002)
    deadline = time.monotonic() + 30
    while not cmd and time.monotonic() < deadline:
        send(0.2, False)
    assert cmd, processes.log(proc)
    assert client.wait_for_service(timeout_sec=10.0)
    send(1.0, False)
    assert all(m.data[1] == pytest.approx(0.5, abs=1e-6) for m in cmd[-100:])     # released: the operator's lever
    assert set_params(ros_node, client, **{"gains.outer_boom.raise.P": 5.0}) == [False]   # outside the bounds
    assert set_params(ros_node, client, **{"gains.outer_boom.raise.P": -0.05}) == [True]
    send(2.0, True)
    st = ctl_status(diag)[-1]
    v = values(st)
    assert v["tuning_enabled"] == "true" and v["lever_source"] == "tuner"
    assert float(v["P"]) == pytest.approx(-0.05)
    assert any(abs(m.data[1] - 0.8) > 1e-3 for m in cmd[-200:])                  # the tuner's lever, damped
    send(1.0, False)
    st = ctl_status(diag)[-1]
    assert values(st)["tuning_enabled"] == "false" and "released" in values(st)["last_live_change"] or \
        "released" in " ".join(values(s).get("last_live_change", "") for s in ctl_status(diag)[-5:])
    assert all(m.data[1] == pytest.approx(0.5, abs=1e-6) for m in cmd[-100:])     # withdrawn: the operator's lever again
    assert processes.stop(proc) == 0, processes.log(proc)


def test_the_envelope_floors_live_settings_keeps_the_clock_and_sets_atomically(processes, ros_node):
    """Floors as well as ceilings (a slew rate of zero froze a correction with the valve open at rest;
    recovery times of zero brought damping back at full strength on the first healthy sample), the
    clock fixed at start-up, an atomic set applied whole or not at all: each refusal names the
    parameter, and nothing refused changes what the node reports."""
    from rcl_interfaces.srv import SetParametersAtomically
    proc = processes.node("hydrodamp_controller.controller_node", "controller_e", {})
    client = ros_node.create_client(SetParameters, "/hydrodamp_controller/set_parameters")
    atomic = ros_node.create_client(SetParametersAtomically, "/hydrodamp_controller/set_parameters_atomically")
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 200)
    assert client.wait_for_service(timeout_sec=30.0) and atomic.wait_for_service(timeout_sec=10.0), processes.log(proc)

    def call(cli, req):
        fut = cli.call_async(req)
        assert spin_until(ros_node, fut.done, 10.0)
        return fut.result()

    def request(kind, **params):
        req = kind.Request()
        for k, v in params.items():
            pv = (ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=v) if isinstance(v, bool)
                  else ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(v)))
            req.parameters.append(Parameter(name=k, value=pv))
        return req

    for name, value in (("slew_rate", 0.0), ("slew_rate", 0.5), ("recovery_hold_s", 0.0), ("recovery_ramp_s", 0.0),
                        ("authority", float("nan")), ("slew_rate", float("inf"))):
        res = call(client, request(SetParameters, **{name: value})).results[0]
        assert not res.successful and name in res.reason, (name, value, res.reason)
    res = call(client, request(SetParameters, use_sim_time=True)).results[0]
    assert not res.successful and "use_sim_time is read at start-up only" in res.reason

    # atomic: authority 0.1 is fine, slew_rate 1000 is above its ceiling: neither is applied
    res = call(atomic, request(SetParametersAtomically, authority=0.1, slew_rate=1000.0)).result
    assert not res.successful and "slew_rate 1000 above its ceiling" in res.reason
    get = ros_node.create_client(GetParameters, "/hydrodamp_controller/get_parameters")
    assert get.wait_for_service(timeout_sec=10.0)
    vals = call(get, GetParameters.Request(names=["authority", "slew_rate", "use_sim_time"])).values
    assert (vals[0].double_value, vals[1].double_value, vals[2].bool_value) == (0.3, 20.0, False)
    spin_until(ros_node, lambda: ctl_status(diag), 5.0)
    assert values(ctl_status(diag)[-1])["authority"] == "0.3"
    assert call(atomic, request(SetParametersAtomically, authority=0.1, slew_rate=10.0)).result.successful
    assert spin_until(ros_node, lambda: values(ctl_status(diag)[-1])["authority"] == "0.1", 5.0)
    assert processes.stop(proc) == 0, processes.log(proc)


@pytest.mark.parametrize("case,expect", [
    ("old", "stamp"),                 # 1970: the sender's clock, or a delivery far behind
    ("future", "in the future"),
    ("back", "jumped back"),
    ("back_raise_only", "jumped back"),   # one topic's stamps go back: its samples never complete
    ("supply_low", "supply pressure"),
    ("driver_nan", "valve driver"),       # the CAN bridge found the valve driver missing or faulty
    ("driver_silent", "feedback silent"),  # the bridge's feedback topic stops
])
def test_a_bad_stamp_or_a_dead_supply_sends_the_sample_to_fallback(processes, ros_node, case, expect):
    """The stamps are checked against the node's clock: a sample older than the staleness window,
    ahead of the clock beyond the skew bound, or before the last one goes to pass-through and says
    why; a supply pressure below what damping needs (the pump off: a correction could only lower)
    too. The lever is at rest; the pass-through is a command of exactly zero."""
    proc = processes.node("hydrodamp_controller.controller_node", f"controller_{case}",
                          {"machine": "excavator", "schedule": "gain_schedule_excavator",
                           "recovery_hold_s": 0.1, "recovery_ramp_s": 0.1, "input_timeout_s": 0.1})
    pubs = [ros_node.create_publisher(FluidPressure, f"/hydrodamp/boom/pressure/{side}", 10) for side in ("raise", "lower")]
    supply = ros_node.create_publisher(FluidPressure, "/hydrodamp/supply/pressure", 10)
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    load = ros_node.create_publisher(Float64, "/hydrodamp/estimator/load_mass", 10)
    est = ros_node.create_publisher(JointState, "/hydrodamp/estimator/joint_states", 10)
    driver = ros_node.create_publisher(Float64MultiArray, "/hydrodamp/valve/feedback", 10)
    cmd, diag = Inbox(), Inbox()
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", cmd, 500)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 200)
    k = [0]

    def send(seconds, bad=False):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            k[0] += 1
            t = k[0] * 0.002
            now = ros_node.get_clock().now().nanoseconds * 1e-9
            stamp = now
            if bad and case == "old":
                stamp = 1.0 + t
            elif bad and case == "future":
                stamp = now + 5.0
            elif bad and case == "back":
                stamp = now - 0.02 if k[0] % 2 else now       # every other sample jumps 20 ms back
            noise = 0.3e5 * math.sin(977.0 * t)
            for j, (pub, v) in enumerate(zip(pubs, (90e5 + 20e5 * math.sin(2 * math.pi * 2.0 * t), 30e5 + noise))):
                m = FluidPressure(fluid_pressure=float(v))
                back = bad and case == "back_raise_only" and j == 0 and k[0] % 2
                m.header.stamp = stamp_of(stamp - 0.02 if back else stamp)
                pub.publish(m)
            s = FluidPressure(fluid_pressure=(1e5 if bad and case == "supply_low" else 25e5) + noise)
            s.header.stamp = stamp_of(now)
            supply.publish(s)
            joy.publish(Joy(axes=[0.0]))
            if case.startswith("driver") and not (bad and case == "driver_silent"):
                driver.publish(Float64MultiArray(data=[math.nan if bad else cmd[-1].data[0] if cmd else 0.0]))
            if k[0] % 5 == 0:
                load.publish(Float64(data=500.0))
                est.publish(JointState(name=["boom_cylinder", "boom"], position=[0.5, math.radians(40)]))
            rclpy.spin_once(ros_node, timeout_sec=0.002)

    def boom():
        return [s for d in diag for s in d.status if s.name == "hydrodamp_controller: boom"]

    deadline = time.monotonic() + 30
    while not cmd and time.monotonic() < deadline:
        send(0.2)
    send(1.5)
    # a stall of this loaded test loop beyond input_timeout_s (0.1 s) is a real stale input: fed on,
    # the controller is back to damping within its recovery before the bad stamps start
    deadline = time.monotonic() + 5.0
    while values(boom()[-1])["mode"] != "damping" and time.monotonic() < deadline:
        send(0.2)
    assert values(boom()[-1])["mode"] == "damping", (boom()[-1].message, processes.log(proc))
    assert any(m.data[0] != 0.0 for m in cmd[-500:])                # the ringing is damped with the lever at rest
    n = len(cmd)
    send(0.8, bad=True)
    bad = [s for s in boom() if values(s)["mode"] == "fallback"]
    assert bad and expect in bad[-1].message, [s.message for s in boom()[-3:]]
    # a silent topic is a fault once it is older than input_timeout_s (0.1 s): its last 150 commands
    # (the last 0.3 s of the 0.8 s), whatever the loaded test loop's own pace
    late = cmd[-150:] if case == "driver_silent" else cmd[n + 50:]
    assert len(late) > 50 and all(m.data[0] == 0.0 for m in late)   # pass-through of the lever at rest: no current
    # healthy again: back to damping (the report of a change comes at once; fed all along, since an
    # input left alone goes stale within 0.1 s and sends it back to fallback)
    m = len(boom())
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and not any(values(s)["mode"] == "damping" for s in boom()[m:]):
        send(0.2)
    assert any(values(s)["mode"] == "damping" for s in boom()[m:]), [s.message for s in boom()[m:]]
    assert processes.stop(proc) == 0, processes.log(proc)
