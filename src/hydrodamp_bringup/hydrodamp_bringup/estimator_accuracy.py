"""H9 against the simulator's truth over the seed's cycles: the estimator's accuracy table.

For each cycle (7.1 and the 7.5 test cycles 1 and 2), load, sensor set (workport only / with supply
and tank) and estimator description (the plant's own, or bulk modulus, metering areas and link masses
all +10 % or -10 %, as on a machine whose parameters were identified), one in-process run with the
plant's sensor noise gives: the stroke error RMS of the moving section in % of its stroke, the load
estimate 2 s after each stop, and the Pearson correlation (0.5-20 Hz band) of the estimated with the
true tip acceleration over 2.5 s after each stop, with the estimate's best-lag and the filter's phase
lag at the ringing frequency.

Beside each correlation the table gives its bound: the correlation that the best causal linear
filter of the estimator's own inputs (every pressure reading it gets, 120 ms of history each),
least-squares fitted to the true acceleration over that very window, reaches (:func:`linear_bound`),
and in brackets the same fit's floor on targets of the same spectrum that the readings do not carry
(:func:`surrogate_floor`). Where the bound is near its floor the ringing is not in the measured
signals (both counterbalance valves shut the chambers in after the stop), and no estimator fed with
them can follow it.

    python -m hydrodamp_bringup.estimator_accuracy --out out/accuracy        (writes table.md, prints it)

Exit code: 0 table written; 1 a run failed or was interrupted; 2 bad input (an existing table without --force).
"""
from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import numpy as np
from scipy.signal import butter, sosfiltfilt

from hydrodamp_common import cli
from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.machine import Machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_estimator.h9 import H9Estimator
from hydrodamp_plant.simulator import Simulator

DT = 0.002
BAND = butter(2, [0.5, 20.0], btype="band", fs=1 / DT, output="sos")


def perturbed(m: Machine, f: float) -> Machine:
    """Bulk modulus, metering areas and link masses of the description times f."""
    fluid = dataclasses.replace(m.fluid, bulk_modulus_p0=m.fluid.bulk_modulus_p0 * f)
    secs = []
    for s in m.sections:
        v = s.valve
        v = dataclasses.replace(v, supply_to_workport=dataclasses.replace(v.supply_to_workport, max_area=v.supply_to_workport.max_area * f),
                                workport_to_tank=dataclasses.replace(v.workport_to_tank, max_area=v.workport_to_tank.max_area * f))
        secs.append(dataclasses.replace(s, valve=v, link=dataclasses.replace(s.link, mass=s.link.mass * f)))
    return dataclasses.replace(m, fluid=fluid, sections=secs)


def linear_bound(x: np.ndarray, y: np.ndarray, start: int, stop: int, lags: range = range(0, 60, 3)) -> float:
    """Pearson r of y[start:stop] with its least-squares fit by a causal FIR filter of every column
    of x (the taps ``lags``, in samples; a constant and a linear trend besides).

    Fitted in-sample, to the target itself: an optimistic bound for any linear estimator fed with x.
    The fit's freedom alone matches part of any target of the same band (see :func:`surrogate_floor`),
    so only a bound well above that floor says the information is in x."""
    if start < max(lags):
        raise ValueError(f"the window starts at sample {start}: needs {max(lags)} samples of history")
    cols = [x[start - L:stop - L, j] for L in lags for j in range(x.shape[1])]
    n = stop - start
    a = np.column_stack(cols + [np.ones(n), np.linspace(-1.0, 1.0, n)])
    target = y[start:stop]
    coef, *_ = np.linalg.lstsq(a, target, rcond=None)
    fit = a @ coef
    if fit.std() == 0.0 or target.std() == 0.0:
        return 0.0
    return float(np.corrcoef(fit, target)[0, 1])


def surrogate_floor(x: np.ndarray, y: np.ndarray, start: int, stop: int, lags: range = range(0, 60, 3),
                    count: int = 8, seed: int = 0) -> float:
    """The mean :func:`linear_bound` of targets with y's amplitude spectrum over the window and random
    phases (unrelated to x): what the fit reaches with no information at all."""
    rng = np.random.default_rng(seed)
    seg = y[start:stop]
    spec = np.abs(np.fft.rfft(seg - seg.mean()))
    out = []
    for _ in range(count):
        phase = np.exp(2j * np.pi * rng.random(len(spec)))
        phase[0] = 1.0
        z = y.copy()
        z[start:stop] = np.fft.irfft(spec * phase, n=len(seg))
        out.append(linear_bound(x, z, start, stop, lags))
    return float(np.mean(out))


def run(machine: Machine, est_machine: Machine, cycle, load: float, sensors: str, seed: int = 3) -> dict:
    sim = Simulator(machine.with_load(load), noise=True, seed=seed, initial_angles=cycle.initial_angles)
    h9 = H9Estimator(est_machine, DT, sensors, initial_angles=cycle.initial_angles)
    moving = max(range(len(machine.sections)),
                 key=lambda k: np.abs(cycle.commands.get(machine.section_names[k], np.zeros((1, 2)))[:, 1]).max())
    n = int(round(cycle.duration / DT))
    t = np.empty(n)
    err, ml, a_est, a_true = (np.empty(n) for _ in range(4))
    readings = np.empty((n, 2 * len(machine.sections) + (2 if sensors == "full" else 0)))
    for i in range(n):
        c = cycle.command(i * DT, machine.section_names)
        sim.step(c, DT)
        rd = sim.read_sensors()
        tr = sim.truth()
        e = h9.step(rd.p_wr, rd.p_wl, c, rd.p_supply, rd.p_tank)
        t[i] = sim.time
        err[i] = h9.sections[moving].state.x - tr.sections[moving].stroke
        ml[i], a_est[i], a_true[i] = e.load_mass, e.accelerometers[0, 1], tr.accelerometers[0, 1]
        readings[i, :2 * len(machine.sections)] = np.r_[rd.p_wr, rd.p_wl]
        if sensors == "full":
            readings[i, -2:] = rd.p_supply, rd.p_tank
    fe, ft = sosfiltfilt(BAND, a_est), sosfiltfilt(BAND, a_true)
    out = {"stroke_rms_pct": 100 * np.sqrt(np.mean(err ** 2)) / machine.sections[moving].cylinder.stroke,
           "load": [], "corr": [], "lag_ms": [], "bound": [], "floor": []}
    bar = readings / 1e5          # the bound's inputs in bar, of the order of the target
    for ts in cycle.stops:
        out["load"].append(ml[min(np.searchsorted(t, ts + 2.0), n - 1)])
        s = (t > ts) & (t < ts + 2.5)
        a, b = fe[s], ft[s]
        out["corr"].append(float(np.corrcoef(a, b)[0, 1]) if a.std() > 0 else 0.0)
        lags = range(0, 50)
        best = max(lags, key=lambda L: np.corrcoef(a[L:], b[:len(b) - L])[0, 1] if a.std() > 0 else 0.0)
        out["lag_ms"].append(best * DT * 1e3)
        idx = np.nonzero(s)[0]
        window = (int(idx[0]), int(idx[-1]) + 1)
        out["bound"].append(linear_bound(bar, ft, *window))
        out["floor"].append(surrogate_floor(bar, ft, *window))
    out["phase_lag_deg_3hz"] = h9.filter.phase_lag_deg(3.0)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("estimator_accuracy", __doc__)
    ap.add_argument("--cycles", nargs="+", default=["seed_7_1", "seed_7_5_cycle_1", "seed_7_5_cycle_2"],
                    help="operator profiles of config/cycles.yaml")
    ap.add_argument("--loads-kg", type=float, nargs="+", default=[0.0, 500.0, 1000.0], help="tip loads, kg")
    ap.add_argument("--sensors", nargs="+", default=["workport", "full"], choices=["workport", "full"],
                    help="sensor sets: workport pressures only, or with supply and tank")
    ap.add_argument("--factors", type=float, nargs="+", default=[1.0, 1.1, 0.9],
                    help="the estimator description's bulk modulus, metering areas and link masses times these")
    ap.add_argument("--out", default="out/accuracy", help="directory of table.md")
    ap.add_argument("--force", action="store_true", help="replace an existing OUT/table.md")
    a = ap.parse_args(argv)
    return cli.run("estimator_accuracy", lambda: accuracy_table(a), a.debug)


def accuracy_table(a) -> int:
    """The table of ``main``'s arguments, printed and written to OUT/table.md."""
    cli.refuse_existing(Path(a.out) / "table.md", a.force, "out")
    a.loads = a.loads_kg
    machine = load_machine(config_dir() / "crane.yaml")
    cycles = load_profiles(config_dir() / "cycles.yaml")
    rows = ["| cycle | sensors | description | load kg | stroke RMS % | load 2 s after each stop, kg | tip accel corr after each stop (best lag ms) | bound from the readings (floor) |",
            "|---|---|---|---|---|---|---|---|"]
    total = len(a.cycles) * len(a.loads) * len(a.sensors) * len(a.factors)
    done, t0 = 0, time.monotonic()
    for cname in a.cycles:
        for sensors in a.sensors:
            for f in a.factors:
                em = machine if f == 1.0 else perturbed(machine, f)
                desc = "exact" if f == 1.0 else f"{(f - 1) * 100:+.0f} %"
                for load in a.loads:
                    r = run(machine, em, cycles[cname], load, sensors)
                    done += 1
                    el = time.monotonic() - t0
                    print(f"[{done}/{total}] {cname} {sensors} {desc} {load:g} kg  eta {el / done * (total - done):.0f} s",
                          file=sys.stderr, flush=True)
                    loads = " / ".join(f"{m:.0f}" for m in r["load"])
                    corr = " / ".join(f"{c:.2f} ({lag:.0f})" for c, lag in zip(r["corr"], r["lag_ms"]))
                    bound = " / ".join(f"{b:.2f} ({f:.2f})" for b, f in zip(r["bound"], r["floor"]))
                    rows.append(f"| {cname} | {sensors} | {desc} | {load:g} | {r['stroke_rms_pct']:.2f} | {loads} | {corr} "
                                f"| {bound} |")
    table = "\n".join(rows)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.md").write_text(table + "\n")
    print(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
