"""Figures of a recorded episode, from its bag: J_psi (seed 6.41), overshoot, settling time, energy.

Everything is read back with rosbags from what the suite published: the outer boom's true angle psi
(/hydrodamp/sim/joint_states), the raise workport pressure, the supply energy
(/hydrodamp/sim/supply_power) and the operator's lever (/hydrodamp/operator/joy), all on their own
stamps. ``python -m hydrodamp_bringup.report BAG [BAG ...] --out DIR`` prints the table and draws
psi and p_WR for every bag; pairs named ``<condition>_open_loop`` / ``<condition>_damping`` also get
the reduction. J_psi is measured over the raise for a raise condition and over the settling for a
stop condition (:func:`window`), each episode against the polynomial fit of its own angle (see
:func:`table` for why not the open loop's, as the seed does in simulation).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader

from hydrodamp_common import cli
from hydrodamp_controller.performance import j_psi, reference_fit

SECTION = 1          # the outer boom, whose angle psi the seed's crane tests look at


@dataclass
class Episode:
    name: str
    t: np.ndarray            # s from the lever step, truth stamps
    psi: np.ndarray          # deg
    t_p: np.ndarray
    p_wr: np.ndarray         # bar, outer-boom raise workport (the sensor)
    t_e: np.ndarray
    energy: np.ndarray       # J from the supply
    t_step: float            # lever step, absolute s
    t_release: float         # lever back to 0, s from the step
    commands: int


def _s(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def read_episode(bag: str | Path) -> Episode:
    bag = Path(bag)
    js, pw, pe, joy, n_cmd = [], [], [], [], 0
    with AnyReader([bag]) as r:
        want = {"/hydrodamp/sim/joint_states", "/hydrodamp/outer_boom/pressure/raise", "/hydrodamp/sim/supply_power",
                "/hydrodamp/operator/joy", "/hydrodamp/valve/command"}
        conns = [c for c in r.connections if c.topic in want]
        for c, _, raw in r.messages(connections=conns):
            if c.topic == "/hydrodamp/valve/command":
                n_cmd += 1
                continue
            m = r.deserialize(raw, c.msgtype)
            if c.topic == "/hydrodamp/sim/joint_states":
                i = list(m.name).index("psi")
                js.append((_s(m.header.stamp), math.degrees(m.position[i])))
            elif c.topic == "/hydrodamp/outer_boom/pressure/raise":
                pw.append((_s(m.header.stamp), m.fluid_pressure / 1e5))
            elif c.topic == "/hydrodamp/sim/supply_power":
                pe.append((m.data[0], m.data[2]))
            else:
                joy.append((_s(m.header.stamp), m.axes[SECTION]))
    if not js or not joy:
        raise ValueError(f"{bag}: no /hydrodamp/sim/joint_states or /hydrodamp/operator/joy recorded")
    js, pw, pe, joy = (np.array(sorted(x)) for x in (js, pw, pe, joy))
    moving = np.nonzero(np.abs(joy[:, 1]) > 1e-3)[0]
    if len(moving) == 0:
        raise ValueError(f"{bag}: the lever never moved")
    t_step = joy[moving[0], 0]
    after = np.nonzero((joy[:, 0] > t_step) & (np.abs(joy[:, 1]) <= 1e-3))[0]
    t_release = (joy[after[0], 0] if len(after) else joy[-1, 0]) - t_step
    return Episode(bag.name, js[:, 0] - t_step, js[:, 1], pw[:, 0] - t_step, pw[:, 1],
                   pe[:, 0] - t_step, pe[:, 1], t_step, t_release, n_cmd)


def overshoot_and_settling(ep: Episode, band_deg: float = 0.2) -> tuple[float, float]:
    """After the lever returns to 0: the largest excursion beyond the final angle (deg), and the time
    until psi stays within ``band_deg`` of it (s)."""
    after = ep.t >= ep.t_release
    t, psi = ep.t[after], ep.psi[after]
    final = float(np.mean(psi[t >= t[-1] - 0.5]))
    over = float(np.max(np.abs(psi - final)))
    outside = np.nonzero(np.abs(psi - final) > band_deg)[0]
    settle = float(t[outside[-1]] - ep.t_release) if len(outside) else 0.0
    return over, settle


def figures(ep: Episode, reference) -> dict:
    over, settle = overshoot_and_settling(ep)
    e = ep.energy
    energy = float(e[-1] - e[np.searchsorted(ep.t_e, 0.0)]) if len(e) else float("nan")
    return {"J_psi": j_psi(ep.t, ep.psi, reference), "overshoot_deg": over, "settling_s": settle,
            "energy_kJ": energy / 1e3, "final_deg": float(ep.psi[-1])}


def window(ep: Episode) -> tuple[float, float]:
    """[t1, t2] of Eq. 6.41: for a stop condition (name with 'stop') the settling after the lever
    returns to 0, else the commanded motion from the step to the release (seed Fig. 52), where the
    polynomial psi_D is the smooth motion the vibration rides on."""
    if "stop" in ep.name:
        return float(ep.t_release), float(ep.t[-1])
    return 0.0, float(ep.t_release)


def reference_of(ep: Episode):
    return reference_fit(ep.t, ep.psi, *window(ep))


def table(episodes: list[Episode]) -> str:
    by = {e.name: e for e in episodes}
    rows = ["| episode | J_psi deg s | overshoot deg | settling s | energy kJ | final psi deg |",
            "|---|---|---|---|---|---|"]
    reductions = []
    for e in episodes:
        cond = e.name.removesuffix("_open_loop").removesuffix("_damping")
        ol = by.get(f"{cond}_open_loop", e)
        # each episode against its own psi_D: in a live graph two runs of one profile end up to ~3 deg
        # apart (lever timing through the executors), which against the other run's fit would swamp
        # the vibration J_psi is meant to measure; in-process (tuner) runs use iteration 1's fit
        f = figures(e, reference_of(e))
        rows.append(f"| {e.name} | {f['J_psi']:.3f} | {f['overshoot_deg']:.2f} | {f['settling_s']:.2f} | "
                    f"{f['energy_kJ']:.1f} | {f['final_deg']:.2f} |")
        if e.name.endswith("_damping") and ol is not e:
            f0 = figures(ol, reference_of(ol))
            red = {k: 100 * (1 - f[k] / f0[k]) if f0[k] else float("nan") for k in ("J_psi", "overshoot_deg", "settling_s", "energy_kJ")}
            reductions.append(f"| {cond} | " + " | ".join(f"{red[k]:+.0f} %" for k in red) + " |")
    out = "\n".join(rows)
    if reductions:
        out += "\n\nReduction, damped against open loop (positive = better):\n\n"
        out += "| condition | J_psi | overshoot | settling time | energy |\n|---|---|---|---|---|\n" + "\n".join(reductions)
    return out


def plot(episodes: list[Episode], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    conds = list(dict.fromkeys(e.name.removesuffix("_open_loop").removesuffix("_damping") for e in episodes))
    fig, axes = plt.subplots(len(conds), 2, figsize=(12, 3.3 * len(conds)), squeeze=False)
    for row, cond in zip(axes, conds):
        for e in episodes:
            if e.name.removesuffix("_open_loop").removesuffix("_damping") != cond:
                continue
            label = "damped" if e.name.endswith("_damping") else ("open loop" if e.name.endswith("_open_loop") else e.name)
            row[0].plot(e.t, e.psi, label=label)
            row[1].plot(e.t_p, e.p_wr, label=label, lw=0.8)
        row[0].set_title(f"{cond}: outer-boom angle psi (like seed Fig. 53)")
        row[0].set_ylabel("psi, deg")
        row[1].set_title(f"{cond}: raise workport pressure (like seed Fig. 55)")
        row[1].set_ylabel("p_WR, bar")
        for ax in row:
            ax.grid(alpha=0.3)
            ax.legend(loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("time from the lever step, s")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write(episodes: list[Episode], out: Path, png_name: str) -> str:
    """table.md and the PNG into ``out``; returns the table's text (the demo and `report` both)."""
    out.mkdir(parents=True, exist_ok=True)
    text = table(episodes)
    (out / "table.md").write_text(text + "\n")
    plot(episodes, out / png_name)
    return text


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp report", __doc__ + "\n" + cli.EXIT_CODES)
    ap.add_argument("bags", nargs="+", help="bag directories (rosbag2 + MCAP, as the recorder writes them)")
    ap.add_argument("--out", default="out/report", help="directory of table.md and episodes.png")
    ap.add_argument("--force", action="store_true", help="replace an existing OUT/table.md")
    a = ap.parse_args(argv)

    def body() -> int:
        out = Path(a.out)
        cli.refuse_existing(out / "table.md", a.force, "out")
        print(write([read_episode(b) for b in a.bags], out, "episodes.png"))
        print(f"\nwrote {out / 'table.md'} and {out / 'episodes.png'}")
        return 0
    return cli.run("hydrodamp report", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
