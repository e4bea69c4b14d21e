"""The main job (`make demo`): the seed's crane test conditions of 7.4, open loop against damped.

For each condition (the outer-boom raise step from psi_min; the sudden stop after a raise; the raise
with the telescopic boom extended) and each controller mode (open_loop, damping with the shipped gain
schedule), the whole suite runs as separate processes - plant, estimator, controller, recorder and the
operator playing the condition's lever profile - and is recorded to its own bag. The table (J_psi,
overshoot, settling time, energy from the supply, and the reduction per condition) and the PNG are
then computed from the bags by :mod:`report`, not from memory.

    hydrodamp demo --out out/demo [--force]

Exit code: 0 done; 1 a node failed or the run was interrupted; 2 bad input (OUT holds a previous run
and --force was not given).
"""
from __future__ import annotations

import io
import math
import shutil
import sys
import time
from pathlib import Path

from hydrodamp_common import cli
from hydrodamp_common.config_files import config_dir
from hydrodamp_common.dds import loopback_default
from hydrodamp_common.operator_profile import load_profiles

from .report import read_episode, write
from .suite import NodeSpec, Suite

CONDITIONS = [("raise_step", "seed_7_3_raise_step", "crane"),
              ("stop_after_raise", "seed_7_4_stop_after_raise", "crane"),
              ("raise_telescope_extended", "seed_7_4_raise_telescope_extended", "crane_telescope_extended")]
MODES = ("open_loop", "damping")
LOOP_PRIORITY = 50


def episode_specs(machine: str, profile: str, mode: str, bag: Path, initial_deg: list[float]) -> list[NodeSpec]:
    return [
        # the machine and the control loop at SCHED_FIFO, as in config/suite_crane.yaml
        NodeSpec("plant", "hydrodamp_plant.plant_node", {"machine": machine, "initial_deg": initial_deg, "load_kg": 0.0,
                                                         "realtime_priority": LOOP_PRIORITY}),
        NodeSpec("estimator", "hydrodamp_estimator.estimator_node", {"machine": machine}),
        # 0.3 s staleness: five 500 Hz Python processes share two cores here (README, benchmarks)
        NodeSpec("controller", "hydrodamp_controller.controller_node",
                 {"machine": machine, "mode": mode, "input_timeout_s": 0.3, "realtime_priority": LOOP_PRIORITY}),
        NodeSpec("recorder", "hydrodamp_bringup.recorder_node", {"output": str(bag)}),
        # starts once the controller and the recorder listen to the lever and the estimator's output
        # flows (so the simulator runs too): the controller needs its load and angle before the
        # step, or the episode starts in fallback (seen: the estimator took 5 s to come up)
        NodeSpec("operator", "hydrodamp_plant.operator_node",
                 {"machine": machine, "profile": profile, "min_subscribers": 2, "start_delay_s": 3.0,
                  "wait_for_topic": "/hydrodamp/estimator/joint_states"}),
    ]


def warm_up() -> None:
    """Compile and cache the cores' numba functions once, in this process, before any node starts:
    on a fresh clone the first plant and estimator processes would otherwise spend seconds compiling
    while the operator already plays the lever."""
    import numpy as np

    from hydrodamp_common.description import load_machine
    from hydrodamp_estimator.h9 import H9Estimator
    from hydrodamp_plant.simulator import Simulator
    m = load_machine(config_dir() / "crane.yaml")
    sim = Simulator(m)
    h9 = H9Estimator(m, 0.002)
    for _ in range(3):
        sim.step(np.zeros(len(m.sections)), 0.002)
        rd = sim.read_sensors()
        h9.step(rd.p_wr, rd.p_wl, np.zeros(len(m.sections)))
    from hydrodamp_controller.controller import DampingController
    from hydrodamp_controller.gain_schedule import load_schedule
    DampingController(m.section_names, 0.002, load_schedule(config_dir() / "gain_schedule_crane.yaml", m.section_names))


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


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp demo", __doc__)
    ap.add_argument("--out", default="out/demo", help="directory of the bags, logs, table and plot")
    ap.add_argument("--conditions", nargs="+", default=[c[0] for c in CONDITIONS], choices=[c[0] for c in CONDITIONS],
                    help="the test conditions to run")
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
    print("compiling the cores (cached for the nodes) ...", file=sys.stderr, flush=True)
    warm_up()
    chosen = [c for c in CONDITIONS if c[0] in a.conditions]
    total, done, t0 = len(chosen) * len(MODES), 0, time.monotonic()
    episodes = []
    for cond, profile, machine in chosen:
        prof = profiles[profile]
        init = [math.degrees(prof.initial_angles.get(s, 0.0)) for s in ("main_boom", "outer_boom")]
        for mode in MODES:
            name = f"{cond}_{mode}"
            log = io.StringIO()
            print(f"[{done + 1}/{total}] {name}: running the suite ({prof.duration:g} s profile) ...",
                  file=sys.stderr, flush=True)
            rc = run_episode(episode_specs(machine, profile, mode, bags / name, init), prof.duration + 60.0, log)
            (out / f"{name}.log").write_text(log.getvalue())
            if rc != 0:
                print(f"{name}: the suite failed (exit {rc}); its log: {out / (name + '.log')}", file=sys.stderr)
                return 1
            episodes.append(read_episode(bags / name))
            done += 1
            el = time.monotonic() - t0
            print(f"[{done}/{total}] {name}: done, {episodes[-1].commands} valve commands recorded; "
                  f"eta {el / done * (total - done):.0f} s", file=sys.stderr, flush=True)
    print(write(episodes, out, "conditions.png"))
    print(f"\nbags in {bags}; table {out / 'table.md'}; plot {out / 'conditions.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
