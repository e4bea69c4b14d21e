"""The crane's energy story: the four configurations of seed 7.4 (Fig. 54) on the Fig. 56 cycle.

Configurations (``hydrodamp_tuner.configurations``): 1 commercial counterbalance setting open loop,
2 the same damped (config/gain_schedule_crane.yaml), 3 energy-efficient setting (pilot ratio 10,
config/crane_energy_efficient.yaml) open loop, 4 the same damped by the schedule tuned for it
(config/gain_schedule_crane_energy_efficient.yaml, from config/tuning_crane_energy_efficient.yaml).
The cycle is config/cycles.yaml's ``seed_7_4_fig56_cycle`` (raise, hold, lower, hold with the rated
load; ``--cycle`` another with one commanded section, e.g. ``seed_7_4_main_boom_cycle``); the same
cycle is also run at the other ``--loads`` to show how the saving depends on the load.
The damped runs use the tuning plan's supervisor and latency, so they run the gains as tuned.

    python bench/crane_configurations.py [--loads 0,500,1000] [--out out/crane_configurations]

Prints per configuration (at the cycle's load) the energy drawn from the supply, the peak supply
power, the vibration (Eq. 9.3, tip accelerometer) of the lowering step and of the stops; the saving
at every load, and its bound (configuration 4 with a lowering that draws only the pump's standby:
the counterbalance setting and the controller act on the lowering, the loaded raise costs the same);
per load the saving on the lowering alone and the lowering's share of configuration 1's energy (how
the cycle's saving follows the load); the PNG of supply power over the cycle (like Fig. 56); last
line ``energy_saving_4_vs_1_pct`` at the cycle's load.
"""
from __future__ import annotations

import argparse
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_tuner.configurations import (
    CONFIGURATIONS,
    cycle_phases,
    plot_cycle,
    run_configuration,
)
from hydrodamp_tuner.plan import load_plan


def cycle_section(profile) -> str:
    """The section the cycle works (its one commanded section)."""
    if len(profile.commands) != 1:
        raise SystemExit(f"{profile.name}: a configuration cycle commands one section, not {sorted(profile.commands)}")
    return next(iter(profile.commands))


def _run(cfg, profile, load, plan_name):
    plan = load_plan(plan_name)
    return run_configuration(cfg, profile, cycle_section(profile), load, plan.supervisor, plan.delay_samples)


def saving(a: float, b: float) -> float:
    return 100.0 * (1.0 - b / a)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycle", default="seed_7_4_fig56_cycle")
    ap.add_argument("--loads", default="0,500,1000", help="kg, comma separated; the cycle's own load is always run")
    ap.add_argument("--plan", default="tuning_crane", help="plan whose supervisor and latency the damped runs use")
    ap.add_argument("--out", default="out/crane_configurations")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    profile = load_profiles(config_dir() / "cycles.yaml")[args.cycle]
    main_load = float(profile.load or 0.0)
    loads = sorted({main_load, *(float(x) for x in args.loads.split(",") if x.strip())})
    section = cycle_section(profile)
    phases = cycle_phases(profile, section)
    with ProcessPoolExecutor(args.jobs) as ex:
        futures = {(load, c.number): ex.submit(_run, c, profile, load, args.plan) for load in loads for c in CONFIGURATIONS}
        res = {k: f.result() for k, f in futures.items()}

    print(f"cycle {args.cycle}: " + ", ".join(f"{p.kind} {p.start:g}-{p.end:g} s" for p in phases))
    print("| load kg | configuration | energy kJ | " + " | ".join(f"{p.kind} kJ" for p in phases)
          + " | peak kW | lowering vibration | stop vibration | raise / lower travel deg |")
    print("|---" * (7 + len(phases)) + "|")
    for load in loads:
        for c in CONFIGURATIONS:
            f = res[(load, c.number)]
            print(f"| {load:.0f} | {c.number} {c.label} | {f.energy / 1e3:.1f} | "
                  + " | ".join(f"{e / 1e3:.2f}" for e in f.phase_energy)
                  + f" | {f.peak_power / 1e3:.1f} | {f.lowering_vibration:.2f} | {f.stop_vibration:.2f} | "
                  + " / ".join(f"{math.degrees(abs(d)):.1f}" for p, d in zip(phases, f.phase_travel) if p.kind != "hold") + " |")

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    png = out / "power_over_cycle.png"
    section_index = load_machine(resolve_config("crane")).section_names.index(section)
    plot_cycle(png, [res[(main_load, c.number)] for c in CONFIGURATIONS], section_index, phases,
               f"{args.cycle}, {main_load:.0f} kg: supply power (seed Fig. 56)")
    print(f"plot: {png}")

    lower = [i for i, p in enumerate(phases) if p.kind == "lower"]
    m = {n: res[(main_load, n)] for n in (1, 2, 3, 4)}
    for n, f in m.items():
        print(f"config{n}_energy_kj: {f.energy / 1e3:.2f}")
        print(f"config{n}_peak_power_kw: {f.peak_power / 1e3:.2f}")
        print(f"config{n}_lowering_vibration: {f.lowering_vibration:.3f}")
        print(f"config{n}_stop_vibration: {f.stop_vibration:.3f}")
    low1 = sum(m[1].phase_energy[i] for i in lower)
    low4 = sum(m[4].phase_energy[i] for i in lower)
    print(f"lowering_energy_saving_4_vs_1_pct: {saving(low1, low4):.1f}")
    # a damped lowering that travels less also draws less: the same per degree of travel
    per_deg = [sum(f.phase_energy[i] for i in lower) / sum(abs(f.phase_travel[i]) for i in lower) for f in (m[1], m[4])]
    print(f"lowering_travel_4_over_1: {sum(abs(m[4].phase_travel[i]) for i in lower) / sum(abs(m[1].phase_travel[i]) for i in lower):.3f}")
    print(f"lowering_energy_per_degree_saving_4_vs_1_pct: {saving(*per_deg):.1f}")
    print(f"energy_saving_3_vs_1_pct: {saving(m[1].energy, m[3].energy):.1f}")
    print(f"lowering_vibration_3_over_1: {m[3].lowering_vibration / m[1].lowering_vibration:.3f}")
    print(f"lowering_vibration_4_over_1: {m[4].lowering_vibration / m[1].lowering_vibration:.3f}")
    for load in loads:
        if load != main_load:
            print(f"energy_saving_4_vs_1_pct_{load:.0f}kg: {saving(res[(load, 1)].energy, res[(load, 4)].energy):.1f}")
    # why the cycle's saving follows the load as it does: the saving on the lowering alone (where the
    # setting and the controller act) and the lowering's share of what configuration 1 draws
    for load in loads:
        f1, f4 = res[(load, 1)], res[(load, 4)]
        low = [sum(f.phase_energy[i] for i in lower) for f in (f1, f4)]
        print(f"lowering_energy_saving_4_vs_1_pct_{load:.0f}kg: {saving(*low):.1f}")
        print(f"lowering_share_of_cycle_energy_config1_pct_{load:.0f}kg: {100.0 * low[0] / f1.energy:.1f}")
    # what the setting and the controller could save at most: they act on the lowering, so let
    # configuration 4's lowering draw nothing but the constant-flow pump's standby (the power of the
    # first hold, before any motion) and keep its other phases as measured
    for load in loads if phases[0].kind == "hold" else ():
        f1, f4 = res[(load, 1)], res[(load, 4)]
        standby = f4.phase_energy[0] / (phases[0].end - phases[0].start)
        floor = sum(e for i, e in enumerate(f4.phase_energy) if i not in lower) \
            + standby * sum(phases[i].end - phases[i].start for i in lower)
        print(f"energy_saving_bound_4_vs_1_pct_{load:.0f}kg: {saving(f1.energy, floor):.1f}")
    print(f"energy_saving_4_vs_1_pct: {saving(m[1].energy, m[4].energy):.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
