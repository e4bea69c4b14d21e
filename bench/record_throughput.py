#!/usr/bin/env python3
"""Recording the whole crane suite at 500 Hz.

Starts plant, estimator, controller and recorder as processes (DDS on loopback, own domain; plant and
controller at the crane suite's SCHED_FIFO priority unless `--normal-scheduler`) for
``--seconds`` (default 600), then stops the recorder and reads the bag back. Published vs recorded:
the plant's own /diagnostics (recorded in the bag) give its simulated time, which advances exactly
one sample period per published sample, so between the first and the last of them the plant
published (sim_time difference / period) samples of each sensor topic; the bag's count of each topic
in that window is compared with it. The window is taken on the plant's own stamps (diagnostics and samples share its clock).
Prints per topic, the recorder's own dropped count, the CPU share
of every process, and last `dropped: N` (messages missing from the bag over all sensor topics).
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "94")

from node_procs import (  # bench/ is the script's directory
    cpu_seconds,
    node,
    stop,
    suite_priority,
)

TOPICS = ["/hydrodamp/main_boom/pressure/raise", "/hydrodamp/main_boom/pressure/lower",
          "/hydrodamp/outer_boom/pressure/raise", "/hydrodamp/outer_boom/pressure/lower",
          "/hydrodamp/supply/pressure", "/hydrodamp/tank/pressure", "/hydrodamp/outer_boom_tip/imu",
          "/hydrodamp/sim/joint_states", "/hydrodamp/sim/supply_power"]



def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--without", nargs="*", default=[], choices=["estimator", "controller"],
                    help="leave these out (to see what the recorder does with more CPU)")
    ap.add_argument("--normal-scheduler", action="store_true", help="no SCHED_FIFO for plant and controller")
    args = ap.parse_args()
    from rosbags.highlevel import AnyReader
    rt = {n: f"realtime_priority:={0 if args.normal_scheduler else suite_priority(n)}"
          for n in ("plant", "estimator", "controller", "recorder")}

    bag = Path(tempfile.mkdtemp(prefix="hydrodamp_rec_")) / "bag"
    procs = {"plant": node("hydrodamp_plant.plant_node", rt["plant"])}
    if "estimator" not in args.without:
        procs["estimator"] = node("hydrodamp_estimator.estimator_node", rt["estimator"])
    if "controller" not in args.without:
        procs["controller"] = node("hydrodamp_controller.controller_node", rt["controller"])
    procs["recorder"] = node("hydrodamp_bringup.recorder_node", f"output:={bag}", rt["recorder"])
    time.sleep(8.0)                                   # start-up, discovery, first compiled calls
    c0 = {n: cpu_seconds(p.pid) for n, p in procs.items()}
    t0 = time.monotonic()
    end = t0 + args.seconds
    while time.monotonic() < end:
        time.sleep(min(10.0, max(end - time.monotonic(), 0.0)))
        print(f"... {time.monotonic() - t0:.0f} / {args.seconds:.0f} s", file=sys.stderr, flush=True)
    dt = time.monotonic() - t0
    cpu = {n: (cpu_seconds(p.pid) - c0[n]) / dt for n, p in procs.items()}
    stop(procs["recorder"], timeout=30.0)
    stop(*(procs[n] for n in ("controller", "estimator", "plant") if n in procs), timeout=30.0)

    with AnyReader([bag]) as r:
        conns = [c for c in r.connections if c.topic in TOPICS or c.topic == "/diagnostics"]
        counts = {t: [] for t in TOPICS}
        plant_diag = []
        rec_dropped = 0
        for c, t_ns, raw in r.messages(connections=conns):
            m = r.deserialize(raw, c.msgtype)
            if c.topic == "/diagnostics":
                stamp = m.header.stamp.sec * 10**9 + m.header.stamp.nanosec
                for st in m.status:
                    vals = {kv.key: kv.value for kv in st.values}
                    if st.name.startswith("hydrodamp_plant"):
                        plant_diag.append((stamp, float(vals["sim_time_s"])))
                    elif st.name == "hydrodamp_recorder":
                        rec_dropped = int(vals["dropped"])
            elif c.topic == "/hydrodamp/sim/supply_power":
                counts[c.topic].append(round(m.data[0] * 1e9))
            else:   # the plant's stamps, not the recorder's receive times: no edge effect of its latency
                counts[c.topic].append(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec)
    (ta, sa), (tb, sb) = plant_diag[1], plant_diag[-1]
    expected = round((sb - sa) / 0.002)
    missing = 0
    for t in TOPICS:
        n = sum(1 for x in counts[t] if ta <= x <= tb)
        missing += max(expected - n - 2, 0)            # +-1 sample at each edge of the window
        print(f"{t}: published {expected}, recorded {n}")
    for n, share in cpu.items():
        print(f"cpu_{n}_pct: {100 * share:.0f}")
    print(f"cpu_suite_cores: {sum(cpu.values()):.2f}")
    print(f"recorder_dropped: {rec_dropped}")
    print(f"seconds_compared: {(tb - ta) * 1e-9:.0f}")
    print(f"dropped: {missing}")


if __name__ == "__main__":
    main()
