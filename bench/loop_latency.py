#!/usr/bin/env python3
"""Closed-loop latency: pressure sample stamp -> the valve command computed from it.

Plant, estimator and controller run as separate processes at 500 Hz (DDS on loopback, own domain);
the controller measures, per sample, the wall time from the sample's stamp (the plant's clock, the
same machine clock) to publishing the command it computed from it, and reports the figures on
/diagnostics. Baseline in the same run: a trivial echo node in place of estimator + controller
(groups the four workport pressures of a sample, publishes a command at once) with the plant, on the
same executor and at the controller's scheduling priority. Plant and controller run with the crane
suite's ``realtime_priority`` (SCHED_FIFO, config/suite_crane.yaml); ``--normal-scheduler`` runs every
process with the normal one.
Prints `name: value` lines; last line `latency_p99_ratio_vs_echo: N`.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "93")

import numpy as np

from node_procs import (  # bench/ is the script's directory
    cpu_seconds,
    node,
    stop,
    suite_priority,
)

REPO = Path(__file__).resolve().parents[1]
ECHO = r'''
import os, sys, time, signal
import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy
from sensor_msgs.msg import FluidPressure
from std_msgs.msg import Float64MultiArray
from hydrodamp_common.ros_runtime import make_executor, set_realtime_priority
rclpy.init(); n = Node("bench_echo"); lat = []; pending = {}
pub = n.create_publisher(Float64MultiArray, "/hydrodamp/valve/command", 10)
qos = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
topics = [f"/hydrodamp/{s}/pressure/{side}" for side in ("raise", "lower") for s in ("main_boom", "outer_boom")]
out = Float64MultiArray(data=[0.0, 0.0])
def on(i, m):
    key = (m.header.stamp.sec, m.header.stamp.nanosec)
    d = pending.setdefault(key, set()); d.add(i)
    if len(d) == 4:
        del pending[key]
        pub.publish(out)
        lat.append(time.time() - (key[0] + 1e-9 * key[1]))
        for k in [k for k in pending if k < key]: del pending[k]
for i, t in enumerate(topics):
    n.create_subscription(FluidPressure, t, lambda m, i=i: on(i, m), qos)
stop = []
signal.signal(signal.SIGINT, lambda *a: stop.append(1))
ex = make_executor(); ex.add_node(n)
set_realtime_priority(int(sys.argv[1]))
while not stop:
    ex.spin_once(timeout_sec=0.1)
print(" ".join(f"{x:.6f}" for x in lat[1000:]))
'''
PROBE = r'''
import json, sys, time, rclpy
from rclpy.node import Node
from diagnostic_msgs.msg import DiagnosticArray
rclpy.init(); n = Node("bench_loop_probe"); last = {}
def cb(m):
    for s in m.status:
        if s.name == "hydrodamp_controller: outer_boom":
            last.update({kv.key: kv.value for kv in s.values})
n.create_subscription(DiagnosticArray, "/diagnostics", cb, 50)
end = time.monotonic() + float(sys.argv[1])
while time.monotonic() < end:
    rclpy.spin_once(n, timeout_sec=0.1)
print(json.dumps(last))   # values may hold spaces (a reason, the last live changes)
'''



def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--normal-scheduler", action="store_true", help="no SCHED_FIFO for plant, controller and echo")
    args = ap.parse_args()
    warm = 5.0
    prio = {n: 0 if args.normal_scheduler else suite_priority(n) for n in ("plant", "estimator", "controller")}
    rt = {n: f"realtime_priority:={v}" for n, v in prio.items()}

    plant = node("hydrodamp_plant.plant_node", rt["plant"])
    echo = subprocess.Popen([sys.executable, "-c", ECHO, str(prio["controller"])], stdout=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        time.sleep(args.seconds / 2 + warm)
    finally:
        os.killpg(echo.pid, signal.SIGINT)
        out, _ = echo.communicate(timeout=30)
        stop(plant)
    base = np.array([float(x) for x in out.split()]) if out.strip() else np.zeros(1)

    plant = node("hydrodamp_plant.plant_node", rt["plant"])
    est = node("hydrodamp_estimator.estimator_node", rt["estimator"])
    ctl = node("hydrodamp_controller.controller_node", rt["controller"])
    probe = subprocess.Popen([sys.executable, "-c", PROBE, str(args.seconds + warm)], stdout=subprocess.PIPE, text=True)
    time.sleep(warm)
    c0 = {p.pid: cpu_seconds(p.pid) for p in (plant, est, ctl)}
    t0 = time.monotonic()
    out, _ = probe.communicate(timeout=args.seconds + warm + 60)
    dt = time.monotonic() - t0
    cpu = {p.pid: (cpu_seconds(p.pid) - c0[p.pid]) / dt for p in (plant, est, ctl)}
    stop(ctl, est, plant)
    vals = json.loads(out) if out.strip() else {}
    if "latency_p99_ms" not in vals:
        print("controller reported no latency (did it receive samples?)", file=sys.stderr)
        raise SystemExit(1)
    p99 = float(vals["latency_p99_ms"])
    b99 = float(np.percentile(base, 99) * 1e3)
    fifo = ', '.join(f"{k} {v}" for k, v in prio.items() if v)
    print(f"scheduler: {'SCHED_FIFO ' + fifo if fifo else 'normal'}")
    print(f"echo_latency_p50_ms: {np.percentile(base, 50) * 1e3:.3f}")
    print(f"echo_latency_p99_ms: {b99:.3f}")
    print(f"latency_p50_ms: {float(vals['latency_p50_ms']):.3f}")
    print(f"latency_max_ms: {float(vals['latency_max_ms']):.3f}")
    print(f"controller_samples: {vals.get('samples')}")
    print(f"cpu_plant_pct: {100 * cpu[plant.pid]:.0f}")
    print(f"cpu_estimator_pct: {100 * cpu[est.pid]:.0f}")
    print(f"cpu_controller_pct: {100 * cpu[ctl.pid]:.0f}")
    print(f"latency_p99_ms: {p99:.3f}")
    print(f"latency_p99_ratio_vs_echo: {p99 / b99:.2f}")


if __name__ == "__main__":
    main()
