"""Case study 2: the wheel loader on rough ground, active ride control against passive (seed ch. 10).

35 km/h, half load (2250 kg), boom at 70 deg, a 20 s drive on config/wheel_loader.yaml's road
(``wheel_loader_drive`` of config/cycles.yaml), all in-process (plant and controller cores):

1. no ride control: the valve closed, the ride-control circuit's enabling valve off;
2. passive ride control, optimised for the least cab + bucket vibration on two grids, each grown
   past any edge its best lies on until the best is interior, the edge at its physical limit or the
   grid flat (``prc_<seed|acting>_grid_best_position`` says which): its two undetermined parameters
   (tau_PRC, Delta p_PRC,4; seed 9.2.1), then at their best what acts on a road where the
   stabilizing valve stays in 9A - the metered path raise chamber <-> accumulator and the precharge;
3. active ride control, pressure feedback from p_WR alone plus the boom angle compensator (Fig. 80),
   tuned by the extremum seeker (config/tuning_wheel_loader.yaml, half-load point) in operator-comfort
   mode (J_cab) and in load-transport mode (J_bkt);
4. the same with acceleration feedback from the cab accelerometer (seed 4.6, 10.4), comfort mode.

Each variant is its plan's half-load point: config/tuning_wheel_loader.yaml (comfort),
tuning_wheel_loader_transport.yaml (its feedback low-pass and valve-overlap jump),
tuning_wheel_loader_accel.yaml (P*, I*, D* on the cab's acceleration, its own low-pass, the jump,
the lowering balance and a stronger angle hold).

Costs: Eq. 9.3 (time) and Eq. 9.4 (FFT modulus over 0-8 Hz) of the cab and bucket vertical
accelerations from 1.5 s (the road ramps in), and the cab's ISO 2631-1 W_k-weighted RMS a_w.
Also the average hydraulic power the active method draws (seed 10.3.3: 1.9 kW), and the valve
bandwidth sweep of 10.3.2 (the transport-mode pressure-feedback gains on valves of scaled natural
frequency and damping, costs normalised by the nominal valve's).

    python bench/wheel_loader_ride.py [--out out/wheel_loader_ride] [--jobs 2]

Each figure on its own line; last line ``cab_reduction_pressure_fb_pct``.
"""
from __future__ import annotations

import argparse
import itertools
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.costs import fft_band, integral_abs
from hydrodamp_tuner.iso2631 import weighted_rms
from hydrodamp_tuner.offline import point_schedule, tune_point
from hydrodamp_tuner.plan import load_plan

T1 = 1.5                                    # s: the road has ramped in


@dataclass(frozen=True)
class Axis:
    """One passive ride control parameter of a grid: the RideControl field, its values (in ``unit``)
    and the limits the grid may grow to past an edge its best lies on, by ``factor`` per step."""
    field: str
    label: str
    unit: str
    si: float               # SI per unit
    values: tuple
    limits: tuple[float, float]
    factor: float

    def past(self, v: float, lower: bool) -> float:
        lo, hi = self.limits
        return max(v / self.factor, lo) if lower else min(v * self.factor, hi)


# seed 9.2.1: the two parameters the seed could not get (tau_PRC no faster than the enabling valve's
# 2 ms step; Delta p_PRC,4 from an orifice that no longer throttles to one that barely passes)
SEED_AXES = (Axis("time_constant", "tau_PRC", "s", 1.0, (0.02, 0.05, 0.1, 0.2, 0.5, 1.0), (0.002, 5.0), 2.5),
             Axis("dp4", "dp4", "bar", 1e5, (90.0, 110.0, 130.0, 160.0, 200.0), (10.0, 400.0), 1.4))
# what sets the passive ride on a road where the stabilizing valve stays in 9A (those two then never
# act): the metered path raise chamber <-> accumulator (up to the directional valve's own full
# opening, about 200 mm^2 for its 200 l/min) and the precharge (up to the 60 bar carry pressure,
# above which the accumulator takes no oil)
ACTING_AXES = (Axis("area_raise_accumulator", "A_9A", "mm2", 1e-6, (10.0, 20.0, 30.0, 60.0, 120.0), (2.0, 200.0), 2.0),
               Axis("precharge", "p_0", "bar", 1e5, (20.0, 30.0, 40.0, 50.0), (5.0, 60.0), 1.25))
FLAT = 0.001            # a grid whose scores lie within 0.1 % has no optimum to bracket
FREQ_SCALES = (0.5, 0.75, 1.0, 1.5, 2.0)    # valve natural frequency / nominal (10.3.2)
DAMP_SCALES = (0.5, 1.0, 1.5)


def figures(run) -> dict[str, float]:
    t = run.time
    cab, bkt = run.accelerometers[:, 0, 1], run.accelerometers[:, 1, 1]
    sel = t >= T1
    return {"j_cab": integral_abs(t, cab, T1, t[-1]), "j_bkt": integral_abs(t, bkt, T1, t[-1]),
            "j_cab_fft": fft_band(t, cab, T1, t[-1], 0.0, 8.0), "j_bkt_fft": fft_band(t, bkt, T1, t[-1], 0.0, 8.0),
            "aw_cab": weighted_rms(t, cab, T1), "power_kw": float(np.mean(run.supply_power[sel])) / 1e3,
            "beta_range_deg": float(np.degrees(np.ptp(run.angles[sel, 0])))}


def drive(machine_name: str, schedule=None, prc: dict | None = None, valve=(1.0, 1.0),
          plan_name: str = "tuning_wheel_loader", keep_run: bool = False):
    """``prc``: passive ride control on, with these RideControl fields (SI) changed."""
    m = load_machine(resolve_config(machine_name)).with_valve(*valve)
    if prc is not None:
        m = m.with_ride_control(True, **prc)
    profile = load_profiles(config_dir() / "cycles.yaml")["wheel_loader_drive"]
    plan = load_plan(plan_name)
    run = run_closed_loop(m, profile, schedule, load=profile.load, supervisor=plan.supervisor,
                          delay_samples=plan.delay_samples)
    f = figures(run)
    return (f, run) if keep_run else f


def reduction(base: dict, f: dict, key: str) -> float:
    return 100.0 * (1.0 - f[key] / base[key])


def prc_score(base: dict, f: dict) -> float:
    """Seed 9.2.1: the passive ride control is best on cab and bucket together."""
    return f["j_cab"] / base["j_cab"] + f["j_bkt"] / base["j_bkt"]


def prc_grid(ex, args, base: dict, axes: tuple[Axis, Axis], fixed: dict) -> tuple[list, list, dict, tuple, str]:
    """The passive ride control over a two-parameter grid (the other fields ``fixed``), grown past any
    edge its best lies on (a baseline best at the grid's edge is no fair baseline), one value per axis
    and round, until the best is interior, the edge at its limit, or the grid flat. (values of each
    axis, figures by setting, best setting, where the best lies)."""
    values = [list(a.values) for a in axes]
    res: dict[tuple, dict] = {}
    for _ in range(8):
        grow = [k for k in itertools.product(*values) if k not in res]
        futures = {k: ex.submit(drive, args.machine, None, fixed | {a.field: v * a.si for a, v in zip(axes, k)},
                                (1.0, 1.0), args.plan) for k in grow}
        res.update({k: f.result() for k, f in futures.items()})
        scores = {k: prc_score(base, f) for k, f in res.items()}
        best = min(scores, key=scores.get)
        if max(scores.values()) - scores[best] < FLAT * scores[best]:
            return values[0], values[1], res, best, "flat"
        grown = False
        for i, a in enumerate(axes):
            for lower, edge in ((True, values[i][0]), (False, values[i][-1])):
                nxt = a.past(edge, lower)
                if best[i] == edge and nxt != edge:
                    values[i].insert(0 if lower else len(values[i]), nxt)
                    grown = True
        if not grown:
            break
    edges = []
    for i, a in enumerate(axes):
        for lower, edge in ((True, values[i][0]), (False, values[i][-1])):
            if best[i] == edge:
                limit = " (its limit)" if a.past(edge, lower) == edge else ""
                edges.append(f"{a.label} at the grid's {'lower' if lower else 'upper'} edge {edge:g} {a.unit}{limit}")
    return values[0], values[1], res, best, "; ".join(edges) or "interior"


def print_grid(axes: tuple[Axis, Axis], values: tuple[list, list], res: dict, base: dict) -> None:
    a, b = axes
    print(f"| {a.label} {a.unit} | " + " | ".join(f"{b.label} {v:g} {b.unit}" for v in values[1])
          + " |  (J_cab / J_cab w/o RC, J_bkt / J_bkt w/o RC)")
    print("|---" * (1 + len(values[1])) + "|")
    for u in values[0]:
        print(f"| {u:g} | " + " | ".join(f"{res[(u, v)]['j_cab'] / base['j_cab']:.3f}, {res[(u, v)]['j_bkt'] / base['j_bkt']:.3f}"
                                         for v in values[1]) + " |")


def spread_pct(base: dict, res: dict) -> float:
    scores = [prc_score(base, f) for f in res.values()]
    return 100.0 * (max(scores) - min(scores)) / min(scores)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--machine", default="wheel_loader")
    ap.add_argument("--plan", default="tuning_wheel_loader")
    ap.add_argument("--transport-plan", default="tuning_wheel_loader_transport")
    ap.add_argument("--accel-plan", default="tuning_wheel_loader_accel")
    ap.add_argument("--out", default="out/wheel_loader_ride")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.time()
    plans = {"pressure_fb_comfort": load_plan(args.plan), "pressure_fb_transport": load_plan(args.transport_plan),
             "accel_fb_comfort": load_plan(args.accel_plan)}
    variants = {k: (p, next(e for e in p.episodes if e.load == 2250.0)) for k, p in plans.items()}
    with ProcessPoolExecutor(args.jobs) as ex:
        base_f = ex.submit(drive, args.machine, None, None, (1.0, 1.0), args.plan, True)
        tune_f = {k: ex.submit(tune_point, p, e) for k, (p, e) in variants.items()}
        base, base_run = base_f.result()
        seed_values = prc_grid(ex, args, base, SEED_AXES, {})
        fixed = {a.field: v * a.si for a, v in zip(SEED_AXES, seed_values[3])}
        acting = prc_grid(ex, args, base, ACTING_AXES, fixed)
        best = fixed | {a.field: v * a.si for a, v in zip(ACTING_AXES, acting[3])}
        print(f"progress: no ride control and the {len(seed_values[2]) + len(acting[2])} passive settings done "
              f"({time.time() - t_start:.0f} s)", flush=True)
        tuned = {k: f.result() for k, f in tune_f.items()}
        print(f"progress: tuned ({time.time() - t_start:.0f} s)", flush=True)
        sched = {k: point_schedule(variants[k][0], [r.episode.section], r.episode.section, r.gains) for k, r in tuned.items()}
        runs_f = {k: ex.submit(drive, args.machine, s, None, (1.0, 1.0), args.plan, True) for k, s in sched.items()}
        runs_f["prc"] = ex.submit(drive, args.machine, None, best, (1.0, 1.0), args.plan, True)
        sweep_f = {(fs, ds): ex.submit(drive, args.machine, sched["pressure_fb_transport"], None, (fs, ds), args.plan)
                   for fs, ds in itertools.product(FREQ_SCALES, DAMP_SCALES)}
        runs = {k: f.result() for k, f in runs_f.items()}
        sweep = {k: f.result() for k, f in sweep_f.items()}

    for axes, (v0, v1, res, opt, where) in ((SEED_AXES, seed_values), (ACTING_AXES, acting)):
        print_grid(axes, (v0, v1), res, base)
        print(f"passive ride control over {axes[0].label} x {axes[1].label}: best {axes[0].label} {opt[0]:g} "
              f"{axes[0].unit}, {axes[1].label} {opt[1]:g} {axes[1].unit} ({where}; scores within "
              f"{spread_pct(base, res):.1f} %)")
    rows = [("no ride control", base), ("passive ride control (optimised)", runs["prc"][0])]
    labels = {"pressure_fb_comfort": "pressure feedback, comfort (J_cab)", "pressure_fb_transport": "pressure feedback, transport (J_bkt)",
              "accel_fb_comfort": "cab acceleration feedback, comfort (J_cab)"}
    rows += [(labels[k], runs[k][0]) for k in variants]
    print("| configuration | cab J | bucket J | cab J_FFT | bucket J_FFT | cab a_w m/s^2 | power kW | boom angle range deg |")
    print("|---|---|---|---|---|---|---|---|")
    for name, f in rows:
        def red(key, f=f):
            return f"{f[key]:.2f}" if f is base else f"{f[key]:.2f} ({-reduction(base, f, key):+.1f} %)"
        print(f"| {name} | {red('j_cab')} | {red('j_bkt')} | {red('j_cab_fft')} | {red('j_bkt_fft')} | {red('aw_cab')} "
              f"| {f['power_kw']:.2f} | {f['beta_range_deg']:.2f} |")
    for k in variants:
        r = tuned[k]
        print(f"tuned {k}: " + ", ".join(f"{n}* {r.gain(n):.4g}" for n in r.gain_names) + f", {r.iterations} iterations, "
              f"J/J_0 on the 8 s tuning episode {r.cost / r.open_loop_cost:.3f}")

    print("valve sweep (pressure feedback, transport gains): J_cab / J_cab(nominal valve), J_bkt / J_bkt(nominal)")
    nom = sweep[(1.0, 1.0)]
    print("| f_n / nominal | " + " | ".join(f"zeta x{d:g}" for d in DAMP_SCALES) + " |")
    print("|---" * (1 + len(DAMP_SCALES)) + "|")
    for fs in FREQ_SCALES:
        print(f"| {fs:g} | " + " | ".join(f"{sweep[(fs, d)]['j_cab'] / nom['j_cab']:.3f}, {sweep[(fs, d)]['j_bkt'] / nom['j_bkt']:.3f}"
                                          for d in DAMP_SCALES) + " |")
    _plot(out, base_run, runs)
    _plot_sweep(out / "valve_sweep.png", sweep, nom)
    print(f"plots: {out / 'ride_comparison.png'}, {out / 'valve_sweep.png'}")

    p, a, tr, pr = runs["pressure_fb_comfort"][0], runs["accel_fb_comfort"][0], runs["pressure_fb_transport"][0], runs["prc"][0]
    for axes, (_, _, res, opt, where) in ((SEED_AXES, seed_values), (ACTING_AXES, acting)):
        for ax, v in zip(axes, opt):
            print(f"prc_{ax.label.lower()}_{ax.unit}: {v:g}")
        tag = "seed" if axes is SEED_AXES else "acting"
        print(f"prc_{tag}_grid_best_position: {where}")
        print(f"prc_{tag}_grid_spread_pct: {spread_pct(base, res):.1f}")
    print(f"cab_reduction_prc_pct: {reduction(base, pr, 'j_cab'):.1f}")
    print(f"bucket_reduction_prc_pct: {reduction(base, pr, 'j_bkt'):.1f}")
    print(f"cab_fft_reduction_prc_pct: {reduction(base, pr, 'j_cab_fft'):.1f}")
    print(f"bucket_reduction_pressure_fb_pct: {reduction(base, tr, 'j_bkt'):.1f}")
    print(f"bucket_fft_reduction_pressure_fb_pct: {reduction(base, tr, 'j_bkt_fft'):.1f}")
    print(f"cab_reduction_accel_fb_pct: {reduction(base, a, 'j_cab'):.1f}")
    print(f"cab_fft_reduction_accel_fb_pct: {reduction(base, a, 'j_cab_fft'):.1f}")
    print(f"bucket_reduction_accel_fb_pct: {reduction(base, a, 'j_bkt'):.1f}")
    print(f"aw_cab_no_rc_m_s2: {base['aw_cab']:.3f}")
    print(f"aw_cab_prc_m_s2: {pr['aw_cab']:.3f}")
    print(f"aw_cab_pressure_fb_m_s2: {p['aw_cab']:.3f}")
    print(f"aw_cab_accel_fb_m_s2: {a['aw_cab']:.3f}")
    print(f"power_pressure_fb_kw: {p['power_kw']:.2f}")
    print(f"power_pressure_fb_transport_kw: {tr['power_kw']:.2f}")
    print(f"power_accel_fb_kw: {a['power_kw']:.2f}")
    print(f"valve_fast_cab_ratio: {sweep[(2.0, 1.0)]['j_cab'] / nom['j_cab']:.3f}")
    print(f"valve_slow_cab_ratio: {sweep[(0.5, 1.0)]['j_cab'] / nom['j_cab']:.3f}")
    print(f"valve_fast_bucket_ratio: {sweep[(2.0, 1.0)]['j_bkt'] / nom['j_bkt']:.3f}")
    print(f"valve_slow_bucket_ratio: {sweep[(0.5, 1.0)]['j_bkt'] / nom['j_bkt']:.3f}")
    print(f"seconds: {time.time() - t_start:.0f}")
    print(f"cab_reduction_pressure_fb_pct: {reduction(base, p, 'j_cab'):.1f}")
    return 0


def _plot(out: Path, base_run, runs) -> None:
    """Seed Fig. 84-86: cab and bucket accelerations over time and their FFT moduli, and the reductions."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    series = [("w/o RC", base_run), ("PRC", runs["prc"][1]), ("pressure FB comfort", runs["pressure_fb_comfort"][1]),
              ("pressure FB transport", runs["pressure_fb_transport"][1]), ("cab accel FB", runs["accel_fb_comfort"][1])]
    fig, ax = plt.subplots(3, 2, figsize=(12, 9))
    for label, r in series:
        t = r.time
        sel = t >= T1
        for j, name in enumerate(("cab", "bucket")):
            y = r.accelerometers[:, j, 1]
            ax[0, j].plot(t[sel], y[sel], lw=0.6, label=label)
            n = int(sel.sum())
            spec = np.abs(np.fft.rfft(y[sel])) * 2 / n
            f = np.fft.rfftfreq(n, float(np.median(np.diff(t))))
            keep = f <= 10
            ax[1, j].plot(f[keep], spec[keep], lw=0.8, label=label)
    for j, name in enumerate(("cab", "bucket")):
        ax[0, j].set_title(f"{name} vertical acceleration")
        ax[0, j].set_xlabel("time [s]")
        ax[0, j].set_ylabel("m/s^2")
        ax[1, j].set_xlabel("frequency [Hz]")
        ax[1, j].set_ylabel("mod FFT [m/s^2]")
        ax[0, j].legend(fontsize=7)
    base = figures(base_run)
    keys = [("j_cab", "cab J"), ("j_bkt", "bucket J"), ("j_cab_fft", "cab J_FFT"), ("j_bkt_fft", "bucket J_FFT"), ("aw_cab", "cab a_w")]
    width = 0.2
    for i, (label, r) in enumerate(series[1:]):
        f = figures(r)
        ax[2, 0].bar(np.arange(len(keys)) + i * width, [reduction(base, f, k) for k, _ in keys], width, label=label)
    ax[2, 0].set_xticks(np.arange(len(keys)) + 1.5 * width, [lbl for _, lbl in keys], fontsize=8)
    ax[2, 0].set_ylabel("reduction vs w/o RC [%]")
    ax[2, 0].axhline(0, color="k", lw=0.5)
    ax[2, 0].legend(fontsize=7)
    p = runs["pressure_fb_transport"][1]
    ax[2, 1].plot(p.time, p.supply_power / 1e3, lw=0.6)
    ax[2, 1].set_title(f"pressure FB transport: hydraulic power, mean {np.mean(p.supply_power[p.time >= T1]) / 1e3:.2f} kW "
                       "(seed Fig. 89)", fontsize=10)
    ax[2, 1].set_xlabel("time [s]")
    ax[2, 1].set_ylabel("kW")
    fig.tight_layout()
    fig.savefig(out / "ride_comparison.png", dpi=110)
    plt.close(fig)


def _plot_sweep(path: Path, sweep, nom) -> None:
    """Seed Fig. 87-88: cab and bucket cost against normalised valve natural frequency and damping."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for j, key in enumerate(("j_cab", "j_bkt")):
        for ds in DAMP_SCALES:
            ax[j].plot(FREQ_SCALES, [sweep[(fs, ds)][key] / nom[key] for fs in FREQ_SCALES], "o-", label=f"damping x{ds:g}")
        ax[j].set_xlabel("valve natural frequency / nominal")
        ax[j].set_ylabel(f"{'cab' if j == 0 else 'bucket'} J / J at the nominal valve")
        ax[j].axhline(1.0, color="k", lw=0.5)
        ax[j].legend(fontsize=8)
        ax[j].set_yscale("log")
    fig.suptitle("valve dynamics, pressure feedback with the comfort gains (seed 10.3.2)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
