"""Write a CAN log of the simulated crane running a test cycle, as the real bus would carry it.

Every 2 ms sample becomes the DBC's frames (workport, supply and tank pressures, the levers, the tip
accelerometer, the boom angles) stamped with the sample time; the log's format follows the file
suffix (python-can: .blf, .asc, .log). The bridge's tests replay it (``replay_log``) and check that
the estimator reaches the same load as on the simulator itself.

    python -m hydrodamp_can_bridge.simulated_log --cycle seed_7_5_cycle_2 --load 1000 --out cycle2.blf
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import can

from hydrodamp_plant.machine import config_dir, load_machine
from hydrodamp_plant.operator_profile import load_profiles
from hydrodamp_plant.simulator import Simulator

from .can_mapping import load_mapping

T0 = 1_800_000_000.0    # log start, epoch s (any fixed time keeps the file reproducible)


def frames_for(db, t: float, p_wr, p_wl, p_s, p_t, lever, acc, angles_deg) -> list[can.Message]:
    def msg(name, **v):
        m = db.get_message_by_name(name)
        full = {s.name: 0 for s in m.signals}
        full.update(v)
        return can.Message(timestamp=T0 + t, arbitration_id=m.frame_id, is_extended_id=True,
                           data=m.encode(full, strict=False))
    bar = lambda p: min(max(p / 1e5, 0.0), 500.0)  # noqa: E731 - the sensors' 0-500 bar
    return [msg("WorkportPressures_MainBoom", p_raise=bar(p_wr[0]), p_lower=bar(p_wl[0])),
            msg("WorkportPressures_OuterBoom", p_raise=bar(p_wr[1]), p_lower=bar(p_wl[1])),
            msg("SupplyTankPressure", p_supply=bar(p_s), p_tank=bar(p_t)),
            msg("OperatorLevers", lever_main_boom=float(lever[0]), lever_outer_boom=float(lever[1])),
            msg("TipAccelerometer", acc_along=float(acc[0]), acc_across=float(acc[1]), acc_normal=0.0),
            msg("BoomAngles", theta=angles_deg[0], psi=angles_deg[1])]


def write_log(out: Path, cycle: str, load: float, seed: int = 3, dt: float = 0.002) -> int:
    machine = load_machine(config_dir() / "crane.yaml")
    prof = load_profiles(config_dir() / "cycles.yaml")[cycle]
    db = load_mapping(config_dir() / "can_mapping_crane.yaml").db
    sim = Simulator(machine.with_load(load), seed=seed, noise=True, initial_angles=prof.initial_angles)
    n = 0
    with can.Logger(str(out)) as log:
        for i in range(int(round(prof.duration / dt))):
            lever = prof.command(i * dt, machine.section_names)
            sim.step(lever, dt)
            rd = sim.read_sensors()
            ang = [math.degrees(a) for a in sim.angles()]
            for m in frames_for(db, sim.time, rd.p_wr, rd.p_wl, rd.p_supply, rd.p_tank, lever, rd.accelerometers[0], ang):
                log.on_message_received(m)
                n += 1
    return n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycle", default="seed_7_5_cycle_2")
    ap.add_argument("--load", type=float, default=1000.0)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    n = write_log(Path(a.out), a.cycle, a.load, a.seed)
    print(f"wrote {n} frames to {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
