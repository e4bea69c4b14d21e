#!/usr/bin/env python3
"""Recording the whole crane suite at 500 Hz.

Starts plant, estimator, controller and recorder as processes (DDS on loopback, own domain; plant and
controller at the crane suite's SCHED_FIFO priority unless `--normal-scheduler`) for
``--seconds`` (default 600), then stops the plant first, then the others, and reads the bag back.
What was published is counted exactly: the plant runs on the simulated clock (in real time), so every
sample's stamp is a whole multiple of the 2 ms period - a sequence number - and its final
/diagnostics (in the bag) name the last sample it sent (or, where they are missing, the newest stamp
in the bag bounds it). Every topic of the plant (its sensor and
truth topics: nine at 500 Hz, the bulk of the suite's traffic) must be in the bag without a gap from
the first sample its subscription got to that last one; no slack. (The estimator publishes only the
samples it steps, so a gap in its outputs is its own, counted as ``missed`` in its diagnostics.)
Prints per topic published and recorded, the recorder's own counts (``recorder_dropped``: its
writer's queue full; ``recorder_lost``: what DDS lost before the recorder took it, from the writers'
sequence numbers - the two together should account for what is missing), the CPU share of every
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
    ap.add_argument("--reader-depth", type=int, default=None, help="the recorder's reader_depth (default: its own)")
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
    depth = [] if args.reader_depth is None else [f"reader_depth:={args.reader_depth}"]
    procs["recorder"] = node("hydrodamp_bags.recorder_node", f"output:={bag}", rt["recorder"], sim, *depth)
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
    rec_dropped, rec_lost = 0, {}
    for topic, t_ns, m in read_messages(bag, [*checked, "/diagnostics"]):
        if topic == "/diagnostics":
            for st in m.status:
                vals = {kv.key: kv.value for kv in st.values}
                if st.name.startswith("hydrodamp_plant"):
                    last = int(vals["last_sample_stamp_ns"])
                elif st.name == "hydrodamp_recorder":
                    rec_dropped = int(vals["dropped"])
                    rec_lost = {t: int(n) for t, _, n in (x.rpartition(": ") for x in vals["lost_topics"].split(", ") if x)}
        elif topic == "/hydrodamp/sim/supply_power":
            stamps[topic].append(round(m.data[0] * 1e9))
        else:
            stamps[topic].append(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec)
    samples = {t: {round(x / PERIOD_NS) for x in stamps[t]} for t in checked}
    for t, k in samples.items():
        if not k:
            raise SystemExit(f"{t}: not in the bag at all")
    # the last sample sent: the plant's final word, or (a plant starved of its executor thread under
    # load has published no diagnostics for the last seconds: measured) the newest stamp in the bag
    end = max([max(k) for k in samples.values()] + ([round(last / PERIOD_NS)] if last is not None else []))
    missing = 0
    for t, k in samples.items():
        published, recorded = end - min(k) + 1, len(k)
        missing += published - recorded
        print(f"{t}: published {published}, recorded {recorded}, the recorder says lost {rec_lost.get(t, 0)}")
    for n, share in cpu.items():
        print(f"cpu_{n}_pct: {100 * share:.0f}")
    print(f"cpu_suite_cores: {sum(cpu.values()):.2f}")
    print(f"recorder_dropped: {rec_dropped}")
    print(f"recorder_lost: {sum(rec_lost.get(t, 0) for t in checked)}")
    print(f"recorder_lost_all_topics: {sum(rec_lost.values())}")
    print(f"plant_final_diagnostics_in_bag: {int(last is not None and round(last / PERIOD_NS) >= end)}")
    print(f"seconds_compared: {len(stamps[TOPICS[0]]) * PERIOD_NS * 1e-9:.0f}")
    print(f"dropped: {missing}")


if __name__ == "__main__":
    main()
