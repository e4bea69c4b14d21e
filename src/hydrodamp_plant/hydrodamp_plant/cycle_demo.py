"""The seed 7.1 test cycle on the open-loop simulated crane, as ROS 2 nodes (plant and operator).

Starts the plant node (open loop: the operator's lever drives the valve) and the operator node
playing ``seed_7_1`` as separate processes, records what the plant publishes, and prints per load
the peak-to-peak of the outer-boom angle oscillation after each sudden stop and the energy drawn
from the supply over the cycle, with a PNG of angle, workport pressure and supply power.
Everything is computed from the received messages, not from the simulator's memory. (The suite's
main job, open loop against damped with every node, is ``hydrodamp demo``.)

    python -m hydrodamp_plant.cycle_demo --out out/cycle_demo

Exit code: 0 done; 1 a node did not start or the run was interrupted; 2 bad input (an existing table).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

from hydrodamp_common import cli
from hydrodamp_common.config_files import config_dir
from hydrodamp_common.dds import loopback_default
from hydrodamp_common.errors import SuiteError
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_common.topics import OPERATOR_JOY, PRESSURE_RAISE, SIM_JOINT_STATES, SIM_SUPPLY_POWER

from .cycle_metrics import next_step_times, oscillation_after


def _start(args: list[str], log: Path) -> subprocess.Popen:
    return subprocess.Popen(args, stdout=log.open("wb"), stderr=subprocess.STDOUT, start_new_session=True)


def _stop(p: subprocess.Popen) -> None:
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGINT)
        try:
            p.wait(5)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


class Recorder:
    """Subscribes to the plant's truth, pressure, supply-power and the operator's lever."""

    def __init__(self, node):
        from sensor_msgs.msg import FluidPressure, JointState, Joy
        from std_msgs.msg import Float64MultiArray
        self.lock = threading.Lock()
        self.truth, self.p_wr, self.power, self.joy = [], [], [], []
        st = self._stamp
        node.create_subscription(JointState, SIM_JOINT_STATES.pattern,
                                 lambda m: self._add(self.truth, (st(m), m.position[1])), 2000)
        node.create_subscription(FluidPressure, PRESSURE_RAISE.name(section="outer_boom"),
                                 lambda m: self._add(self.p_wr, (st(m), m.fluid_pressure)), 2000)
        node.create_subscription(Float64MultiArray, SIM_SUPPLY_POWER.pattern,
                                 lambda m: self._add(self.power, tuple(m.data[:3])), 2000)
        node.create_subscription(Joy, OPERATOR_JOY.pattern,
                                 lambda m: self._add(self.joy, (st(m), m.axes[1])), 2000)

    @staticmethod
    def _stamp(m) -> float:
        return m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec

    def _add(self, lst, row) -> None:
        with self.lock:
            lst.append(row)

    def arrays(self):
        with self.lock:
            return tuple(np.array(x, float) for x in (self.truth, self.p_wr, self.power, self.joy))

    def clear(self) -> None:
        with self.lock:
            for x in (self.truth, self.p_wr, self.power, self.joy):
                x.clear()


def run_cycle(rec: Recorder, load: float, out: Path, profile: str) -> dict:
    py = sys.executable
    plant = _start([py, "-m", "hydrodamp_plant.plant_node", "--ros-args", "-p", "operator_passthrough:=true",
                    "-p", f"load_kg:={load}"], out / f"plant_{int(load)}kg.log")
    op = None
    try:
        deadline = time.monotonic() + 60
        while not rec.arrays()[0].size:
            if plant.poll() is not None or time.monotonic() > deadline:
                raise SuiteError(f"plant node did not start: see {out}/plant_{int(load)}kg.log")
            time.sleep(0.1)
        rec.clear()
        op = _start([py, "-m", "hydrodamp_plant.operator_node", "--ros-args", "-p", f"profile:={profile}",
                     "-p", "start_delay_s:=1.0", "-p", "min_subscribers:=2"], out / f"operator_{int(load)}kg.log")
        t0, last = time.monotonic(), -10.0
        tty = sys.stdout.isatty()
        while op.poll() is None:
            el = time.monotonic() - t0
            if tty or el - last >= 4.0:
                print(f"{chr(13) if tty else ''}  load {load:6.0f} kg: cycle running {el:5.1f} s",
                      end="" if tty else "\n", flush=True)
                last = el
            time.sleep(0.5)
        time.sleep(0.5)
        if tty:
            print()
    finally:
        if op is not None:
            _stop(op)
        _stop(plant)
    truth, p_wr, power, joy = rec.arrays()
    # the sudden stops: where the recorded lever returns to zero
    lever = joy[:, 1]
    stops = joy[1:, 0][(np.abs(lever[:-1]) > 0.5) & (np.abs(lever[1:]) < 1e-6)]
    t_start = joy[np.argmax(np.abs(lever) > 0.5), 0] if np.any(np.abs(lever) > 0.5) else truth[0, 0]
    nxt = next_step_times(joy[:, 0], lever, stops)
    osc = [oscillation_after(truth[:, 0], truth[:, 1], float(ts), t_next=tn) for ts, tn in zip(stops, nxt)]
    # cycle energy: from the first lever step to the end of the profile (the operator's t = 0 is
    # one profile lead-in before the first step)
    prof = load_profiles(config_dir() / "cycles.yaml")[profile]
    lead = min(float(bp[np.argmax(np.abs(bp[:, 1]) > 0.5), 0]) for bp in prof.commands.values())
    window = (power[:, 0] >= t_start) & (power[:, 0] <= t_start - lead + prof.duration)
    energy = float(np.ptp(power[window, 2])) if window.sum() > 1 else float("nan")
    return {"load": load, "truth": truth, "p_wr": p_wr, "power": power, "stops": stops, "t_start": t_start,
            "osc": osc, "energy": energy}


def report(runs: list[dict], out: Path) -> str:
    lines = ["| load [kg] | p-p psi after stop at end stop [deg] | p-p psi after stop after raise [deg] | "
             "oscillation after raise [Hz] | energy from supply, first step to end [kJ] |",
             "|---|---|---|---|---|"]
    for r in runs:
        osc = r["osc"] + [None] * (2 - len(r["osc"]))
        pp = [f"{o.peak_to_peak_deg:.2f}" if o else "-" for o in osc[:2]]
        f = f"{osc[1].frequency_hz:.2f}" if osc[1] else "-"
        lines.append(f"| {r['load']:.0f} | {pp[0]} | {pp[1]} | {f} | {r['energy'] / 1e3:.1f} |")
    text = "\n".join(lines)
    (out / "table.md").write_text(text + "\n")
    return text


def plot(runs: list[dict], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    for r in runs:
        t0 = r["t_start"]
        lbl = f"{r['load']:.0f} kg"
        ax[0].plot(r["truth"][:, 0] - t0, np.degrees(r["truth"][:, 1]), label=lbl)
        ax[1].plot(r["p_wr"][:, 0] - t0, r["p_wr"][:, 1] / 1e5, label=lbl, lw=0.8)
        pw = r["power"]
        if len(pw):
            ax[2].plot(pw[:, 0] - t0, pw[:, 1] / 1e3, label=lbl, lw=0.8)
        for ts in r["stops"]:
            ax[0].axvline(ts - t0, color="grey", ls=":", lw=0.8)
    ax[0].set_ylabel("outer boom psi [deg]")
    ax[1].set_ylabel("raise workport p_WR [bar]")
    ax[2].set_ylabel("supply power [kW]")
    ax[2].set_xlabel("time from first lever step [s]")
    ax[0].set_title("Seed 7.1 cycle on the simulated crane, open loop (plant node)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("cycle_demo", __doc__)
    ap.add_argument("--out", default="out/cycle_demo", help="folder for logs, table and plot")
    ap.add_argument("--loads-kg", default="0,1000", help="comma-separated loads in kg")
    ap.add_argument("--profile", default="seed_7_1", help="operator profile of config/cycles.yaml")
    ap.add_argument("--force", action="store_true", help="replace an existing OUT/table.md")
    a = ap.parse_args(argv)
    return cli.run("cycle_demo", lambda: run(a), a.debug)


def run(a) -> int:
    """The cycle at every load of ``main``'s arguments: table and PNG in OUT."""
    out = Path(a.out)
    cli.refuse_existing(out / "table.md", a.force, "out")
    out.mkdir(parents=True, exist_ok=True)
    # the loopback rule, and a domain of its own unless the caller chose one; rclpy is imported only
    # once the arguments are parsed (function-level)
    loopback_default()
    os.environ.setdefault("ROS_DOMAIN_ID", "77")
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    rclpy.init()
    node = Node("hydrodamp_demo")
    rec = Recorder(node)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    stop = threading.Event()

    def spin_until_stopped():
        while not stop.is_set():
            ex.spin_once(timeout_sec=0.05)

    spin = threading.Thread(target=spin_until_stopped, daemon=True)
    spin.start()
    print(f"hydrodamp demo: seed 7.1 cycle on the simulated crane (ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}, "
          f"DDS on loopback)")
    try:
        runs = [run_cycle(rec, float(load), out, a.profile) for load in a.loads_kg.split(",")]
    finally:
        stop.set()              # the spin thread ends before the executor and the node are destroyed
        spin.join(2.0)
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    print(report(runs, out))
    plot(runs, out / "cycle_7_1.png")
    print(f"plot: {out / 'cycle_7_1.png'}   table: {out / 'table.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
