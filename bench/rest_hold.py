"""The boom stays where the operator left it: stops on the suite's machines and on the second plant.

Per machine and stop - a second at full lever raising or lowering, the lever back to zero, 5 s after
it - at several loads and start angles, between the schedule's tuned points too, in-process with
sensor noise and the graph's one-sample latency: the tip vibration (Eq. 9.3, the accelerometer high-passed at 0.5 Hz) over
the 2.5 s from the release, open loop and with the schedule; the drift after the stop had rung out
(performance.drift_after_stop: the mean angle over the last 0.5 s against the mean over 0.5 s from
1.5 s after the release); and the final angle against the open loop's and against the angle at the
release. A stop whose boom drifts beyond performance.DRIFT_BOUND_DEG more than the open loop's, or
ends beyond FINAL_BOUND_DEG off it (and not closer to the release than the open loop:
performance.stop_fails), fails, whatever its vibration.

Machines: the excavator and the crane with their shipped schedules; ``second_plant``, the boom of
hydrodamp_second_plant (another structure than the description the controller knows,
config/open_centre_boom.yaml, whose schedule the tuner wrote in-process on the description);
``second_plant_sinker``, the same boom with the open centre closing late and a large notch on the
bore's meter-out edge, so that near the overlaps it lowers under load much faster than it raises,
with the same schedule (the description knows neither); and ``second_plant_sinker_moving_only``,
the sinker run with a hand-set schedule of moving tables only (the plan format without rest tables,
the gains of the description's first raise point in both directions at every load): what made a
damped boom sink after every stop before the controller watched it at rest, kept as the watch's
stress case. ``--no-watch`` runs with the watch at its loosest bounds, to show what it holds.

``--live``: every machine as nodes in the live graph instead, in real time over ROS (DDS on
loopback, its own domain) - the plant's node (the second plant's own, or the suite's on the
excavator and the crane), the estimator and the controller on the description, each in its own
process, the bench as the operator (Joy) and the recorder of the plant's truth and its tip
accelerometer - per load one graph per mode (open loop, damping) with a stop after raising from
35 deg (the crane's outer boom from 100 deg, its main boom at the description's angle) and one
after lowering back; the watch there runs as the controller node has it, on the machine's angle
sensor where it has one (the excavator, the second plant) and on the estimator's position on the
crane, not on the truth.

    python bench/rest_hold.py [--machines excavator second_plant ...] [--seconds N] [--no-watch] [--live]

Prints per stop ``<machine>_<stop>_reduction_pct``, ``..._drift_deg`` (and the open loop's),
``..._final_diff_deg``, ``..._final_from_release_deg`` (and the open loop's) and ``..._fails`` (0 or 1); per machine ``rest_drift_max_deg_<machine>``, ``stop_reduction_min_pct_<machine>``
(a failing stop counts 0); last ``rest_drift_max_deg``: the largest |drift| after any damped stop.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import OperatorProfile
from hydrodamp_controller.gain_schedule import constant_schedule, load_schedule
from hydrodamp_controller.performance import drift_after_stop, stop_fails
from hydrodamp_controller.rest_watch import LIMITS, RestWatchConfig
from hydrodamp_controller.supervisor import SupervisorConfig
from hydrodamp_second_plant.open_centre_boom import SINKER, loop_plant
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.costs import integral_abs

T_MOVE, T_RELEASE, AFTER_S, WINDOW_S = 0.3, 1.3, 5.0, 2.5
# --live: the machines run as nodes, and the stops' start angle (deg) of the section the lever moves
LIVE = {"excavator": 35.0, "second_plant": 35.0, "second_plant_sinker": 35.0, "second_plant_sinker_moving_only": 35.0,
        "crane": 100.0}
LOOSEST = RestWatchConfig(**{k: hi for k, (lo, hi) in LIMITS.items() if k != "withdraw_s"}, one_way=False)


def machines():
    """name -> (description, schedule, plant or None, section, loads, start angles deg, lever), stops
    between the tuned points included (the excavator's points: 0/250/500 kg, 25/45 deg; the crane's
    outer boom 0/500/1000 kg, 100/130 deg; the second plant's 0/400 kg at 35 deg)."""
    ocb = load_machine(resolve_config("open_centre_boom"))
    moving_only = constant_schedule(ocb.section_names, {"boom": {"raise": (-0.17, 0.0, 0.0039), "lower": (-0.17, 0.0, 0.0039)}})
    out = {
        "excavator": ("excavator", "gain_schedule_excavator", None, "boom", (0, 125, 375, 500), (25, 35, 45), 1.0),
        "crane": ("crane", "gain_schedule_crane", None, "outer_boom", (0, 250, 750), (100, 115), 1.0),
        "second_plant": (ocb, "gain_schedule_open_centre_boom", loop_plant(), "boom", (150, 300, 450), (28, 35, 42), 1.0),
        "second_plant_sinker": (ocb, "gain_schedule_open_centre_boom", loop_plant(SINKER), "boom", (150, 300, 450), (30, 40),
                                1.0),
        "second_plant_sinker_moving_only": (ocb, moving_only, loop_plant(SINKER), "boom", (150, 300, 450), (30, 40), 1.0),
    }
    return out


def score(t, angle_deg, accel, t_release):
    """(vibration over the 2.5 s from the release, drift after the stop, final angle from the release)."""
    vib = integral_abs(t, accel, t_release, t_release + WINDOW_S, highpass_hz=0.5)
    i = int(np.searchsorted(t, t_release))
    end = (t > t_release + AFTER_S - 0.1) & (t <= t_release + AFTER_S)
    return vib, drift_after_stop(t, angle_deg, t_release, t_release + AFTER_S), float(angle_deg[end].mean() - angle_deg[i])


def live_graph(name: str, load: float, description: str, machine) -> tuple[str, list[str], str, str]:
    """The plant's node and its parameters, the description the estimator and controller run on, the
    accelerometer scored: the second plant's node, or the suite's plant node on the excavator and the
    crane (the crane's other boom at its description's angle)."""
    start = LIVE[name]
    if name.startswith("second_plant"):
        variant = "sinker" if name.startswith("second_plant_sinker") else "nominal"
        return ("hydrodamp_second_plant.boom_node", [f"variant:={variant}", f"load_kg:={load:g}", f"initial_deg:={start}"],
                "open_centre_boom", "tip")
    section = machines()[name][3]
    angles = [start if s.name == section else math.degrees(s.joint.initial) for s in machine.sections]
    return ("hydrodamp_plant.plant_node", [f"machine:={description}", f"load_kg:={load:g}",
                                           f"initial_deg:=[{', '.join(f'{a:.1f}' for a in angles)}]"],
            description, machine.sensors.accelerometers[0].name)


def live(name: str, loads, sched_path: str, description: str, machine, section: str) -> list[tuple[str, list]]:
    """One graph per load and mode in real time; per stop (tag, [(vib, drift, from_release) open loop, damped]).
    The lever moves ``section`` (its axis of the Joy), the others stay at rest."""
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("ROS_DOMAIN_ID", str(70 + os.getpid() % 20))
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from sensor_msgs.msg import Imu, JointState, Joy
    from std_msgs.msg import Float64MultiArray

    from hydrodamp_common.ros_runtime import SENSOR_PUB_QOS, SENSOR_QOS
    from hydrodamp_common.topics import IMU, OPERATOR_JOY, SIM_JOINT_STATES, VALVE_COMMAND
    from node_procs import node, stop
    k, n = machine.section_names.index(section), len(machine.section_names)

    def axes(lever: float) -> list[float]:
        return [lever if i == k else 0.0 for i in range(n)]
    levers = [(T_MOVE, 1.0), (T_RELEASE, 0.0), (T_RELEASE + AFTER_S + T_MOVE, -1.0), (2 * T_RELEASE + AFTER_S, 0.0)]
    releases = [T_RELEASE, 2 * T_RELEASE + AFTER_S - T_MOVE + T_MOVE]
    duration = releases[1] + AFTER_S
    rclpy.init()
    bench = rclpy.create_node("rest_hold_bench")
    ex = SingleThreadedExecutor()
    ex.add_node(bench)
    spin = threading.Thread(target=ex.spin, daemon=True)
    spin.start()
    rec: dict[str, list] = {"angle": [], "accel": [], "cmd": []}
    bench.create_subscription(JointState, SIM_JOINT_STATES.pattern,
                              lambda m: rec["angle"].append((time.monotonic(), m.position[k])), SENSOR_QOS)
    accelerometer = live_graph(name, 0.0, description, machine)[3]
    bench.create_subscription(Imu, IMU.name(accelerometer=accelerometer),
                              lambda m: rec["accel"].append((time.monotonic(), m.linear_acceleration.y)), SENSOR_QOS)
    bench.create_subscription(Float64MultiArray, VALVE_COMMAND.pattern,
                              lambda m: rec["cmd"].append(time.monotonic()), SENSOR_QOS)
    joy = bench.create_publisher(Joy, OPERATOR_JOY.pattern, SENSOR_PUB_QOS)
    out = []
    try:
        for load in loads:
            per_mode = []
            for mode in ("open_loop", "damping"):
                plant, params, desc, _ = live_graph(name, load, description, machine)
                procs = [node(plant, *params),
                         node("hydrodamp_estimator.estimator_node", f"machine:={desc}"),
                         node("hydrodamp_controller.controller_node", f"machine:={desc}",
                              f"schedule:={sched_path}", f"mode:={mode}")]
                try:
                    for v in rec.values():
                        v.clear()
                    t_wait = time.monotonic() + 60.0
                    while len(rec["cmd"]) < 500 and time.monotonic() < t_wait:      # the graph is up: a second of commands
                        if any(p.poll() is not None for p in procs):
                            raise RuntimeError(f"a node of the {mode} graph ended (exit {[p.poll() for p in procs]})")
                        msg = Joy(axes=axes(0.0))
                        msg.header.stamp = bench.get_clock().now().to_msg()
                        joy.publish(msg)
                        time.sleep(0.01)
                    if len(rec["cmd"]) < 500:
                        raise RuntimeError(f"the {mode} graph published no valve command in 60 s")
                    t0 = time.monotonic()
                    for v in rec.values():
                        v.clear()
                    while (t := time.monotonic() - t0) < duration:
                        lever = 0.0
                        for ts, c in levers:
                            if t >= ts:
                                lever = c
                        msg = Joy(axes=axes(lever))
                        msg.header.stamp = bench.get_clock().now().to_msg()
                        joy.publish(msg)
                        time.sleep(0.01)
                    a = np.array(rec["angle"])
                    acc = np.array(rec["accel"])
                    ta, ang = a[:, 0] - t0, np.degrees(a[:, 1])
                    acc_i = np.interp(ta, acc[:, 0] - t0, acc[:, 1])
                    per_mode.append([score(ta, ang, acc_i, r) for r in releases])
                    print(f"[{name} live {load:g} kg {mode}] {len(a)} samples in {duration:.1f} s", file=sys.stderr)
                finally:
                    stop(*procs)
            for j, direction in enumerate(("raise", "lower")):
                out.append((f"{name}_live_{direction}_{load:g}kg", [per_mode[0][j], per_mode[1][j]]))
    finally:
        ex.shutdown()
        bench.destroy_node()
        rclpy.try_shutdown()
    return out


def report(name: str, tag: str, ol, dm) -> tuple[float, float, str]:
    """Prints one stop's figures; (reduction counted, |drift|, why it fails)."""
    red = 100.0 * (1.0 - dm[0] / ol[0])
    why = stop_fails(dm[1], ol[1], math.nan, dm[2], ol[2])
    print(f"{tag}_reduction_pct: {red:.1f}")
    print(f"{tag}_drift_deg: {dm[1]:+.3f}")
    print(f"{tag}_drift_open_loop_deg: {ol[1]:+.3f}")
    print(f"{tag}_final_from_release_deg: {dm[2]:+.2f}")
    print(f"{tag}_final_from_release_open_loop_deg: {ol[2]:+.2f}")
    print(f"{tag}_fails: {int(bool(why))}")
    print(f"[{name}] {tag}: {red:.0f} % less ringing, drift {dm[1]:+.3f} deg, final {dm[2]:+.2f} deg from the release "
          f"(open loop {ol[2]:+.2f}){' FAILS: ' + why if why else ''}", file=sys.stderr)
    return (0.0 if why else red), abs(dm[1]), why


def stops(loads, angles):
    for direction in (1.0, -1.0):
        for load in loads:
            for angle in angles:
                yield direction, float(load), float(angle)


def stop_in_process(machine, schedule, plant, section: str, direction: float, load: float, angle: float,
                    lever: float, sup: SupervisorConfig, rest_watch: RestWatchConfig | None = None,
                    open_loops: dict | None = None):
    """One stop open loop and with ``schedule`` in-process: (reduction %, [drift open loop, damped],
    final angle off the open loop's, [final from the release open loop, damped], why it fails or "").
    ``open_loops``: the open-loop runs kept by stop, for a caller that scores many schedules on one
    plant (``plant`` given: its open loop passes the lever to the valve whatever the description)."""
    k = machine.section_names.index(section)
    init = {section: math.radians(angle)}     # the other sections at their descriptions' angles
    prof = OperatorProfile("stop", T_RELEASE + AFTER_S, {section: np.array([[0.0, 0.0], [T_MOVE, direction * lever],
                                                                           [T_RELEASE, 0.0]])}, load, init)

    def run(s):
        return run_closed_loop(machine, prof, s, load, supervisor=sup, delay_samples=1, plant=plant,
                               rest_watch=rest_watch if s is not None else None)
    key = (section, direction, load, angle, lever)
    if open_loops is None or plant is None:
        runs = [run(None), run(schedule)]
    else:
        if key not in open_loops:
            open_loops[key] = run(None)
        runs = [open_loops[key], run(schedule)]
    vib = [integral_abs(r.time, r.accelerometers[:, 0, 1], T_RELEASE, T_RELEASE + WINDOW_S, highpass_hz=0.5)
           for r in runs]
    ang = [np.degrees(r.angles[:, k]) for r in runs]
    drift = [drift_after_stop(r.time, a, T_RELEASE) for r, a in zip(runs, ang)]
    final = float(np.mean(ang[1][-50:]) - np.mean(ang[0][-50:]))
    i_rel = int(np.searchsorted(runs[0].time, T_RELEASE))
    from_release = [float(np.mean(a[-50:]) - a[i_rel]) for a in ang]
    why = stop_fails(drift[1], drift[0], final, from_release[1], from_release[0])
    return 100.0 * (1.0 - vib[1] / vib[0]), drift, final, from_release, why


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--machines", nargs="+", default=["excavator", "second_plant", "second_plant_sinker",
                                                        "second_plant_sinker_moving_only", "crane"])
    ap.add_argument("--seconds", type=float, default=None, help="stop starting new stops after this long")
    ap.add_argument("--no-watch", action="store_true", help="the watch at rest at its loosest bounds")
    ap.add_argument("--live", action="store_true", help="the machines live over ROS in real time, as nodes")
    args = ap.parse_args(argv)
    table = machines()
    if args.live:
        return main_live(args, table)
    unknown = [m for m in args.machines if m not in table]
    if unknown:
        print(f"machines: {unknown[0]!r}: not one of {', '.join(table)}", file=sys.stderr)
        return 2
    t_start = time.monotonic()
    sup = SupervisorConfig(authority=0.3, slew_rate=20.0, recovery_hold_s=0.0, recovery_ramp_s=0.0)
    drift_max: dict[str, float] = {}
    for name in args.machines:
        desc, sched, plant, section, loads, angles, lever = table[name]
        machine = load_machine(resolve_config(desc)) if isinstance(desc, str) else desc
        schedule = load_schedule(resolve_config(sched), machine.section_names) if isinstance(sched, str) else sched
        reds, drifts = [], []
        all_stops = list(stops(loads, angles))
        for n, (direction, load, angle) in enumerate(all_stops, 1):
            if args.seconds is not None and time.monotonic() - t_start > args.seconds:
                break
            red, drift, final, from_release, why = stop_in_process(machine, schedule, plant, section, direction, load,
                                                                   angle, lever, sup, LOOSEST if args.no_watch else None)
            tag = f"{name}_{'raise' if direction > 0 else 'lower'}_{load:g}kg_{angle:g}deg"
            print(f"{tag}_reduction_pct: {red:.1f}")
            print(f"{tag}_drift_deg: {drift[1]:+.3f}")
            print(f"{tag}_drift_open_loop_deg: {drift[0]:+.3f}")
            print(f"{tag}_final_diff_deg: {final:+.2f}")
            print(f"{tag}_final_from_release_deg: {from_release[1]:+.2f}")
            print(f"{tag}_final_from_release_open_loop_deg: {from_release[0]:+.2f}")
            print(f"{tag}_fails: {int(bool(why))}")
            print(f"[{name} {n}/{len(all_stops)}] {tag}: {red:.0f} % less ringing, drift {drift[1]:+.3f} deg, "
                  f"final {final:+.2f} deg off the open loop, {from_release[1]:+.2f} from the release (open loop "
                  f"{from_release[0]:+.2f}){' FAILS: ' + why if why else ''}", file=sys.stderr)
            reds.append(0.0 if why else red)
            drifts.append(abs(drift[1]))
        if drifts:
            drift_max[name] = max(drifts)
            print(f"rest_drift_max_deg_{name}: {max(drifts):.3f}")
            print(f"stop_reduction_min_pct_{name}: {min(reds):.1f}")
    if not drift_max:
        print("no stop ran within --seconds", file=sys.stderr)
        return 1
    print(f"rest_drift_max_deg: {max(drift_max.values()):.3f}")
    return 0


def main_live(args, table) -> int:
    drift_max, reds = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in [m for m in args.machines if m in LIVE]:
            desc, sched, _, section, loads, _, _ = table[name]
            machine = load_machine(resolve_config(desc)) if isinstance(desc, str) else desc
            if isinstance(sched, str):
                path = sched
            else:                         # a schedule built here: the controller node reads a file
                path = str(Path(tmp) / f"{name}.yaml")
                Path(path).write_text(sched.to_yaml())
            for tag, (ol, dm) in live(name, loads, path, desc if isinstance(desc, str) else "open_centre_boom", machine,
                                      section):
                red, drift, _ = report(name, tag, ol, dm)
                reds.setdefault(name, []).append(red)
                drift_max[name] = max(drift_max.get(name, 0.0), drift)
    for name in drift_max:
        print(f"rest_drift_max_deg_{name}_live: {drift_max[name]:.3f}")
        print(f"stop_reduction_min_pct_{name}_live: {min(reds[name]):.1f}")
    if not drift_max:
        print(f"--live runs {', '.join(LIVE)}: give one of them in --machines", file=sys.stderr)
        return 2
    print(f"rest_drift_max_deg: {max(drift_max.values()):.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
