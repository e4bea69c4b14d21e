"""The main job (``make demo``): the suite on the simulated machines, open loop against damped.

The conditions: the crane's test conditions of seed 7.4 - the outer-boom raise step from psi_min,
the sudden stop after a raise (test condition 2), the raise with the telescopic boom extended - and
the excavator's stop after a lowering with its rated load. For each condition and controller mode
(``open_loop``; ``damping`` with the shipped gain schedule) the whole suite runs as separate
processes - plant, estimator, controller, recorder and the operator playing the condition's lever
profile - and is recorded to its own bag. The table (J_psi of seed 6.41 over the condition's
segment - the motion for a raise, the settling for a stop -, the tip vibration of Eq. 9.3,
overshoot, settling time, energy from the supply, and the reduction per condition) and the PNG are
then computed from the bags by :mod:`report`, not from memory.

The graph runs in **lockstep** (the plant's ``lockstep``: it advances a sample only once the
controller's command and the estimator's output for the previous one have arrived, on ``/clock``,
as software-in-the-loop simulators do), so what the controller computes does not depend on how
busy the machine is; ``--real-time`` runs the graph on the wall clock instead, as on a machine.

    hydrodamp demo --out out/demo [--force] [--real-time] [--conditions raise_step ...]

Exit code: 0 done; 1 a node failed or the run was interrupted; 2 bad input (OUT holds a previous run
and --force was not given).
"""
from __future__ import annotations

import io
import math
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from hydrodamp_common import cli
from hydrodamp_common.config_files import config_dir
from hydrodamp_common.dds import loopback_default
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_common.topics import ESTIMATOR_JOINT_STATES
from hydrodamp_controller.performance import stop_fails

from .report import Segment, read_bag, segment_figures, segments
from .suite import NodeSpec, Suite


@dataclass(frozen=True)
class Condition:
    name: str
    profile: str          # in config/cycles.yaml
    machine: str          # description in config/
    schedule: str         # the shipped gain schedule
    section: str          # the section whose motion the condition is about
    segment: str          # 'motion' (the raise) or 'stop' (the settling after the release)


CONDITIONS = [Condition("raise_step", "seed_7_3_raise_step", "crane", "gain_schedule_crane", "outer_boom", "motion"),
              Condition("stop_after_raise", "seed_7_4_stop_after_raise", "crane", "gain_schedule_crane", "outer_boom",
                        "stop"),
              Condition("raise_telescope_extended", "seed_7_4_raise_telescope_extended", "crane_telescope_extended",
                        "gain_schedule_crane", "outer_boom", "motion"),
              Condition("excavator_stop_after_lower", "excavator_stop_after_lower", "excavator",
                        "gain_schedule_excavator", "boom", "stop")]
MODES = ("open_loop", "damping")
LOOP_PRIORITY = 50


def episode_specs(c: Condition, mode: str, bag: Path, initial_deg: list[float], load: float,
                  lockstep: bool) -> list[NodeSpec]:
    sim = {"use_sim_time": True} if lockstep else {}
    plant = {"machine": c.machine, "initial_deg": initial_deg, "load_kg": load}
    if lockstep:
        plant.update(clock="sim", lockstep=True, lockstep_estimator=True)
    else:
        plant["realtime_priority"] = LOOP_PRIORITY      # the machine and the loop at SCHED_FIFO, as on a machine PC
    controller = {"machine": c.machine, "schedule": c.schedule, "mode": mode, **sim}
    if not lockstep:
        # 0.3 s staleness: five 500 Hz Python processes share two cores here
        controller.update(input_timeout_s=0.3, realtime_priority=LOOP_PRIORITY)
    return [
        NodeSpec("plant", "hydrodamp_plant.plant_node", plant),
        NodeSpec("estimator", "hydrodamp_estimator.estimator_node", {"machine": c.machine, **sim}),
        NodeSpec("controller", "hydrodamp_controller.controller_node", controller),
        NodeSpec("recorder", "hydrodamp_bags.recorder_node", {"output": str(bag), **sim}),
        # starts once the controller and the recorder listen to the lever and the estimator's output
        # flows (so the simulator runs too): the controller needs its load and angle before the
        # step, or the episode starts in fallback (seen: the estimator took 5 s to come up)
        NodeSpec("operator", "hydrodamp_plant.operator_node",
                 {"machine": c.machine, "profile": c.profile, "min_subscribers": 2, "start_delay_s": 3.0,
                  "wait_for_topic": ESTIMATOR_JOINT_STATES.pattern, **sim}),
    ]


def warm_up(machines: list[str]) -> None:
    """Compile and cache the cores' numba functions once, in this process, before any node starts:
    on a fresh clone the first plant and estimator processes would otherwise spend seconds compiling
    while the operator already plays the lever."""
    import numpy as np

    from hydrodamp_controller.controller import DampingController
    from hydrodamp_controller.gain_schedule import load_schedule
    from hydrodamp_estimator.h9 import H9Estimator
    from hydrodamp_plant.simulator import Simulator
    for name in dict.fromkeys(machines):
        m = load_machine(config_dir() / f"{name}.yaml")
        sim = Simulator(m)
        h9 = H9Estimator(m, 0.002)
        for _ in range(3):
            sim.step(np.zeros(len(m.sections)), 0.002)
            rd = sim.read_sensors()
            h9.step(rd.p_wr, rd.p_wl, np.zeros(len(m.sections)))
    for c in CONDITIONS:
        if c.machine in machines:
            m = load_machine(config_dir() / f"{c.machine}.yaml")
            DampingController.for_machine(m, 0.002, load_schedule(config_dir() / f"{c.schedule}.yaml", m.section_names))


def run_episode(specs: list[NodeSpec], timeout: float, log) -> int:
    suite = Suite(specs, grace=10.0, out=log)
    suite.start()
    op = suite.procs["operator"]
    end = time.monotonic() + timeout
    rc = None
    while time.monotonic() < end:
        rc = op.poll()
        dead = [n for n, p in suite.procs.items() if n != "operator" and p.poll() is not None]
        if rc is not None or dead:
            break
        time.sleep(0.1)
    time.sleep(0.5)                       # the last messages reach the recorder
    suite.stop_all()
    others = [p.returncode for n, p in suite.procs.items() if n != "operator"]
    if rc is None:
        return 1
    return rc or max(others, key=abs, default=0)


def condition_figures(c: Condition, bag: Path) -> dict:
    """The figures of the condition's segment of one bag: the first motion, or the settling after
    its release to the end of the bag."""
    machine = load_machine(config_dir() / f"{c.machine}.yaml")
    sig = read_bag(bag, machine, c.section)
    segs = segments(sig)
    motion = next(s for s in segs if s.kind == "motion")
    end = float(sig.angle.t[-1]) if sig.angle is not None else motion.t1 + 3.0
    seg = motion if c.segment == "motion" else Segment("stop", motion.t1, end, motion.direction)
    f = segment_figures(sig, seg)
    f["commands"] = sig.commands
    return f


def table(results: dict[str, dict[str, dict]]) -> str:
    """Per condition and mode the figures, then the reduction damped against open loop."""
    keys = [("J_psi", "J_psi deg s"), ("accel_vibration_m_s", "tip vibration m/s"), ("overshoot_deg", "overshoot deg"),
            ("settling_s", "settling s"), ("energy_kJ", "energy kJ"), ("final_deg", "final angle deg"),
            ("drift_deg", "drift after the stop deg")]
    positions = ("final_deg", "drift_deg")
    rows = ["| condition | mode | " + " | ".join(h for _, h in keys) + " |", "|---|---|" + "---|" * len(keys)]
    red_rows = ["| condition | " + " | ".join(h.rsplit(" ", 1)[0] for k, h in keys if k not in positions)
                + " | final angle, damped - open loop | drift after the stop, damped (open loop) | verdict |",
                "|---|" + "---|" * (len(keys) + 1)]
    for cond, modes in results.items():
        for mode, f in modes.items():
            rows.append(f"| {cond} | {mode} | " + " | ".join("-" if math.isnan(f.get(k, math.nan)) else f"{f[k]:.3g}"
                                                             for k, _ in keys) + " |")
        if set(modes) == set(MODES):
            ol, dm = modes["open_loop"], modes["damping"]
            cells = []
            for k, _ in keys:
                if k in positions:
                    continue
                a, b = ol.get(k, math.nan), dm.get(k, math.nan)
                cells.append("-" if not a or math.isnan(a) or math.isnan(b) else f"{100 * (1 - b / a):+.0f} %")
            fd = dm.get("final_deg", math.nan) - ol.get("final_deg", math.nan)
            da, dd = ol.get("drift_deg", math.nan), dm.get("drift_deg", math.nan)
            drift = "-" if math.isnan(dd) else f"{dd:+.3f} ({da:+.3f}) deg"
            fails = (stop_fails(dd, da, fd, dm.get("from_release_deg", math.nan), ol.get("from_release_deg", math.nan))
                     if not math.isnan(dd) else "")
            red_rows.append(f"| {cond} | " + " | ".join(cells) + f" | {fd:+.2f} deg | {drift} | "
                            + (f"fails: {fails}" if fails else "ok") + " |")
    return ("\n".join(rows) + "\n\nReduction, damped against open loop (positive = better):\n\n" + "\n".join(red_rows))


def plot(results_bags: dict[str, dict[str, Path]], path: Path) -> None:
    """Per condition: the condition's angle and tip acceleration, open loop against damped."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    conds = [c for c in CONDITIONS if c.name in results_bags]
    fig, axes = plt.subplots(len(conds), 2, figsize=(13, 3.2 * len(conds)), squeeze=False)
    for row, c in zip(axes, conds):
        machine = load_machine(config_dir() / f"{c.machine}.yaml")
        for mode, bag in results_bags[c.name].items():
            sig = read_bag(bag, machine, c.section)
            motion = next(s for s in segments(sig) if s.kind == "motion")
            t0 = motion.t0
            label = "damped" if mode == "damping" else "open loop"
            if sig.angle is not None:
                row[0].plot(sig.angle.t - t0, sig.angle.v, lw=0.9, label=label)
            if sig.accel is not None:
                row[1].plot(sig.accel.t - t0, sig.accel.v - np.median(sig.accel.v), lw=0.6, label=label)
        row[0].set_title(f"{c.name} ({c.machine}): {c.section} angle", fontsize=9)
        row[0].set_ylabel("deg")
        row[1].set_title(f"{c.name}: tip acceleration about its median", fontsize=9)
        row[1].set_ylabel("m/s^2")
        for ax in row:
            ax.grid(alpha=0.3)
            ax.legend(loc="best", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time from the lever step, s")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp demo", __doc__)
    ap.add_argument("--out", default="out/demo", help="directory of the bags, logs, table and plot")
    ap.add_argument("--conditions", nargs="+", default=[c.name for c in CONDITIONS], choices=[c.name for c in CONDITIONS],
                    help="the test conditions to run")
    ap.add_argument("--real-time", action="store_true", help="run the graph on the wall clock, not in lockstep")
    ap.add_argument("--force", action="store_true", help="replace the bags of a previous run in OUT")
    a = ap.parse_args(argv)
    return cli.run("hydrodamp demo", lambda: run(a), a.debug)


def run(a) -> int:
    """Every chosen condition open loop and damped as the whole suite, then the table and PNG."""
    loopback_default()
    out = Path(a.out)
    bags = out / "bags"
    cli.refuse_existing(bags, a.force, "out")
    if bags.exists():
        shutil.rmtree(bags)
    bags.mkdir(parents=True)
    profiles = load_profiles(config_dir() / "cycles.yaml")
    chosen = [c for c in CONDITIONS if c.name in a.conditions]
    print("compiling the cores (cached for the nodes) ...", file=sys.stderr, flush=True)
    warm_up([c.machine for c in chosen])
    total, done, t0 = len(chosen) * len(MODES), 0, time.monotonic()
    results: dict[str, dict[str, dict]] = {}
    bag_paths: dict[str, dict[str, Path]] = {}
    for c in chosen:
        prof = profiles[c.profile]
        names = load_machine(config_dir() / f"{c.machine}.yaml").section_names
        init = [math.degrees(prof.initial_angles[s]) if s in prof.initial_angles else math.nan for s in names]
        load = prof.load if prof.load is not None else 0.0
        for mode in MODES:
            name = f"{c.name}_{mode}"
            log = io.StringIO()
            print(f"[{done + 1}/{total}] {name}: running the suite ({prof.duration:g} s profile"
                  f"{', real time' if a.real_time else ', lockstep'}) ...", file=sys.stderr, flush=True)
            rc = run_episode(episode_specs(c, mode, bags / name, init, load, not a.real_time), 4 * prof.duration + 90.0, log)
            (out / f"{name}.log").write_text(log.getvalue())
            if rc != 0:
                print(f"{name}: the suite failed (exit {rc}); its log: {out / (name + '.log')}", file=sys.stderr)
                return 1
            results.setdefault(c.name, {})[mode] = condition_figures(c, bags / name)
            bag_paths.setdefault(c.name, {})[mode] = bags / name
            done += 1
            el = time.monotonic() - t0
            print(f"[{done}/{total}] {name}: done, {results[c.name][mode]['commands']} valve commands recorded; "
                  f"eta {el / done * (total - done):.0f} s", file=sys.stderr, flush=True)
    text = table(results)
    (out / "table.md").write_text(text + "\n")
    plot(bag_paths, out / "conditions.png")
    print(text)
    print(f"\nbags in {bags}; table {out / 'table.md'}; plot {out / 'conditions.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
