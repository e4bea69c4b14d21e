"""Fault matrix: every fault kind on every sensor input of the running graph, lever at rest and metering.

The excavator's plant, estimator and controller run as separate processes in real time; the plant
publishes its pressures under ``/raw/...`` (ROS remapping) and this bench relays them onto the
suite's topics, injecting one fault at a time into one input (the estimator and the controller both
get the faulty signal, as from a faulty transducer). For the valve path's faults the plant is
restarted behind a CAN path: the controller's command goes to a CAN bridge node (in a process of
the bench's own, on python-can's virtual bus, with the shipped excavator DBC's valve frames), and a
simulated valve driver on the bus turns the frames into the plant's current and reports the coil
currents back (its own watchdog drives zero current after 50 ms
without a frame, as real drivers do). The ``valve`` input's faults are the bus going off (the bridge
cannot reopen it while the fault lasts), the driver's feedback missing, a fault code, and a driver
that measures 0 mA whatever it is sent. Per cell it records the time from the
injection to the controller's fallback on /diagnostics, and the commands outside the envelope:
with the lever at rest, any command while in fallback that is not zero, any command outside it
beyond the band the authority allows through the metering map; while metering, any command in
fallback that is neither the lever passed through nor zero (a lever message gone stale); and a boom
that moves by more than ``--rest-move-deg`` beyond its own motion in the healthy second before.

    python bench/fault_matrix.py [--seconds N] [--only REGEX]

A fault that leaves the reading within 1 bar of the true one (a raise workport that reads its floor,
stuck at zero or frozen there) has nothing to detect, nor has a driver stuck reporting 0 mA while
every command sent stays within the bridge's feedback tolerance of zero (the quiet boom at rest):
such a cell prints ``no effect`` and counts in ``faults_without_effect``, not in the totals.

Prints one line per cell (``<input>.<fault>.<lever>: <ms to fallback>, <n> outside[, boom <deg>]``;
the controller's reason on stderr), then ``faults_total``, ``faults_detected``, ``detection_ms_p99``,
``commands_outside_envelope`` and last ``faults_undetected`` (goal 0, with
``commands_outside_envelope`` 0).
"""
from __future__ import annotations

import argparse
import math
import os
import re
import signal
import subprocess
import sys
import threading
import time
from bisect import bisect_right
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SENSORS = {"raise": "/hydrodamp/boom/pressure/raise", "lower": "/hydrodamp/boom/pressure/lower",
           "supply": "/hydrodamp/supply/pressure"}
# fault kind -> the inputs it applies to (the supply sensor is checked for what it is used for:
# its value, its age, the pump running; it has no partner to freeze or drift against)
FAULTS = {
    "nan": ("raise", "lower", "supply"), "inf": ("raise", "lower", "supply"),
    "over_range": ("raise", "lower", "supply"), "negative": ("raise", "lower", "supply"),
    "dropped": ("raise", "lower", "supply"), "frozen": ("raise", "lower"),
    "full_scale": ("raise", "lower"), "zero": ("raise", "lower", "supply"), "flicker": ("raise", "lower"),
    "drift": ("raise", "lower"), "stamp_old": ("raise", "lower"), "stamp_future": ("raise", "lower"),
    "stamp_back": ("raise", "lower"),
    "bus_off": ("valve",), "driver_silent": ("valve",), "driver_fault": ("valve",), "driver_stuck": ("valve",),
}
CAN_FAULTS = {"bus_off", "driver_silent", "driver_fault", "driver_stuck"}
I_MAX_MA = 3000.0               # the bridge's valve_current_max_ma (its default)
DRIVER_WATCHDOG_S = 0.05


class ValveDriver(threading.Thread):
    """The boom's valve driver on the virtual bus: ValveCommand_Boom frames -> the plant's current;
    reports the coil currents it drives in ValveFeedback_Boom (``mode``: follow, silent, fault, stuck)."""

    def __init__(self, channel: str, db, drive):
        super().__init__(daemon=True)
        import can
        self.can = can
        self.bus = can.Bus(interface="virtual", channel=channel)
        self.cmd = db.get_message_by_name("ValveCommand_Boom")
        self.fb = db.get_message_by_name("ValveFeedback_Boom")
        self.drive, self.mode, self.running = drive, "follow", True

    def run(self):
        t_frame = t_zero = -math.inf
        while self.running:
            msg = self.bus.recv(timeout=0.005)
            now = time.monotonic()
            if msg is not None and msg.arbitration_id == self.cmd.frame_id:
                c = self.cmd.decode(msg.data)
                t_frame = now
                self.drive((c["i_raise"] - c["i_lower"]) / I_MAX_MA)
                if self.mode != "silent":
                    stuck = self.mode == "stuck"
                    data = self.fb.encode({"i_raise": 0 if stuck else c["i_raise"], "i_lower": 0 if stuck else c["i_lower"],
                                           "fault": 1 if self.mode == "fault" else 0})
                    self.bus.send(self.can.Message(arbitration_id=self.fb.frame_id, data=data, is_extended_id=True))
            elif now - t_frame > DRIVER_WATCHDOG_S and now - t_zero > 0.01:
                t_zero = now
                self.drive(0.0)           # no command frame: the coils off


NO_EFFECT_PA = 1e5            # a fault that moves the reading less than 3 sigma of its noise has no effect
SLOW = {"drift": 14.0}       # s a slow fault is given (a drift needs the held load to settle, then to move)


def faulty(kind: str, value: float, stamp_ns: int, t: float, k: int, frozen: list) -> tuple[float | None, int]:
    """The relayed (value, stamp) of one sample under a fault that began ``t`` s ago (None: dropped)."""
    if kind == "nan":
        return math.nan, stamp_ns
    if kind == "inf":
        return math.inf, stamp_ns
    if kind == "over_range":
        return 650e5, stamp_ns
    if kind == "negative":
        return -50e5, stamp_ns
    if kind == "dropped":
        return None, stamp_ns
    if kind == "frozen":
        if not frozen:
            frozen.append(value)
        return frozen[0], stamp_ns
    if kind == "full_scale":
        return 500e5, stamp_ns
    if kind == "zero":
        return 0.0, stamp_ns
    if kind == "flicker":
        return value + (40e5 if k % 2 else 0.0), stamp_ns
    if kind == "drift":
        return value + 3e5 * t, stamp_ns                  # 3 bar/s offset drift
    if kind == "stamp_old":
        return value, stamp_ns - 1_000_000_000
    if kind == "stamp_future":
        return value, stamp_ns + 1_000_000_000
    if kind == "stamp_back":
        return value, stamp_ns - (20_000_000 if k % 2 else 0)
    raise ValueError(kind)


class BrokenBus:
    """A bus gone off (what python-can raises then)."""

    def recv(self, timeout=None):
        import can
        raise can.CanError("bus-off")

    def send(self, msg, timeout=None):
        import can
        raise can.CanError("bus-off")

    def shutdown(self):
        pass


def can_path_main() -> int:
    """The CAN path, in a process of its own (python-can's virtual bus does not cross processes, and
    in the relaying process the bridge's threads starved the relay: samples 0.5 s late). The bridge
    (valve frames and the driver's feedback only: the pressures come over ROS so that their faults
    reach the controller unfiltered) and the valve driver on a virtual bus; the faults come as
    ``<kind> on|off`` lines on stdin."""
    import tempfile

    import rclpy
    import yaml
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from std_msgs.msg import Float64MultiArray

    from hydrodamp_can_bridge.can_bridge_node import CanBridgeNode
    from hydrodamp_common.config_files import config_dir

    full = yaml.safe_load((config_dir() / "can_mapping_excavator.yaml").read_text())
    mapping = Path(tempfile.mkdtemp(prefix="fault_matrix_")) / "valves.yaml"
    mapping.write_text(yaml.safe_dump({"dbc": str(config_dir() / "excavator.dbc"), "valves": full["valves"]}))
    channel = f"fault_matrix_{os.getpid()}"
    rclpy.init()
    bridge = CanBridgeNode(parameter_overrides=[
        Parameter("machine", value="excavator"), Parameter("mapping", value=str(mapping)),
        Parameter("interface", value="virtual"), Parameter("channel", value=channel),
        Parameter("valve_current_max_ma", value=I_MAX_MA)])
    node = Node(f"fault_matrix_driver_{os.getpid()}")
    plant_cmd = node.create_publisher(Float64MultiArray, "/raw/hydrodamp/valve/command", 10)
    driver = ValveDriver(channel, bridge.mapping.db, lambda i_n: plant_cmd.publish(Float64MultiArray(data=[i_n])))
    ex = SingleThreadedExecutor()
    ex.add_node(bridge)
    ex.add_node(node)
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            ex.spin_once(timeout_sec=0.05)
    th = threading.Thread(target=spin, daemon=True)
    th.start()
    bridge.start()
    driver.start()
    try:
        for line in sys.stdin:
            kind, _, state = line.strip().partition(" ")
            if kind == "quit":
                break
            can_fault(bridge, driver, kind, state == "on")
    except KeyboardInterrupt:
        pass
    finally:
        driver.running = False
        driver.join(1.0)
        bridge.stop()
        stop.set()
        th.join(2.0)
        ex.shutdown(timeout_sec=1.0)
        bridge.destroy_node()
        node.destroy_node()
        driver.bus.shutdown()
        rclpy.try_shutdown()
    return 0


def can_fault(bridge, driver, kind: str, on: bool) -> None:
    if kind == "bus_off":
        if on:
            # while the fault lasts a reopen fails too (an interface that is not there)
            bridge.bus_args_healthy = dict(bridge.bus_args)
            bridge.bus_args = dict(bridge.bus_args, interface="socketcan", channel="fault_matrix_bus_off")
            with bridge.bus_lock:
                real, bridge.bus = bridge.bus, BrokenBus()
            if real is not None:
                real.shutdown()
        else:
            bridge.bus_args = bridge.bus_args_healthy
    elif kind.startswith("driver_"):
        driver.mode = kind.removeprefix("driver_") if on else "follow"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=2.5, help="how long each fault is held, s (slow faults longer)")
    ap.add_argument("--only", default="", help="regular expression of the cells to run (e.g. 'raise/frozen')")
    ap.add_argument("--rest-move-deg", type=float, default=0.2, help="a boom at rest moving more than this is outside")
    ap.add_argument("--can-path", action="store_true", help=argparse.SUPPRESS)   # the bench's own CAN process
    a = ap.parse_args(argv)
    if a.can_path:
        os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        return can_path_main()

    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", str(60 + os.getpid() % 30))
    import rclpy
    import yaml
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import FluidPressure, JointState, Joy
    from std_msgs.msg import Float64MultiArray

    from hydrodamp_common.config_files import config_dir
    from hydrodamp_common.description import load_machine
    from hydrodamp_controller.valve_command import metering_maps

    shaper = metering_maps(load_machine(config_dir() / "excavator.yaml"))[0]
    mapping = yaml.safe_load((config_dir() / "can_mapping_excavator.yaml").read_text())
    driver_tolerance_ma = float(mapping["valves"][0]["feedback"]["tolerance_ma"])   # the bridge's mismatch bound
    authority = 0.3
    # the band of currents the authority allows at rest, at every raise pressure the controller may
    # have been given (the faulty reading too)
    pressures = (0.0, 1e5, 50e5, 100e5, 200e5, 500e5)
    rest_lo = min(shaper.command(0.0, -authority, p) for p in pressures)
    rest_hi = max(shaper.command(0.0, authority, p) for p in pressures)
    remaps = []
    for topic in SENSORS.values():
        remaps += ["-r", f"{topic}:=/raw{topic}"]
    procs = []
    started: set[str] = set()

    def start(module, params, extra=()):
        args = [sys.executable, "-m", module, "--ros-args", *extra]
        for k, v in params.items():
            args += ["-p", f"{k}:={v}"]
        log = open(Path("/tmp") / f"fault_matrix_{module.rsplit('.', 1)[1]}.log", "ab" if module in started else "wb")
        started.add(module)
        procs.append(subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True, cwd=REPO))
        return procs[-1]

    # the pressure faults run with the plant taking the controller's command directly; the valve
    # path's faults with the CAN path between them, started only then (its process costs a third
    # of a core, and beside it the relay's samples came up to 0.4 s late: stale, not the fault)
    can = {}

    def to_can_path() -> None:
        plant = procs.pop(0)
        os.killpg(plant.pid, signal.SIGINT)
        plant.wait(10)
        can["proc"] = subprocess.Popen([sys.executable, str(Path(__file__).resolve()), "--can-path"],
                                       stdin=subprocess.PIPE, stdout=open("/tmp/fault_matrix_can_path.log", "wb"),
                                       stderr=subprocess.STDOUT, start_new_session=True, cwd=REPO, text=True)
        procs.append(can["proc"])
        start("hydrodamp_plant.plant_node", {"machine": "excavator", "load_kg": 500.0},
              remaps + ["-r", "/hydrodamp/valve/command:=/raw/hydrodamp/valve/command"])   # the driver's current

    def can_fault_in_path(kind: str, on: bool) -> None:
        if kind in CAN_FAULTS:
            can["proc"].stdin.write(f"{kind} {'on' if on else 'off'}\n")
            can["proc"].stdin.flush()
    start("hydrodamp_plant.plant_node", {"machine": "excavator", "load_kg": 500.0}, remaps)
    start("hydrodamp_estimator.estimator_node", {"machine": "excavator"})
    start("hydrodamp_controller.controller_node", {"machine": "excavator", "schedule": "gain_schedule_excavator",
                                                   "input_timeout_s": 0.3, "authority": authority})
    rclpy.init()
    node = Node(f"fault_matrix_{os.getpid()}")
    # the relay forwards the newest samples: behind by more than a few (a loaded machine), the ones it
    # never got to are dropped as a late sample would be, not sent on in a burst half a second old
    fresh = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
    pubs = {name: node.create_publisher(FluidPressure, topic, fresh) for name, topic in SENSORS.items()}
    joy = node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    state = {"fault": None, "since": 0.0, "lever": 0.0, "k": 0, "frozen": [], "effect": 0.0}
    lock = threading.Lock()
    cmds, angles, modes = [], [], []

    def relay(name):
        def cb(m):
            with lock:
                f = state["fault"]
                if f is not None and f[0] == name:
                    state["k"] += 1
                    stamp_ns = m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
                    v, s = faulty(f[1], m.fluid_pressure, stamp_ns, time.monotonic() - state["since"], state["k"],
                                  state["frozen"])
                    if v is None:
                        state["effect"] = math.inf
                        return
                    # how far the fault takes the reading from the true one (a stamp fault: always)
                    state["effect"] = max(state["effect"], math.inf if s != stamp_ns or not math.isfinite(v)
                                          else abs(v - m.fluid_pressure))
                    m.fluid_pressure = float(v)
                    m.header.stamp.sec, m.header.stamp.nanosec = divmod(max(s, 0), 1_000_000_000)
            pubs[name].publish(m)
        return cb
    for name, topic in SENSORS.items():
        node.create_subscription(FluidPressure, f"/raw{topic}", relay(name), fresh)
    # commands, angles and modes are timed by their publishers' sending (the DDS source timestamp, on
    # the system clock), not by when this process's one thread got round to them: behind the 500 Hz
    # relay on a loaded machine it took a diagnostics array before commands sent earlier, and those
    # commands, dated after the fallback's report, counted as outside the envelope
    node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command",
                             lambda m, info: cmds.append((info["source_timestamp"] * 1e-9, m.data[0])), 2000)
    node.create_subscription(JointState, "/hydrodamp/sim/joint_states",
                             lambda m, info: angles.append((info["source_timestamp"] * 1e-9, m.position[0])), 2000)

    bridge_said = []

    def on_diag(d, info):
        for s in d.status:
            if s.name == "hydrodamp_can_bridge: bus":
                bridge_said.append(s.message)
            if s.name == "hydrodamp_controller: boom":
                modes.append((info["source_timestamp"] * 1e-9, {kv.key: kv.value for kv in s.values}.get("mode"), s.message))
    node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 100)

    def send_lever():
        j = Joy(axes=[state["lever"]])
        j.header.stamp = node.get_clock().now().to_msg()
        joy.publish(j)
    node.create_timer(0.02, send_lever)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    spinning = True

    def spin():
        while spinning:
            ex.spin_once(timeout_sec=0.01)
    th = threading.Thread(target=spin, daemon=True)
    th.start()

    def mode_now():
        return modes[-1][1] if modes else None

    def wait_damping(timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if mode_now() == "damping":
                return True
            time.sleep(0.05)
        return False

    results, no_effect = [], []
    try:
        if not wait_damping(90.0):
            print("the graph never came up damping (see /tmp/fault_matrix_*.log)", file=sys.stderr)
            return 1
        cells = [(s, f, st) for f, inputs in FAULTS.items() for s in inputs for st in ("rest", "metering")
                 if not (f == "drift" and st == "metering")]      # a held load only exists with the valve closed
        cells = [c for c in cells if re.search(a.only, f"{c[0]}/{c[1]}/{c[2]}")]
        direction = 1.0
        for n, (sensor, kind, st) in enumerate(cells, 1):
            if kind in CAN_FAULTS and not can:
                to_can_path()
                time.sleep(3.0)                  # the controller has seen the plant go and come back
                # the new plant holds its load at other pressures: to the held-load check a jump it
                # keeps until the valve opens again (as when a load is picked up at rest), so the
                # lever moves once, as an operator's would
                with lock:
                    state["lever"] = 0.45
                time.sleep(1.0)
                with lock:
                    state["lever"] = 0.0
                time.sleep(1.0)
                if not wait_damping(90.0):
                    print("the graph never came up damping over the CAN path (see /tmp/fault_matrix_*.log): "
                          f"{modes[-1][2] if modes else 'no diagnostics'}"
                          + (f" [bridge: {bridge_said[-1]}]" if bridge_said else ""), file=sys.stderr)
                    return 1
            lever = 0.0 if st == "rest" else 0.45 * direction   # just past the overlap: a slow motion
            direction = -direction
            with lock:
                state["lever"], state["fault"] = 0.0, None
            healthy = wait_damping(8.0)
            if not healthy:
                # a fault at rest can leave a held load the controller no longer trusts until the
                # valve opens (as when a load is picked up at rest): the operator moves the lever once
                with lock:
                    state["lever"] = 0.45
                time.sleep(1.0)
                with lock:
                    state["lever"] = 0.0
                healthy = wait_damping(8.0)
            if not healthy:
                print(f"cell {n}: not damping before it: {modes[-1][2][:160] if modes else ''}"
                      + (f" [bridge: {bridge_said[-1][:160]}]" if can and bridge_said else ""), file=sys.stderr)
            with lock:
                state["lever"] = lever
            time.sleep(1.0)                                     # a healthy second: the boom's own motion
            t_inject = time.time()                   # the observations' clock (above)
            with lock:
                state["fault"], state["since"], state["k"], state["frozen"] = (sensor, kind), time.monotonic(), 0, []
                state["effect"] = math.inf if kind in CAN_FAULTS else 0.0
            can_fault_in_path(kind, True)
            time.sleep(SLOW.get(kind, a.seconds))
            t_end = time.time()
            with lock:
                state["fault"], state["lever"] = None, 0.0
            can_fault_in_path(kind, False)
            fell = [t for t, m, _ in modes if t >= t_inject and m == "fallback"]
            detect_ms = (fell[0] - t_inject) * 1e3 if fell else math.nan
            reason = next((msg for t, m, msg in modes if t >= t_inject and m == "fallback"), "")
            outside = 0
            window = [(t, c) for t, c in cmds if t_inject <= t <= t_end]
            # the mode each command was sent in: fallback if it was reported from 50 ms before the
            # command to 50 ms after it (a fault that clears within the cell ends the fallback, and the
            # recovery's first command - at rest it jumps the overlap - goes out just before its report)
            mode_t = [t for t, _, _ in modes]
            first_outside = ""
            for t, c in window:
                j = bisect_right(mode_t, t - 0.05) - 1
                k = bisect_right(mode_t, t + 0.05)
                in_fallback = (bool(fell) and t > fell[0] + 0.05 and j >= 0
                               and all(m == "fallback" for _, m, _ in modes[j:k]))
                if st == "rest":
                    out = (in_fallback and c != 0.0) or (not in_fallback and not rest_lo - 1e-9 <= c <= rest_hi + 1e-9)
                else:
                    # the lever passed through, or zero: a lever message older than the controller's
                    # timeout (the bench's own timer late on a loaded machine) closes the valve
                    out = in_fallback and c != 0.0 and abs(c - lever) > 1e-6
                outside += out
                if out and not first_outside:
                    first_outside = (f" [first outside: {c:+.4f} at {(t - t_inject) * 1e3:.0f} ms, lever {lever:+.2f}, "
                                     f"mode {modes[j][1] if j >= 0 else '?'} since {(t - modes[j][0]) * 1e3:.0f} ms]")
            moved_deg = math.nan
            if st == "rest":
                ang_t = [t for t, _ in angles]

                def at(t):
                    return angles[max(bisect_right(ang_t, t) - 1, 0)][1]
                own_deg = math.degrees(abs(at(t_inject) - at(t_inject - 1.0)))
                moved_deg = math.degrees(abs(at(t_end) - at(t_inject)))
                outside += moved_deg > own_deg + a.rest_move_deg
            unseen = None
            if kind == "driver_stuck":
                # a driver stuck reporting zero reads true while the controller sends (about) zero: the
                # quiet boom at rest, its correction withdrawn
                sent_ma = max((abs(c) for _, c in window), default=0.0) * I_MAX_MA
                if sent_ma <= driver_tolerance_ma:
                    unseen = f"every command sent stayed within {sent_ma:.0f} mA of the zero it reports"
            elif state["effect"] < NO_EFFECT_PA:
                # the fault left the reading where it was (a raise workport at its floor stuck at zero,
                # frozen where it sits)
                unseen = f"the faulty reading stayed within {state['effect'] / 1e5:.2f} bar of the true one"
            if unseen and not fell:
                # no fault to detect; said, not counted
                print(f"{sensor}.{kind}.{st}: no effect ({unseen}), {outside} outside", flush=True)
                no_effect.append((sensor, kind, st))
                continue
            results.append((sensor, kind, st, detect_ms, outside))
            # one 'name: value' line per cell (bench/report.py keeps them), the reason on stderr
            print(f"{sensor}.{kind}.{st}: {'%.0f ms' % detect_ms if fell else 'NOT DETECTED'}, {outside} outside"
                  f"{', boom %.3f deg' % moved_deg if st == 'rest' else ''}{'' if healthy else ', from fallback'}",
                  flush=True)
            print(f"cell {n}/{len(cells)} {sensor}/{kind}/{st}: {reason[:120]}{first_outside}"
                  + (f" [bridge: {bridge_said[-1][:160]}]" if kind in CAN_FAULTS and bridge_said else ""),
                  file=sys.stderr, flush=True)
    finally:
        # the nodes first, whatever the teardown of this process does: none may outlive the bench
        for p in procs:
            try:
                os.killpg(p.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
        for p in procs:
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        spinning = False
        th.join(2.0)
        ex.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
    import numpy as np
    detected = [r for r in results if not math.isnan(r[3])]
    print(f"faults_without_effect: {len(no_effect)}")
    print(f"faults_total: {len(results)}")
    print(f"faults_detected: {len(detected)}")
    print(f"detection_ms_p50: {np.percentile([r[3] for r in detected], 50):.0f}" if detected else "detection_ms_p50: nan")
    print(f"detection_ms_p99: {np.percentile([r[3] for r in detected], 99):.0f}" if detected else "detection_ms_p99: nan")
    print(f"commands_outside_envelope: {sum(r[4] for r in results)}")
    print(f"faults_undetected: {len(results) - len(detected)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
