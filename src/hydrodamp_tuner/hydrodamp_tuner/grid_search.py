"""Coarse grid search of P*, D* on the simulated crane, in-process: what a gain can do at one point.

For each load: the open-loop run of the profile gives psi_D (seed 6.41); every (P*, D*) of the grid
runs in closed loop (``closed_loop``) and is scored by J_psi, the final angle and the raise time.
The best gains that keep the final angle within ``--final-tol-deg`` and the raise time within
``--slower`` go into a gain schedule over the load (``--write``); a table and a PNG show the result.
``--deadband`` and ``--hp-cutoff`` widen the grid over the compensator's dead band and high-pass.

Per load it also prints how much of the pump's delivery over the lever time reached the cylinder
in open loop, and, among the gains that cut J_psi by ``--target`` or more, the smallest loss of
final angle: at the full lever the valve is saturated on a constant-flow supply, so a correction can
only bleed flow to tank, and what it bleeds is travel lost (docs/controller.md).

    python -m hydrodamp_tuner.grid_search --loads-kg 0 1000 --out out/grid

Exit code: 0 every load has gains that meet the constraints; 1 one has none; 2 bad input.
"""
from __future__ import annotations

import itertools
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from hydrodamp_common import cli
from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_controller.gain_schedule import DIRECTIONS, GainSchedule, GainTable, constant_schedule
from hydrodamp_controller.performance import j_psi, raise_time, reference_fit
from hydrodamp_controller.supervisor import SupervisorConfig

from .closed_loop import run_closed_loop


@dataclass
class Result:
    load: float
    p: float
    d: float
    deadband: float | None
    hp: float
    j: float
    j_ratio: float
    final_diff_deg: float
    raise_ratio: float
    feasible: bool


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("grid_search", __doc__)
    ap.add_argument("--machine", default="crane", help="machine description: a name in config/ or a path")
    ap.add_argument("--profile", default="seed_7_3_raise_step", help="operator profile of config/cycles.yaml")
    ap.add_argument("--section", default="outer_boom", help="the section whose gains are searched")
    ap.add_argument("--lever", type=float, default=1.0, help="scale the profile's lever commands")
    ap.add_argument("--loads-kg", type=float, nargs="+", default=[0.0, 1000.0], help="tip loads, kg")
    ap.add_argument("--p", type=float, nargs="+", default=[-0.2, -0.1, -0.05, -0.02, 0.0, 0.02, 0.05],
                    help="P* values, normalised current per MPa")
    ap.add_argument("--d", type=float, nargs="+", default=[-0.003, -0.001, 0.0, 0.001, 0.003],
                    help="D* values, normalised current per MPa/s")
    ap.add_argument("--deadband", type=float, nargs="+", default=[None],
                    help="soft dead band of the high-passed feedback (MPa); the feedback's default if not given")
    ap.add_argument("--hp-cutoff-hz", type=float, nargs="+", default=[1.0], help="high-pass cutoff (Hz)")
    ap.add_argument("--target", type=float, default=0.7, help="J_psi / open loop to reach")
    ap.add_argument("--authority", type=float, default=0.3, help="largest |correction|, normalised current")
    ap.add_argument("--final-tol-deg", type=float, default=0.5, help="largest final-angle difference to open loop, deg")
    ap.add_argument("--slower", type=float, default=1.05, help="largest raise time ratio against open loop")
    ap.add_argument("--out", default="out/grid", help="directory of the table's PNG")
    ap.add_argument("--write", default="", help="write the schedule YAML here (must not exist)")
    ap.add_argument("--force", action="store_true", help="replace an existing --write file")
    args = ap.parse_args(argv)
    args.loads, args.hp_cutoff = args.loads_kg, args.hp_cutoff_hz
    if args.write and (args.deadband != [None] or len(args.hp_cutoff) > 1):
        ap.error("--write: a gain schedule holds one high-pass cutoff and the feedback's own dead band; "
                 "give one --hp-cutoff-hz and no --deadband")
    return cli.run("grid_search", lambda: search(args), args.debug)


def search(args) -> int:
    """The grid of ``main``'s arguments: table on stdout, PNG, and the schedule with ``--write``."""
    if args.write:
        cli.refuse_existing(args.write, args.force, "write")
    machine = load_machine(resolve_config(args.machine))
    prof = load_profiles(config_dir() / "cycles.yaml")[args.profile]
    prof = replace(prof, commands={k: np.column_stack([v[:, 0], v[:, 1] * args.lever]) for k, v in prof.commands.items()})
    names = machine.section_names
    k = names.index(args.section)
    t_step = float(next(row[0] for row in prof.commands[args.section] if row[1] != 0.0))
    sup = SupervisorConfig(authority=args.authority, recovery_hold_s=0.0, recovery_ramp_s=0.0)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results: list[Result] = []
    runs = {}
    shares = {}
    grid = [(p, d, db, hp) for p, d, db, hp in itertools.product(args.p, args.d, args.deadband, args.hp_cutoff)
            if (p, d) != (0.0, 0.0)]
    cyl = machine.sections[k].cylinder
    area = np.pi / 4 * cyl.bore ** 2
    release = next((float(r[0]) for r in prof.commands[args.section] if r[0] > t_step and r[1] == 0.0), prof.duration)
    total, done, t0 = len(grid) * len(args.loads), 0, time.monotonic()
    for load in args.loads:
        ol = run_closed_loop(machine, prof, None, load)
        psi_ol = np.degrees(ol.angles[:, k])
        ref = reference_fit(ol.time, psi_ol, t_step, prof.duration)
        j0, tr0 = j_psi(ol.time, psi_ol, ref), raise_time(ol.time, psi_ol, t_step)
        runs[(load, "open loop")] = psi_ol
        share = area * abs(ol.strokes[-1, k] - ol.strokes[0, k]) / (machine.supply.flow * (release - t_step))
        print(f"load {load:g} kg, open loop: the cylinder took {100 * share:.1f} % of the pump's delivery over the lever time",
              file=sys.stderr, flush=True)
        shares[load] = share
        for p, d, db, hp in grid:
            sched = constant_schedule(names, {args.section: {"raise": (p, 0.0, d), "lower": (p, 0.0, d)}}, hp_cutoff_hz=hp)
            cl = run_closed_loop(machine, prof, sched, load, supervisor=sup, deadband=db)
            psi = np.degrees(cl.angles[:, k])
            j, tr = j_psi(cl.time, psi, ref), raise_time(cl.time, psi, t_step)
            fd = psi[-1] - psi_ol[-1]
            ok = abs(fd) <= args.final_tol_deg and tr <= args.slower * tr0
            results.append(Result(load, p, d, db, hp, j, j / j0, fd, tr / tr0, ok))
            runs[(load, (p, d, db, hp))] = psi
            done += 1
            el = time.monotonic() - t0
            extra = ("" if db is None else f" dead band {db:g}") + ("" if len(args.hp_cutoff) == 1 else f" HP {hp:g} Hz")
            print(f"[{done}/{total}] load {load:g} kg P* {p:g} D* {d:g}{extra}: J/J_ol {j / j0:.2f}, final {fd:+.2f} deg, "
                  f"raise x{tr / tr0:.2f}{'' if ok else '  (violates a constraint)'}  eta {el / done * (total - done):.0f} s",
                  file=sys.stderr, flush=True)
    best = {}
    print("| load kg | P* | D* | dead band MPa | HP Hz | J_psi / open loop | final angle diff deg | raise time ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for load in args.loads:
        feas = [r for r in results if r.load == load and r.feasible]
        r = min(feas, key=lambda r: r.j) if feas else None
        best[load] = r
        if r is None:
            print(f"| {load:g} | - | - | | | no gain set meets the constraints | | |")
        else:
            db = "default" if r.deadband is None else f"{r.deadband:g}"
            print(f"| {load:g} | {r.p:g} | {r.d:g} | {db} | {r.hp:g} | {r.j_ratio:.2f} | {r.final_diff_deg:+.2f} | {r.raise_ratio:.3f} |")
    for load in args.loads:
        good = [r for r in results if r.load == load and r.j_ratio <= args.target]
        print(f"load_{load:g}kg_open_loop_delivery_to_cylinder_pct: {100 * shares[load]:.1f}")
        print(f"load_{load:g}kg_best_feasible_j_ratio: {best[load].j_ratio if best[load] else float('nan'):.3f}")
        loss = max((r.final_diff_deg for r in good), default=float("nan"))
        print(f"load_{load:g}kg_least_final_angle_loss_at_j_ratio_{args.target:g}_deg: {loss:+.2f}")
    _plot(out / "grid_search.png", runs, best, args, ol.time)
    if args.write:
        loads = sorted(args.loads)
        vals = np.array([[0.0, 0.0, 0.0] if best[m] is None else [best[m].p, 0.0, best[m].d] for m in loads])
        tables = {}
        for s in names:
            tv = vals if s == args.section else np.zeros_like(vals)
            tables[s] = {dn: GainTable(("load_kg",), [np.array(loads, float)], tv.copy()) for dn in DIRECTIONS}
        sched = GainSchedule("pressure", args.hp_cutoff[0], tables, machine.name)
        header = (f"# Written by hydrodamp_tuner.grid_search: profile {args.profile} x{args.lever:g}, "
                  f"section {args.section}, authority {args.authority:g}.\n")
        Path(args.write).write_text(header + sched.to_yaml())
        print(f"wrote {args.write}", file=sys.stderr)
    return 0 if all(best.values()) else 1


def _plot(path: Path, runs, best, args, t) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(args.loads), 1, figsize=(9, 3.2 * len(args.loads)), squeeze=False)
    for ax, load in zip(axes[:, 0], args.loads):
        ax.plot(t, runs[(load, "open loop")], label="open loop", color="0.4")
        r = best[load]
        if r is not None:
            ax.plot(t, runs[(load, (r.p, r.d, r.deadband, r.hp))], label=f"P*={r.p:g}, D*={r.d:g} (J x{r.j_ratio:.2f})")
        ax.set_title(f"{args.profile} x{args.lever:g}, load {load:g} kg")
        ax.set_ylabel(f"{args.section} angle, deg")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
    axes[-1, 0].set_xlabel("time, s")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
