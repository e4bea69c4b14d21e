"""The bridge node end to end on python-can's virtual bus. The virtual bus is shared between the
threads of one process only, so the simulated ECU is a thread here and the node runs in-process."""
import math
import os
import threading
import time
from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
import can
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import FluidPressure, JointState, Joy
from std_msgs.msg import Float64MultiArray

from hydrodamp_can_bridge.can_bridge_node import CanBridgeNode
from hydrodamp_can_bridge.can_mapping import load_mapping

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(20 + os.getpid() % 70))
CONFIG = Path(__file__).resolve().parents[3] / "config"
DB = load_mapping(CONFIG / "can_mapping_crane.yaml").db
RECEIVE_LAG = 0.005   # the ECU stamps its frames 5 ms before sending: the topics must carry that time


class Ecu(threading.Thread):
    """Sensors and levers at 500 Hz on the virtual bus; collects the valve frames it receives."""

    def __init__(self, channel: str):
        super().__init__(daemon=True)
        self.bus = can.Bus(interface="virtual", channel=channel, preserve_timestamps=True)
        self.running, self.sending = threading.Event(), threading.Event()
        self.running.set()
        self.sending.set()
        self.p_raise = 123.0
        self.valves = []
        self.sent_stamps = []
        # the valve drivers: "follow" reports the current commanded, "silent" nothing, "fault" a
        # fault code, "stuck" 0 mA whatever is commanded (an open coil the driver does not flag)
        self.driver = "follow"
        self.commands = {DB.get_message_by_name(f"ValveCommand_{s}").frame_id: f"ValveFeedback_{s}"
                         for s in ("MainBoom", "OuterBoom")}

    def send(self, name, **values):
        m = DB.get_message_by_name(name)
        full = {s.name: 0 for s in m.signals}
        full.update(values)
        ts = time.time() - RECEIVE_LAG
        data = m.encode(full, strict=False)   # strict=False: the ECU may send what the DBC calls out of range
        self.bus.send(can.Message(arbitration_id=m.frame_id, data=data, is_extended_id=True, timestamp=ts))
        return ts

    def run(self):
        k = 0
        while self.running.is_set():
            if self.sending.is_set():
                self.sent_stamps.append(self.send("WorkportPressures_OuterBoom", p_raise=self.p_raise, p_lower=12.5))
                self.send("WorkportPressures_MainBoom", p_raise=80.0, p_lower=20.0)
                if k % 5 == 0:
                    self.send("OperatorLevers", lever_main_boom=0.0, lever_outer_boom=0.5)
                    self.send("BoomAngles", theta=30.0, psi=100.0)
            k += 1
            end = time.monotonic() + 0.002
            while time.monotonic() < end:
                msg = self.bus.recv(timeout=max(end - time.monotonic(), 0.0))
                if msg is not None:
                    self.valves.append(msg)
                    self.report(msg)

    def report(self, command):
        fb = self.commands.get(command.arbitration_id)
        if fb is None or self.driver == "silent":
            return
        c = DB.get_message_by_frame_id(command.arbitration_id).decode(command.data)
        stuck = self.driver == "stuck"
        self.send(fb, i_raise=0 if stuck else c["i_raise"], i_lower=0 if stuck else c["i_lower"],
                  fault=1 if self.driver == "fault" else 0)


def spin_quietly(ex, stop: threading.Event):
    """Spin until ``stop``: teardown ends this loop before it shuts the executor down (shutting it
    down under a spinning thread destroys the guard condition the thread is waiting on)."""
    while not stop.is_set():
        ex.spin_once(timeout_sec=0.05)


class Inbox(list):
    def __call__(self, m):
        self.append(m)


@pytest.fixture
def graph(request):
    rclpy.init()
    channel = f"hydrodamp_test_{os.getpid()}_{request.node.name}"
    ecu = Ecu(channel)
    bridge = CanBridgeNode(parameter_overrides=[
        Parameter("interface", value="virtual"), Parameter("channel", value=channel),
        Parameter("valve_current_max_ma", value=2000.0), Parameter("valve_command_timeout_s", value=0.1)])
    probe = Node("can_probe")
    ex = SingleThreadedExecutor()
    ex.add_node(bridge)
    ex.add_node(probe)
    stop = threading.Event()
    spin = threading.Thread(target=spin_quietly, args=(ex, stop), daemon=True)
    bridge.start()
    ecu.start()
    spin.start()
    yield ecu, bridge, probe
    ecu.running.clear()
    ecu.join(2.0)
    bridge.stop()
    stop.set()
    spin.join(2.0)          # the executor thread ends before the executor and its nodes are destroyed
    ex.shutdown()
    bridge.destroy_node()
    probe.destroy_node()
    rclpy.try_shutdown()
    ecu.bus.shutdown()


def wait(pred, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.01)
    return pred()


def test_frames_become_topics_and_commands_become_valve_frames(graph):
    ecu, bridge, probe = graph
    p, joy, js, diag = Inbox(), Inbox(), Inbox(), Inbox()
    probe.create_subscription(FluidPressure, "/hydrodamp/outer_boom/pressure/raise", p, 1000)
    probe.create_subscription(Joy, "/hydrodamp/operator/joy", joy, 100)
    probe.create_subscription(JointState, "/hydrodamp/joint_states", js, 100)
    probe.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    cmd = probe.create_publisher(Float64MultiArray, "/hydrodamp/valve/command", 10)
    assert wait(lambda: len(p) > 50 and joy and js, 10.0), bridge.decoder.counts
    assert p[-1].fluid_pressure == pytest.approx(123.0e5)
    assert joy[-1].axes[1] == pytest.approx(0.5, abs=1e-4)
    assert list(js[-1].name) == ["theta", "psi"] and js[-1].position[1] == pytest.approx(math.radians(100.0), abs=1e-4)
    # stamps are the frames' receive times (the ECU's), not when the node got to them
    stamps = [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in p[-20:]]
    time.sleep(0.05)        # the ECU thread records a stamp after its frame is on the bus
    # within 2 us of a sent one: a float of epoch seconds resolves only ~0.2 us, so a rounded
    # comparison would flip at the 6th decimal; the node's own receive time would lag by >= RECEIVE_LAG
    sent = np.array(ecu.sent_stamps)
    assert all(np.min(np.abs(sent - s)) < 2e-6 for s in stamps)

    for _ in range(30):                                  # a command: the lower coil of the outer boom
        cmd.publish(Float64MultiArray(data=[0.0, -0.4]))
        time.sleep(0.01)
    ob = DB.get_message_by_name("ValveCommand_OuterBoom")
    frames = [ob.decode(m.data) for m in ecu.valves if m.arbitration_id == ob.frame_id]
    assert frames and frames[-1]["i_lower"] == 800 and frames[-1]["i_raise"] == 0
    t_stop = len(ecu.valves)
    time.sleep(0.4)                                      # the command goes stale: zero current
    late = [ob.decode(m.data) for m in ecu.valves[t_stop:] if m.arbitration_id == ob.frame_id]
    assert late and late[-1]["i_lower"] == 0 and late[-1]["i_raise"] == 0
    assert len({f["alive"] for f in late}) > 5           # the driver's alive counter runs

    ecu.p_raise = 601.0                                  # out of the DBC range: counted, not published
    time.sleep(0.3)                                      # what was in flight has arrived (a loaded PC lags)
    n = len(p)
    time.sleep(0.3)
    assert bridge.decoder.counts["out_of_range"] > 10
    assert len(p) == n                                   # the topic stops
    assert all(m.fluid_pressure < 500e5 for m in p)      # and the bad value never went out
    assert wait(lambda: any("stale" in d.status[0].message and "WorkportPressures_OuterBoom.p_raise" in d.status[0].message
                            for d in diag if d.status), 3.0)
    ecu.p_raise = 200.0                                  # and recovers by itself
    assert wait(lambda: len(p) > n + 20 and p[-1].fluid_pressure == pytest.approx(200e5), 3.0)


def test_a_missing_faulty_or_stuck_valve_driver_reads_nan_and_is_an_error(graph):
    """/hydrodamp/valve/feedback carries each section's measured current; a driver that stops
    reporting, reports a fault code, or measures 0 mA while 800 mA are sent reads NaN (the
    controller's pass-through) and /diagnostics names it; a driver that follows again recovers."""
    ecu, bridge, probe = graph
    fb, diag = Inbox(), Inbox()
    probe.create_subscription(Float64MultiArray, "/hydrodamp/valve/feedback", fb, 1000)
    probe.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    cmd = probe.create_publisher(Float64MultiArray, "/hydrodamp/valve/command", 10)
    go = threading.Event()
    go.set()

    def command():
        while go.is_set():
            cmd.publish(Float64MultiArray(data=[0.0, -0.4]))     # 800 mA on the outer boom's lower coil
            time.sleep(0.01)
    t = threading.Thread(target=command, daemon=True)
    t.start()
    try:
        assert wait(lambda: fb and fb[-1].data[1] == pytest.approx(-0.4), 10.0), [list(m.data) for m in fb[-3:]]
        assert fb[-1].data[0] == 0.0
        for mode, why in (("silent", "ValveFeedback_OuterBoom missing"), ("fault", "reports fault code 1"),
                          ("stuck", "measures 0 mA for -800 mA sent")):
            ecu.driver = mode
            assert wait(lambda: math.isnan(fb[-1].data[1]), 2.0), (mode, list(fb[-1].data))
            assert wait(lambda: any(why in d.status[0].message for d in diag[-5:] if d.status), 2.0), \
                (mode, [d.status[0].message for d in diag[-3:]])
            assert diag[-1].status[0].level == b"\x02"
            ecu.driver = "follow"
            assert wait(lambda: fb[-1].data[1] == pytest.approx(-0.4), 2.0), (mode, list(fb[-1].data))
    finally:
        go.clear()
        t.join(1.0)


def test_sensor_silence_is_reported_stale_and_the_topic_stops(graph):
    ecu, bridge, probe = graph
    p, diag = Inbox(), Inbox()
    probe.create_subscription(FluidPressure, "/hydrodamp/main_boom/pressure/lower", p, 1000)
    probe.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    assert wait(lambda: len(p) > 20, 10.0)
    ecu.sending.clear()
    time.sleep(0.3)
    n = len(p)
    time.sleep(0.3)
    assert len(p) == n
    assert wait(lambda: any("WorkportPressures_MainBoom.p_lower" in d.status[0].message for d in diag if d.status), 3.0)
    assert diag[-1].status[0].level == b"\x02"           # ERROR


def test_a_bus_that_cannot_be_opened_is_reported_and_retried():
    rclpy.init()
    try:
        bridge = CanBridgeNode(parameter_overrides=[
            Parameter("interface", value="socketcan"), Parameter("channel", value="hydrodamp_no_such_if"),
            Parameter("reopen_period_s", value=0.1)])
        bridge.start()
        assert wait(lambda: bridge.counts["bus_errors"] >= 3, 5.0)    # keeps trying, never raises
        assert bridge.bus_state.startswith("failed") and "cannot open" in bridge.bus_state
        assert bridge.reader.is_alive() and bridge.writer.is_alive()
        bridge.stop()
        bridge.destroy_node()
    finally:
        rclpy.try_shutdown()


LOG = Path(__file__).resolve().parent / "data" / "crane_cycle2_1000kg.blf"   # simulated_log.py, seed 3


def test_a_replayed_log_drives_the_estimator_to_the_simulators_load():
    """The shipped log of the simulated crane (seed 7.5 test cycle 2, 1000 kg), decoded by the bridge's
    codec and fed to H9, gives the load H9 gets on the simulator's own readings (seed 3)."""
    import numpy as np

    from hydrodamp_can_bridge.frame_codec import FrameDecoder
    from hydrodamp_common.description import load_machine
    from hydrodamp_common.operator_profile import load_profiles
    from hydrodamp_estimator.h9 import H9Estimator
    from hydrodamp_plant.simulator import Simulator

    mapping = load_mapping(CONFIG / "can_mapping_crane.yaml")
    machine = load_machine(CONFIG / "crane.yaml")
    cycle = load_profiles(CONFIG / "cycles.yaml")["seed_7_5_cycle_2"]
    idx = {(s.topic, s.field): i for i, s in enumerate(mapping.sensors)}
    pr = [idx[(f"/hydrodamp/{n}/pressure/raise", "fluid_pressure")] for n in machine.section_names]
    pl = [idx[(f"/hydrodamp/{n}/pressure/lower", "fluid_pressure")] for n in machine.section_names]
    lv = [idx[("/hydrodamp/operator/joy", f"axes[{k}]")] for k in range(2)]
    dec = FrameDecoder(mapping)
    h9_log = H9Estimator(machine, 0.002, initial_angles=cycle.initial_angles)
    last_t, frames, est_log = None, 0, None
    with can.LogReader(str(LOG)) as reader:
        msgs = list(reader)
    for m in msgs + [None]:
        t = None if m is None else round(m.timestamp, 4)
        if last_t is not None and t != last_t:        # a sample is complete: step
            v = dec.values
            est_log = h9_log.step([v[i] for i in pr], [v[i] for i in pl], np.array([v[i] for i in lv]))
        if m is not None:
            dec.decode(m.arbitration_id, m.data, m.timestamp)
            frames += 1
        last_t = t
    assert frames == 45000 and sum(dec.counts[k] for k in ("unknown_id", "wrong_dlc", "out_of_range")) == 0

    sim = Simulator(machine.with_load(1000.0), seed=3, noise=True, initial_angles=cycle.initial_angles)
    h9_sim = H9Estimator(machine, 0.002, initial_angles=cycle.initial_angles)
    for i in range(int(round(cycle.duration / 0.002))):
        c = cycle.command(i * 0.002, machine.section_names)
        sim.step(c, 0.002)
        rd = sim.read_sensors()
        est_sim = h9_sim.step(rd.p_wr, rd.p_wl, c)
    assert est_sim.load_mass > 900.0                          # the simulator run found the load
    assert est_log.load_mass == pytest.approx(est_sim.load_mass, rel=0.01)
    assert est_log.stroke == pytest.approx(est_sim.stroke, abs=1e-3)


def test_replay_publishes_the_log_with_its_timing():
    rclpy.init()
    try:
        bridge = CanBridgeNode(parameter_overrides=[Parameter("replay_log", value=str(LOG))])
        probe = Node("replay_probe")
        p = Inbox()
        probe.create_subscription(FluidPressure, "/hydrodamp/outer_boom/pressure/raise", p, 2000)
        ex = SingleThreadedExecutor()
        ex.add_node(bridge)
        ex.add_node(probe)
        stop = threading.Event()
        spin = threading.Thread(target=spin_quietly, args=(ex, stop), daemon=True)
        spin.start()
        time.sleep(1.0)                                       # discovery before the first frames
        bridge.start()
        assert wait(lambda: len(p) > 600, 10.0)
        bridge.stop()
        stamps = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in p])
        assert np.median(np.diff(stamps)) == pytest.approx(0.002, abs=1e-5)   # the log's 500 Hz
        with can.LogReader(str(LOG)) as reader:
            oid = DB.get_message_by_name("WorkportPressures_OuterBoom").frame_id
            first = [DB.decode_message(m.arbitration_id, m.data)["p_raise"] * 1e5
                     for _, m in zip(range(5000), reader) if m.arbitration_id == oid][:50]
        got = [m.fluid_pressure for m in p[:50]]
        assert got == pytest.approx(first[:len(got)], abs=1.0)
        stop.set()
        spin.join(2.0)
        ex.shutdown()
        bridge.destroy_node()
        probe.destroy_node()
    finally:
        rclpy.try_shutdown()


class BrokenBus:
    """Stands in for an interface that went bus-off: every call fails like a real driver's."""

    def recv(self, timeout=None):
        raise can.CanOperationError("bus-off (simulated)")

    def send(self, msg, timeout=None):
        raise can.CanOperationError("bus-off (simulated)")

    def shutdown(self):
        pass


def test_a_bus_failure_mid_run_is_reported_and_the_bridge_reopens(graph):
    ecu, bridge, probe = graph
    diag = Inbox()
    probe.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    assert wait(lambda: bridge.bus_state == "open" and bridge.decoder.counts["decoded"] > 20, 10.0)
    bridge.command, bridge.t_command = [0.6, 0.0], time.monotonic() + 60.0   # a command in force
    ob = DB.get_message_by_name("ValveCommand_MainBoom")
    assert wait(lambda: any(m.arbitration_id == ob.frame_id and ob.decode(m.data)["i_raise"] == 1200
                            for m in ecu.valves[-5:]), 3.0)
    with bridge.bus_lock:
        real, bridge.bus = bridge.bus, BrokenBus()
    real.shutdown()
    assert wait(lambda: bridge.counts["bus_errors"] >= 1 and bridge.counts["reopens"] >= 1, 5.0), bridge.bus_state
    assert bridge.reader.is_alive() and bridge.writer.is_alive()          # nothing escaped the threads
    assert wait(lambda: bridge.bus_state == "open", 5.0)
    n = bridge.decoder.counts["decoded"]
    assert wait(lambda: bridge.decoder.counts["decoded"] > n + 50, 5.0)   # frames flow again after the reopen
    after = len(ecu.valves)
    assert wait(lambda: len(ecu.valves) > after + 10, 3.0)
    # the valves' safe state: zero current until a new command comes, not the one from before
    assert all(ob.decode(m.data)["i_raise"] == 0 for m in ecu.valves[after:] if m.arbitration_id == ob.frame_id)
    assert wait(lambda: any("bus failed" in d.status[0].message and "bus-off" in d.status[0].message and d.status[0].level == b"\x02"
                            for d in diag if d.status), 3.0)


def test_candump_and_asc_logs_replay_too(tmp_path):
    """python-can's LogReader formats: the bridge replays .log (absolute times) and .asc (relative)."""
    from hydrodamp_can_bridge.frame_codec import FrameDecoder
    with can.LogReader(str(LOG)) as reader:
        msgs = [m for _, m in zip(range(600), reader)]
    for suffix in (".log", ".asc"):
        f = tmp_path / f"part{suffix}"
        with can.Logger(str(f)) as log:
            for m in msgs:
                log.on_message_received(m)
        rclpy.init()
        try:
            bridge = CanBridgeNode(parameter_overrides=[Parameter("replay_log", value=str(f)),
                                                        Parameter("replay_rate", value=5.0)])
            bridge.start()
            assert wait(lambda: bridge.replay_done, 10.0), bridge.bus_state
            bridge.stop()
            assert bridge.decoder.counts["decoded"] == 600 and bridge.decoder.counts["unknown_id"] == 0
            ref = FrameDecoder(bridge.mapping)
            for m in msgs:
                ref.decode(m.arbitration_id, m.data, m.timestamp)
            assert bridge.decoder.values == pytest.approx(ref.values)
            bridge.destroy_node()
        finally:
            rclpy.try_shutdown()
