#!/usr/bin/env python3
"""CAN bridge throughput and frame-to-topic latency at a 1 kHz frame rate.

The bridge node runs in this process on python-can's virtual bus (shared between threads of one
process only) with a simulated ECU thread sending the outer-boom workport frame at 1 kHz, each
stamped with its send time. A subscriber in its own process records, per message, its receive time
minus the message stamp (same machine clock). Baseline in the same run: a plain rclpy publisher
thread at 1 kHz in this process (no bus, no decoding) to the same subscriber. Prints `name: value`
lines; last line `latency_p99_ms: N`.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "92")

import numpy as np

REPO = Path(__file__).resolve().parents[1]
SUBSCRIBER = r'''
import sys, time, rclpy
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure
rclpy.init(); n = Node("bench_can_sub"); lat = []
n.create_subscription(FluidPressure, sys.argv[1],
    lambda m: lat.append(time.time() - (m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec)), 5000)
end = time.monotonic() + float(sys.argv[2])
while time.monotonic() < end:
    rclpy.spin_once(n, timeout_sec=0.05)
print(len(lat)); print(" ".join(f"{x:.6f}" for x in lat))
'''


def subscriber(topic: str, seconds: float) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", SUBSCRIBER, topic, str(seconds)], stdout=subprocess.PIPE, text=True)


def result(proc: subprocess.Popen, warmup: int) -> tuple[np.ndarray, int]:
    out, _ = proc.communicate(timeout=120)
    lines = out.strip().splitlines()
    lat = np.array([float(x) for x in lines[1].split()]) if len(lines) > 1 and lines[1] else np.zeros(0)
    return lat[warmup:], len(lat)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=20.0)
    args = ap.parse_args()
    import can
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from sensor_msgs.msg import FluidPressure

    from hydrodamp_can_bridge.can_bridge_node import CanBridgeNode
    from hydrodamp_common.ros_runtime import SENSOR_QOS, stamp_of

    rclpy.init()
    warm = 3.0
    # baseline: a bare publisher at 1 kHz
    base_node = Node("bench_baseline_pub")
    pub = base_node.create_publisher(FluidPressure, "/bench/can_baseline", SENSOR_QOS)
    sub = subscriber("/bench/can_baseline", args.seconds + warm)
    t_end = time.monotonic() + args.seconds + warm - 0.5
    nxt = time.monotonic()
    m = FluidPressure()
    while time.monotonic() < t_end:
        nxt += 0.001
        d = nxt - time.monotonic()
        if d > 0:
            time.sleep(d)
        m.header.stamp = stamp_of(time.time())
        pub.publish(m)
    base, _ = result(sub, 1000)
    base_node.destroy_node()

    channel = f"bench_can_{os.getpid()}"
    bridge = CanBridgeNode(parameter_overrides=[Parameter("interface", value="virtual"),
                                                Parameter("channel", value=channel)])
    ex = SingleThreadedExecutor()
    ex.add_node(bridge)
    spin = threading.Thread(target=ex.spin, daemon=True)
    spin.start()
    bridge.start()
    ecu = can.Bus(interface="virtual", channel=channel, preserve_timestamps=True)
    msg = bridge.mapping.db.get_message_by_name("WorkportPressures_OuterBoom")
    data = msg.encode({"p_raise": 120.0, "p_lower": 10.0, "counter": 0})
    topic = "/hydrodamp/outer_boom/pressure/raise"
    sub = subscriber(topic, args.seconds + warm + 5.0)
    end = time.monotonic() + 5.0
    while bridge.pubs[topic].get_subscription_count() < 1 and time.monotonic() < end:
        time.sleep(0.05)
    time.sleep(0.5)     # matched is not yet delivering: the first messages of a new pair can be lost
    sent = 0
    t_start = time.monotonic()
    t_end = t_start + args.seconds + warm - 0.5
    nxt = t_start
    while time.monotonic() < t_end:
        nxt += 0.001
        d = nxt - time.monotonic()
        if d > 0:
            time.sleep(d)
        ecu.send(can.Message(arbitration_id=msg.frame_id, data=data, is_extended_id=True, timestamp=time.time()))
        sent += 1
    elapsed = time.monotonic() - t_start
    lat, received = result(sub, 1000)
    decoded, published = bridge.decoder.counts["decoded"], bridge.counts["published"]
    bridge.stop()
    ecu.shutdown()
    ex.shutdown()
    spin.join(2.0)
    bridge.destroy_node()
    rclpy.try_shutdown()
    if not (received > 0.9 * sent and len(lat) > 0):
        raise SystemExit(f"{received} of {sent} frames reached the subscriber: this would not measure the bridge")
    print(f"frames_sent: {sent}")
    print(f"frames_decoded: {decoded}")
    print(f"frames_lost_in_bridge: {sent - decoded}")
    print(f"published_per_s: {published / elapsed:.0f}")
    print(f"topic_messages_lost: {sent - received}")
    print(f"baseline_latency_p99_ms: {np.percentile(base, 99) * 1e3:.3f}")
    print(f"latency_p50_ms: {np.percentile(lat, 50) * 1e3:.3f}")
    print(f"latency_max_ms: {lat.max() * 1e3:.3f}")
    print(f"latency_p99_ratio_vs_baseline: {np.percentile(lat, 99) / np.percentile(base, 99):.2f}")
    print(f"latency_p99_ms: {np.percentile(lat, 99) * 1e3:.3f}")


if __name__ == "__main__":
    main()
