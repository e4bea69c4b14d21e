#!/usr/bin/env python3
"""Recording the whole crane suite at 500 Hz.

Starts plant, estimator, controller and recorder as processes (DDS on loopback, own domain; plant and
controller at the crane suite's SCHED_FIFO priority unless `--normal-scheduler`) for
``--seconds`` (default 600), then stops the plant first, then the others, and reads the bag back.
What was published is counted exactly: the plant runs on the simulated clock (in real time), so every
sample's stamp is a whole multiple of the 2 ms period - a sequence number - and its final
/diagnostics (in the bag) name the last sample it sent. Every topic of the plant (its sensor and
truth topics: nine at 500 Hz, the bulk of the suite's traffic) must be in the bag without a gap from
the first sample its subscription got to that last one; no slack. (The estimator publishes only the
samples it steps, so a gap in its outputs is its own, counted as ``missed`` in its diagnostics.)
Prints per topic published and recorded, the recorder's own dropped count, the CPU share of every
process, and last `dropped: N` (samples missing from the bag over all those topics).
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
PERIOD_NS = 2_000_000



def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--without", nargs="*", default=[], choices=["estimator", "controller"],
                    help="leave these out (to see what the recorder does with more CPU)")
    ap.add_argument("--normal-scheduler", action="store_true", help="no SCHED_FIFO for plant and controller")
    args = ap.parse_args()
    from hydrodamp_bags.reader import read_messages
    rt = {n: f"realtime_priority:={0 if args.normal_scheduler else suite_priority(n)}"
          for n in ("plant", "estimator", "controller", "recorder")}

    bag = Path(tempfile.mkdtemp(prefix="hydrodamp_rec_")) / "bag"
    sim = "use_sim_time:=true"
    procs = {"plant": node("hydrodamp_plant.plant_node", rt["plant"], "clock:=sim")}
    if "estimator" not in args.without:
        procs["estimator"] = node("hydrodamp_estimator.estimator_node", rt["estimator"], sim)
    if "controller" not in args.without:
        procs["controller"] = node("hydrodamp_controller.controller_node", rt["controller"], sim)
    procs["recorder"] = node("hydrodamp_bags.recorder_node", f"output:={bag}", rt["recorder"], sim)
    time.sleep(8.0)                                   # start-up, discovery, first compiled calls
    c0 = {n: cpu_seconds(p.pid) for n, p in procs.items()}
    t0 = time.monotonic()
    end = t0 + args.seconds
    while time.monotonic() < end:
        time.sleep(min(10.0, max(end - time.monotonic(), 0.0)))
        print(f"... {time.monotonic() - t0:.0f} / {args.seconds:.0f} s", file=sys.stderr, flush=True)
    dt = time.monotonic() - t0
    cpu = {n: (cpu_seconds(p.pid) - c0[n]) / dt for n, p in procs.items()}
    stop(procs["plant"], timeout=30.0)               # first: its last word (the last sample sent) is recorded
    stop(*(procs[n] for n in ("controller", "estimator") if n in procs), timeout=30.0)
    time.sleep(1.0)
    stop(procs["recorder"], timeout=30.0)

    checked = TOPICS
    stamps = {t: [] for t in checked}
    last = None
    rec_dropped = 0
    for topic, t_ns, m in read_messages(bag, [*checked, "/diagnostics"]):
        if topic == "/diagnostics":
            for st in m.status:
                vals = {kv.key: kv.value for kv in st.values}
                if st.name.startswith("hydrodamp_plant"):
                    last = int(vals["last_sample_stamp_ns"])
                elif st.name == "hydrodamp_recorder":
                    rec_dropped = int(vals["dropped"])
        elif topic == "/hydrodamp/sim/supply_power":
            stamps[topic].append(round(m.data[0] * 1e9))
        else:
            stamps[topic].append(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec)
    if last is None:
        raise SystemExit("the plant's final diagnostics are not in the bag: nothing to count against")
    missing = 0
    for t in checked:
        k = {round(x / PERIOD_NS) for x in stamps[t]}
        if not k:
            raise SystemExit(f"{t}: not in the bag at all")
        published = round(last / PERIOD_NS) - min(k) + 1
        recorded = len([x for x in k if x <= round(last / PERIOD_NS)])
        missing += published - recorded
        print(f"{t}: published {published}, recorded {recorded}")
    for n, share in cpu.items():
        print(f"cpu_{n}_pct: {100 * share:.0f}")
    print(f"cpu_suite_cores: {sum(cpu.values()):.2f}")
    print(f"recorder_dropped: {rec_dropped}")
    print(f"seconds_compared: {len(stamps[TOPICS[0]]) * PERIOD_NS * 1e-9:.0f}")
    print(f"dropped: {missing}")


if __name__ == "__main__":
    main()
