#!/usr/bin/env python3
"""Publish-period jitter of the plant node at 500 Hz in real time.

Starts the plant node as its own process (DDS on loopback, its own domain), subscribes to one
500 Hz topic in this process and measures the node's publish period from the message stamps
(the node's clock at each sample), so that this process's own scheduling does not enter. The
baseline, measured in the same run, is an idle 500 Hz publisher of the same message type with
nothing to compute. Prints `name: value` lines, headline last.
"""
import argparse
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "91")

import numpy as np

REPO = Path(__file__).resolve().parents[1]

BASELINE = r'''
import os, time, threading, rclpy
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure
rclpy.init(); n = Node("baseline_pub"); pub = n.create_publisher(FluidPressure, "/bench/baseline", 10)
m = FluidPressure(); nxt = time.monotonic()
try:
    while rclpy.ok():
        nxt += 0.002; d = nxt - time.monotonic()
        if d > 0: time.sleep(d)
        m.header.stamp = n.get_clock().now().to_msg(); pub.publish(m)
except KeyboardInterrupt:
    pass
'''


def collect(topic: str, seconds: float, proc: subprocess.Popen) -> tuple[np.ndarray, float]:
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from sensor_msgs.msg import FluidPressure
    node = Node(f"bench_{topic.strip('/').replace('/', '_')}")
    stamps = []
    node.create_subscription(FluidPressure, topic,
                             lambda m: stamps.append(m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec), 5000)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    th = threading.Thread(target=ex.spin, daemon=True)
    th.start()
    t_end = time.monotonic() + 60
    while not stamps and time.monotonic() < t_end:
        time.sleep(0.1)
    time.sleep(1.0)   # warm-up
    stamps.clear()
    cpu0 = _cpu(proc.pid)
    time.sleep(seconds)
    cpu = (_cpu(proc.pid) - cpu0) / seconds
    ex.shutdown()
    node.destroy_node()
    s = np.unique(np.array(stamps))
    return np.diff(s), cpu


def _cpu(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        parts = f.read().rsplit(")", 1)[1].split()
    return (int(parts[11]) + int(parts[12])) / os.sysconf("SC_CLK_TCK")


def run(args, seconds, topic, log):
    p = subprocess.Popen(args, stdout=open(log, "wb"), stderr=subprocess.STDOUT, start_new_session=True)
    try:
        return collect(topic, seconds, p)
    finally:
        os.killpg(p.pid, signal.SIGINT)
        try:
            p.wait(5)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    a = ap.parse_args()
    import rclpy
    rclpy.init()
    try:
        base, base_cpu = run([sys.executable, "-c", BASELINE], min(a.seconds, 20.0), "/bench/baseline", "/tmp/bench_baseline.log")
        plant, plant_cpu = run([sys.executable, "-m", "hydrodamp_plant.plant_node"], a.seconds,
                               "/hydrodamp/outer_boom/pressure/raise", "/tmp/bench_plant.log")
    finally:
        rclpy.try_shutdown()
    ms = plant * 1e3
    # what was measured is the plant at 500 Hz: the samples of the window arrived
    if len(ms) < 0.9 * 500 * a.seconds * 0.8:
        raise SystemExit(f"only {len(ms) + 1} samples in {a.seconds:g} s: this would not measure the plant's period")
    print(f"samples: {len(ms) + 1}")
    print(f"period_p50_ms: {np.percentile(ms, 50):.3f}")
    print(f"period_max_ms: {ms.max():.3f}")
    print(f"baseline_idle_publisher_period_p99_ms: {np.percentile(base * 1e3, 99):.3f}")
    print(f"baseline_idle_publisher_cpu_share: {base_cpu:.3f}")
    print(f"plant_node_cpu_share: {plant_cpu:.3f}")
    print(f"period_p99_ratio_vs_baseline: {np.percentile(ms, 99) / np.percentile(base * 1e3, 99):.2f}")
    print(f"period_p99_ms: {np.percentile(ms, 99):.3f}")


if __name__ == "__main__":
    main()
