"""`hydrodamp valve-test` live over ROS, in real time, on the second plant's node: the overlaps it
measures go into a description and the controller's metering maps; the lever stops it at once; it
refuses to start beside another node that commands the valve."""
import math
import os
import shutil
import subprocess
import sys
import threading
import time
from dataclasses import replace

import numpy as np
import pytest
import yaml

from conftest import Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from sensor_msgs.msg import JointState, Joy
from std_msgs.msg import Float64MultiArray
from test_valve_test import LOAD_EDGE, run_with_truth

from hydrodamp_common.description import load_machine
from hydrodamp_controller.controller import metering_maps
from hydrodamp_second_plant.edge_flows import off_band, onset_bands
from hydrodamp_second_plant.open_centre_boom import BoomParams
from hydrodamp_tuner.valve_test import RampSettings, analyse_ramp

LOAD = 300.0
# short ramps for the test (the default's 0.05 start and 0.02 per second take 20 s per ramp), at
# the fastest rate the test accepts; the trend before the first edge still has its 2 s
FAST = ["--repeats", "1", "--start-current", "0.12", "--ramp-rate", "0.03", "--settle-s", "2"]
SETTINGS = RampSettings(repeats=1, start_current=0.12, ramp_rate=0.03, settle_s=2.0)
# how the valve test's 0.2 s pressure watchdog ends a run (valve_test_node): on a loaded host the
# plant's pressures were once held back that long (seen in CI), and such a run is made once more
STALLED = "no pressure sample for"


def valve_test(processes, tmp_path, *extra):
    return processes.start([sys.executable, "-m", "hydrodamp_tuner.valve_test_cli", "--machine",
                            "open_centre_boom_first_guess", "--hold-enable", "--out", str(tmp_path / "vt"), *FAST, *extra],
                           f"valve_test_{len(processes.procs)}")


def into_first_ramp(processes, ros_node, tmp_path, cmd, level: float, *extra):
    """A valve test started and ramping beyond ``level``. A loaded host once held the plant's
    pressures back longer than the test's 0.2 s watchdog before the first ramp, and the test ended
    there, as it must ("no pressure sample"; seen in CI): such a start is made once more."""
    def ramping() -> bool:
        return any(abs(m.data[0]) > level for m in cmd)
    for attempt in range(2):
        vt = valve_test(processes, tmp_path, *extra, *(("--force",) if attempt else ()))
        spin_until(ros_node, lambda: ramping() or vt.poll() is not None, 60.0)
        if ramping():
            return vt
        if STALLED not in processes.log(vt):
            break
        shutil.rmtree(tmp_path / "vt", ignore_errors=True)      # what the stopped run wrote (0 ramps) is not the test's
    raise AssertionError(processes.log(vt))


def wait_exit(p, timeout):
    try:
        return p.wait(timeout)
    except subprocess.TimeoutExpired:
        return None


def test_the_overlaps_measured_live_go_into_the_description_and_the_metering_maps(processes, ros_node, tmp_path):
    plant = processes.node("hydrodamp_second_plant.boom_node", "plant", {"load_kg": LOAD})
    truth = Inbox()
    ros_node.create_subscription(JointState, "/hydrodamp/sim/joint_states", truth, 5000)
    desc = tmp_path / "boom_valve_tested.yaml"
    for attempt in range(2):      # a run the plant's stalled pressures stopped is made once more (into_first_ramp)
        vt = valve_test(processes, tmp_path, "--write-description", str(desc), *(("--force",) if attempt else ()))
        end = time.monotonic() + 150.0
        while vt.poll() is None and time.monotonic() < end:
            rclpy.spin_once(ros_node, timeout_sec=0.05)
        if vt.poll() == 0 or STALLED not in processes.log(vt):
            break
        shutil.rmtree(tmp_path / "vt", ignore_errors=True)
    assert vt.poll() == 0, processes.log(vt) + processes.log(plant)
    data = yaml.safe_load((tmp_path / "vt" / "valve_test.yaml").read_text())
    assert (tmp_path / "vt" / "valve_test.png").stat().st_size > 10_000
    # the plant's own truth on the same ramps, in-process and noise-free: where the load's edges pass oil
    proc, truths, _ = run_with_truth(BoomParams(), LOAD, SETTINGS)
    for d, name in ((-1, "lower"), (1, "raise")):
        t = next(tr for rec, tr in zip(proc.records, truths) if rec.direction == d)
        got = data["thresholds"][name]
        assert got["motion"]["found"] == 1 and off_band(got["motion"]["mean"], t[LOAD_EDGE[d]]) <= 0.02, (name, got, t)
        assert off_band(got["first_flow"]["mean"], min(t.values())) <= 0.02, (name, got, t)
    # the lowering edge opens as the spool passes it (the bore is above tank pressure): edge + pilot play
    b = BoomParams()
    assert abs(data["thresholds"]["lower"]["motion"]["mean"] - (b.lower_out.start + b.pilot_play)) <= 0.02
    # the description written: the first guess with the measured overlaps, which the controller inverts
    machine = load_machine(desc)
    valve = machine.sections[0].valve
    assert valve.supply_to_workport.start == pytest.approx(data["thresholds"]["raise"]["motion"]["mean"], abs=1e-4)
    assert valve.workport_to_tank.start == pytest.approx(data["thresholds"]["lower"]["motion"]["mean"], abs=1e-4)
    first_guess = load_machine(desc.parent / yaml.safe_load(desc.read_text())["extends"])
    assert first_guess.sections[0].valve.workport_to_tank.start == 0.24       # what it replaced
    m = metering_maps(machine)[0]
    assert m.overlap(1.0) == pytest.approx(valve.supply_to_workport.start)
    assert m.overlap(-1.0) == pytest.approx(valve.workport_to_tank.start)
    # within its travel limit of where the boom started (the stops' overshoot aside)
    angles = [math.degrees(j.position[0]) for j in truth]
    assert max(abs(a - angles[0]) for a in angles) < SETTINGS.travel_limit_deg + 1.0
    assert plant.poll() is None


def test_the_lever_stops_it_and_another_commander_refuses_it(processes, ros_node, tmp_path):
    processes.node("hydrodamp_second_plant.boom_node", "plant", {"load_kg": LOAD})
    cmd = Inbox()
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", cmd, 5000)
    # a controller started during the test (or one found late: discovery on a loaded host can take
    # longer than the check before the first ramp) ends it at once, as refused, the valve closed
    vt = into_first_ramp(processes, ros_node, tmp_path, cmd, 0.15)
    other = ros_node.create_publisher(Float64MultiArray, "/hydrodamp/valve/command", 10)
    end = time.monotonic() + 20.0
    while vt.poll() is None and time.monotonic() < end:
        rclpy.spin_once(ros_node, timeout_sec=0.05)
    assert vt.poll() == 3 and "other node(s) publish the valve command" in processes.log(vt), processes.log(vt)
    assert not (tmp_path / "vt" / "valve_test.yaml").exists()
    spin_until(ros_node, lambda: False, 0.3)
    assert [m.data[0] for m in cmd[-3:]] == [0.0] * 3
    ros_node.destroy_publisher(other)
    cmd.clear()
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    # well into the first ramp, the operator touches the lever
    vt = into_first_ramp(processes, ros_node, tmp_path, cmd, 0.2, "--force")
    t_lever = time.monotonic()
    while vt.poll() is None and time.monotonic() - t_lever < 10.0:
        joy.publish(Joy(axes=[0.3]))
        rclpy.spin_once(ros_node, timeout_sec=0.01)
    assert vt.poll() == 4 and "the lever moved" in processes.log(vt), processes.log(vt)
    spin_until(ros_node, lambda: False, 0.3)
    assert [m.data[0] for m in cmd[-3:]] == [0.0] * 3          # the valve left closed


GAP_STEPS = 50      # 0.1 s of the ECU's 2 ms steps


class CanEcu(threading.Thread):
    """The second plant as the main boom of a machine on a CAN bus (python-can's virtual bus, shared
    by the threads of this process): its sensors in the crane's DBC frames at 500 Hz, the operator's
    levers at rest and the enable held (the console's dead-man), the valve current from the bridge's
    driver frames. Logs the current applied and the plant's edge flows, step by step."""

    def __init__(self, channel: str, db, current_max_ma: float):
        super().__init__(daemon=True)
        import can

        from hydrodamp_second_plant.open_centre_boom import OpenCentreBoom
        self.can = can
        self.bus = can.Bus(interface="virtual", channel=channel)
        self.db, self.i_max = db, current_max_ma
        self.boom = OpenCentreBoom(replace(BoomParams(), load_kg=LOAD), seed=2)
        self.command_id = db.get_message_by_name("ValveCommand_MainBoom").frame_id
        self.current = 0.0
        self.log = []
        self.running = threading.Event()
        self.running.set()

    def send(self, name, **values):
        m = self.db.get_message_by_name(name)
        full = {s.name: 0 for s in m.signals}
        full.update(values)
        self.bus.send(self.can.Message(arbitration_id=m.frame_id, data=m.encode(full, strict=False), is_extended_id=True))

    def run(self):
        from hydrodamp_second_plant.edge_flows import edge_flows
        next_t, k = time.monotonic(), 0
        while self.running.is_set():
            self.boom.step([self.current], 0.002)
            self.log.append((self.current, edge_flows(self.boom)))
            rd = self.boom.read_sensors()
            self.send("WorkportPressures_MainBoom", p_raise=rd.p_wr[0] / 1e5, p_lower=rd.p_wl[0] / 1e5)
            self.send("WorkportPressures_OuterBoom", p_raise=60.0, p_lower=10.0)
            if k % 5 == 0:
                self.send("SupplyTankPressure", p_supply=rd.p_supply / 1e5, p_tank=1.5)
                self.send("BoomAngles", theta=math.degrees(rd.angles[0]), psi=100.0)
                self.send("OperatorLevers", lever_main_boom=0.0, lever_outer_boom=0.0, tuning_enable=1)
            k += 1
            next_t += 0.002
            while True:
                msg = self.bus.recv(timeout=max(next_t - time.monotonic(), 0.0))
                if msg is None:
                    break
                if msg.arbitration_id == self.command_id:
                    c = self.db.decode_message(msg.arbitration_id, msg.data)
                    self.current = (c["i_raise"] - c["i_lower"]) / self.i_max

    def ramps(self) -> list[tuple[int, dict]]:
        """Per ramp (a run of one sign's current over a second long): its direction and each edge's band.
        A zero current shorter than ``GAP_STEPS`` inside a ramp does not end it: the bridge zeroes the
        driver when the test's command goes stale, and this thread shares the interpreter with both
        (seen once: a lowering ramp logged as two)."""
        out, run, zeros = [], [], 0
        for i, flows in self.log + [(0.0, {})] * (GAP_STEPS + 1):
            zeros = zeros + 1 if i == 0.0 else 0
            if run and (zeros > GAP_STEPS or (i != 0.0 and np.sign(i) != np.sign(run[0][0]))):
                if len(run) > 500:
                    d = int(np.sign(run[0][0]))
                    out.append((d, onset_bands(run, d)))
                run = []
            if i != 0.0:
                run.append((i, flows))
        return out


def valve_test_on_can(channel: str):
    """One valve test through the CAN bridge, the ECU, the bridge and the test in this process:
    (the test's procedure, the ECU)."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from hydrodamp_can_bridge.can_bridge_node import CanBridgeNode
    from hydrodamp_can_bridge.can_mapping import load_mapping
    from hydrodamp_common.config_files import resolve_config
    from hydrodamp_tuner.valve_test_node import ValveTestNode
    rclpy.init()
    ecu = CanEcu(channel, load_mapping(resolve_config("can_mapping_crane")).db, 3000.0)
    bridge = CanBridgeNode(parameter_overrides=[Parameter("interface", value="virtual"),
                                                Parameter("channel", value=channel)])
    vt = ValveTestNode(load_machine(resolve_config("crane")), "main_boom", SETTINGS)
    ex = SingleThreadedExecutor()
    ex.add_node(bridge)
    ex.add_node(vt)
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            ex.spin_once(timeout_sec=0.05)
    spinner = threading.Thread(target=spin, daemon=True)
    bridge.start()
    ecu.start()
    spinner.start()
    try:
        assert vt.finished.wait(150.0), f"valve test unfinished: {vt.proc.state}, {len(vt.proc.records)} ramps"
    finally:
        ecu.running.clear()
        ecu.join(2.0)
        bridge.stop()
        stop.set()
        spinner.join(2.0)
        ex.shutdown()
        bridge.destroy_node()
        vt.destroy_node()
        rclpy.try_shutdown()
        ecu.bus.shutdown()
    return vt.proc, ecu


def test_the_valve_test_through_the_can_bridge(tmp_path):
    """The same test on a machine on CAN: the bridge turns the ECU's frames into the suite's topics
    and the test's current into driver frames; the enable is the console's button. The ECU's thread
    shares the interpreter with the bridge and the test: on a loaded host it was once held back
    longer than the test's 0.2 s pressure watchdog, which ended the test as it must (seen in CI);
    such a run is made once more."""
    for attempt in range(2):
        proc, ecu = valve_test_on_can(f"hydrodamp_valve_test_{os.getpid()}_{attempt}")
        if not (proc.aborted or "").startswith(STALLED):
            break
    assert proc.aborted is None and len(proc.records) == 2
    truths = ecu.ramps()
    assert [d for d, _ in truths] == [r.direction for r in proc.records]
    for rec, (d, band) in zip(proc.records, truths):
        r = analyse_ramp(rec, 0.12e5, math.radians(0.01))
        assert r.motion is not None and off_band(r.motion.current, band[LOAD_EDGE[d]]) <= 0.02, (r, band)
        assert r.first_flow is not None and off_band(r.first_flow.current, min(band.values())) <= 0.02, (r, band)
