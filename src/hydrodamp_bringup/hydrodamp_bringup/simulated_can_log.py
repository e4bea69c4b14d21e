"""Write a CAN log of the simulated crane running a test cycle, as the real bus would carry it.

Every 2 ms sample becomes the DBC's frames (workport, supply and tank pressures, the levers, the tip
accelerometer, the boom angles) stamped with the sample time; the log's format follows the file
suffix (python-can: .blf, .asc, .log). The bridge's tests replay it (``replay_log``) and check that
the estimator reaches the same load as on the simulator itself.

    python -m hydrodamp_bringup.simulated_can_log --cycle seed_7_5_cycle_2 --load-kg 1000 --out cycle2.blf
"""
from __future__ import annotations

import math
from pathlib import Path

import can

from hydrodamp_can_bridge.can_mapping import load_mapping
from hydrodamp_common import cli
from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_plant.simulator import Simulator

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
    ap = cli.parser("simulated_can_log", __doc__ + "\n" + cli.EXIT_CODES)
    ap.add_argument("--cycle", default="seed_7_5_cycle_2", help="operator profile of config/cycles.yaml")
    ap.add_argument("--load-kg", type=float, default=1000.0, help="tip load, kg")
    ap.add_argument("--seed", type=int, default=3, help="sensor noise seed")
    ap.add_argument("--out", required=True, help="log file to write (.blf, .asc or .log); must not exist")
    ap.add_argument("--force", action="store_true", help="replace an existing --out")
    a = ap.parse_args(argv)

    def body() -> int:
        out = cli.refuse_existing(a.out, a.force, "out")
        n = write_log(out, a.cycle, a.load_kg, a.seed)
        print(f"wrote {n} frames to {out}")
        return 0
    return cli.run("simulated_can_log", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
