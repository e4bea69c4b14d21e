"""``hydrodamp report``: figures of recorded episodes from their bags - the simulator's or a machine's.

A bag is read back with rosbags; what is measured needs no simulator truth:

- the operator's lever of the section (``/hydrodamp/operator/joy``) cuts the bag into **motions**
  (the lever off zero) and **stops** (from its return to zero, ``--stop-window-s`` long);
- per segment, the vibration from what the bag has: the accelerometer (Eq. 9.3, the reading
  high-passed at 0.5 Hz, m/s), the workport pressures (the same on p_WR - p_WL, bar s), and the angle
  (Eq. 6.41 against a polynomial fit of the segment: J_psi, deg s; for a stop the overshoot beyond
  the final angle in the direction of the motion it ends, and the settling time into 0.2 deg). The
  angle comes from the machine's angle sensors (``/hydrodamp/joint_states``) or, in a simulator's
  bag without them, from its truth (``/hydrodamp/sim/joint_states``); the energy drawn from the
  supply only from the simulator.
- two bags (before / after) are set side by side: every figure of each, and the reduction.

    hydrodamp report BAG [BAG ...] [--machine crane] [--section outer_boom] [--out DIR]
    hydrodamp report BEFORE AFTER --compare

Exit code: 0 written; 1 a bag cannot be read; 2 bad input (no such bag, a bag without the topics the
figures need, an existing table without --force).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.signal import butter, sosfiltfilt

from hydrodamp_bags.reader import read_messages
from hydrodamp_bags.reader import topics as bag_topics
from hydrodamp_common import cli
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.topics import (
    IMU,
    JOINT_STATES,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SIM_JOINT_STATES,
    SIM_SUPPLY_POWER,
    VALVE_COMMAND,
)
from hydrodamp_controller.performance import drift_after_stop, j_psi, reference_fit, stop_fails

JOY = OPERATOR_JOY.pattern
SENSOR_ANGLES = JOINT_STATES.pattern
SIM_ANGLES = SIM_JOINT_STATES.pattern
SIM_POWER = SIM_SUPPLY_POWER.pattern
STOP_WINDOW_S = 2.5
SETTLE_BAND_DEG = 0.2
LEVER_ZERO = 1e-3


@dataclass
class Series:
    t: np.ndarray          # s, absolute (the messages' own stamps)
    v: np.ndarray

    def window(self, t0: float, t1: float) -> "Series":
        s = (self.t >= t0) & (self.t <= t1)
        return Series(self.t[s], self.v[s])


@dataclass
class BagSignals:
    """What the bag holds of one section, SI but bar and deg for the figures."""
    name: str
    section: str
    lever: Series
    p_raise: Series | None
    p_lower: Series | None
    accel: Series | None                # the first accelerometer's second reading, m/s^2
    angle: Series | None                # the section's joint angle, deg
    angle_source: str                   # 'angle sensors' | 'simulator truth' | ''
    energy: Series | None = None        # J from the supply (simulator only)
    commands: int = 0                   # valve commands recorded
    topics: set = field(default_factory=set)


def run_signals(run, section_names: list[str], profile, section: str, name: str) -> BagSignals:
    """An in-process run (``hydrodamp_tuner.closed_loop.LoopRun``) as a bag of it would read: the
    profile's lever, the section's workport pressures, the first accelerometer's second reading, the
    joint angle (its truth) and the supply's energy - so that a run is scored by the same figures as
    a recording."""
    k = section_names.index(section)
    t = run.time
    lever = np.array([profile.command(x, section_names)[k] for x in t])
    return BagSignals(name, section, Series(t, lever), Series(t, run.p_wr[:, k] / 1e5), Series(t, run.p_wl[:, k] / 1e5),
                      Series(t, run.accelerometers[:, 0, 1]), Series(t, np.degrees(run.angles[:, k])), "simulator truth",
                      Series(t, run.supply_energy))


def read_bag(bag: str | Path, machine, section: str | None = None) -> BagSignals:
    """One section's signals from a bag directory (rosbag2 + MCAP, as the recorder writes it).

    Raises:
        ConfigError: no such bag, one that cannot be read, or a bag without the operator's lever."""
    bag = Path(bag)
    names = machine.section_names
    section = section or names[-1]
    if section not in names:
        raise ConfigError("--section", section, f"not a section of {machine.name} ({', '.join(names)})")
    k = names.index(section)
    angle_name = machine.sections[k].joint.angle_name
    acc = machine.sensors.accelerometers[0] if machine.sensors.accelerometers else None
    acc_topic = IMU.name(accelerometer=acc.name) if acc is not None else None
    acc_axis = acc.message_axes[1] if acc is not None else "y"
    p_topics = {PRESSURE_RAISE.name(section=section): "raise", PRESSURE_LOWER.name(section=section): "lower"}
    rows: dict[str, list] = {"joy": [], "raise": [], "lower": [], "acc": [], "sensors": [], "sim": [], "energy": []}
    commands = 0
    topics = set(bag_topics(bag))
    want = {JOY, SENSOR_ANGLES, SIM_ANGLES, SIM_POWER, VALVE_COMMAND.pattern, *p_topics}
    if acc_topic:
        want.add(acc_topic)
    for topic, _, m in read_messages(bag, want):
        if topic == VALVE_COMMAND.pattern:
            commands += 1
            continue
        if topic == SIM_POWER:
            rows["energy"].append((m.data[0], m.data[2]))
            continue
        t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        if topic == JOY:
            if len(m.axes) > k:
                rows["joy"].append((t, float(m.axes[k])))
        elif topic in p_topics:
            rows[p_topics[topic]].append((t, m.fluid_pressure / 1e5))
        elif topic == acc_topic:
            rows["acc"].append((t, getattr(m.linear_acceleration, acc_axis)))
        elif angle_name in m.name:
            key = "sensors" if topic == SENSOR_ANGLES else "sim"
            rows[key].append((t, math.degrees(m.position[list(m.name).index(angle_name)])))

    def series(key: str) -> Series | None:
        if not rows[key]:
            return None
        a = np.array(sorted(rows[key]))
        return Series(a[:, 0], a[:, 1])
    lever = series("joy")
    if lever is None:
        raise ConfigError("bag", str(bag), f"has no {JOY} messages: the lever cuts the episode into motions and stops "
                                           f"(its topics: {', '.join(sorted(topics))})")
    angle, source = series("sensors"), "angle sensors"
    if angle is None:
        angle, source = series("sim"), "simulator truth"
    if angle is None:
        source = ""
    if angle is None and not rows["raise"] and not rows["acc"]:
        raise ConfigError("bag", str(bag), f"has the lever but none of {section}'s pressures, its accelerometer or an "
                                           f"angle: nothing to score (its topics: {', '.join(sorted(topics))})")
    return BagSignals(bag.name, section, lever, series("raise"), series("lower"), series("acc"), angle, source,
                      series("energy"), commands, topics)


@dataclass
class Segment:
    kind: str           # 'motion' | 'stop'
    t0: float           # s, absolute
    t1: float
    direction: str      # 'raise' | 'lower' (the motion's, or the motion's the stop ends)


def segments(sig: BagSignals, stop_window_s: float = STOP_WINDOW_S) -> list[Segment]:
    """Motions (the lever off zero) and the stops after them (from the release, ``stop_window_s``
    long or until the next motion), in order."""
    t, v = sig.lever.t, sig.lever.v
    moving = np.abs(v) > LEVER_ZERO
    out = []
    i = 0
    # max() of the lever's end alone: a bag with none of the other signals still has segments
    end = float(max([t[-1], *(s.t[-1] for s in (sig.p_raise, sig.accel, sig.angle) if s is not None)]))
    while i < len(t):
        if not moving[i]:
            i += 1
            continue
        j = i
        while j < len(t) and moving[j]:
            j += 1
        direction = "raise" if np.mean(v[i:j]) > 0 else "lower"
        t_rel = float(t[j]) if j < len(t) else end
        out.append(Segment("motion", float(t[i]), t_rel, direction))
        nxt = np.nonzero(moving[j:])[0]
        t_next = float(t[j + nxt[0]]) if len(nxt) else end
        if j < len(t):
            out.append(Segment("stop", t_rel, min(t_rel + stop_window_s, t_next), direction))
        i = j
    return out


def _vibration(s: Series | None, seg: Segment) -> float:
    """Eq. 9.3 on a signal high-passed at 0.5 Hz (zero phase, over the whole bag), over the segment."""
    if s is None or len(s.t) < 50:
        return math.nan
    fs = 1.0 / float(np.median(np.diff(s.t)))
    hp = sosfiltfilt(butter(2, 0.5, "highpass", fs=fs, output="sos"), s.v)
    w = (s.t >= seg.t0) & (s.t <= seg.t1)
    return float(np.trapezoid(np.abs(hp[w]), s.t[w])) if w.sum() > 10 else math.nan


def segment_figures(sig: BagSignals, seg: Segment) -> dict:
    """The figures of one segment (NaN where the bag lacks the signal)."""
    f = {"accel_vibration_m_s": _vibration(sig.accel, seg)}
    if sig.p_raise is not None and sig.p_lower is not None and len(sig.p_lower.t) == len(sig.p_raise.t):
        f["pressure_vibration_bar_s"] = _vibration(Series(sig.p_raise.t, sig.p_raise.v - sig.p_lower.v), seg)
    elif sig.p_raise is not None:
        f["pressure_vibration_bar_s"] = _vibration(sig.p_raise, seg)
    else:
        f["pressure_vibration_bar_s"] = math.nan
    f.update(J_psi=math.nan, overshoot_deg=math.nan, settling_s=math.nan, final_deg=math.nan, drift_deg=math.nan,
             from_release_deg=math.nan)
    if sig.angle is not None:
        a = sig.angle.window(seg.t0, seg.t1)
        if len(a.t) > 20:
            ref = reference_fit(a.t - seg.t0, a.v, 0.0, float(a.t[-1] - seg.t0))
            f["J_psi"] = j_psi(a.t - seg.t0, a.v, ref)
            final = float(np.mean(a.v[a.t >= a.t[-1] - 0.3]))
            f["final_deg"] = final
            if seg.kind == "stop":
                # beyond the final angle in the motion's direction: the travel the boom coasts on
                # towards it after the release is not overshoot
                beyond = (a.v - final) if seg.direction == "raise" else (final - a.v)
                f["overshoot_deg"] = float(max(np.max(beyond), 0.0))
                out = np.nonzero(np.abs(a.v - final) > SETTLE_BAND_DEG)[0]
                f["settling_s"] = float(a.t[out[-1]] - seg.t0) if len(out) else 0.0
                f["drift_deg"] = drift_after_stop(a.t, a.v, seg.t0, seg.t1)
                f["from_release_deg"] = final - float(a.v[0])
    if sig.energy is not None and len(sig.energy.t):
        e = sig.energy
        f["energy_kJ"] = float(np.interp(seg.t1, e.t, e.v) - np.interp(seg.t0, e.t, e.v)) / 1e3
    return f


FIGURES = [("accel_vibration_m_s", "tip vibration m/s"), ("pressure_vibration_bar_s", "pressure vibration bar s"),
           ("J_psi", "J_psi deg s"), ("overshoot_deg", "overshoot deg"), ("settling_s", "settling s"),
           ("final_deg", "final angle deg"), ("drift_deg", "drift after the stop deg")]
POSITIONS = ("final_deg", "drift_deg")     # where the boom went: compared, not reduced


def _fmt(x: float) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.3g}"


def table(bags: list[BagSignals], stop_window_s: float = STOP_WINDOW_S) -> str:
    """One row per bag and segment."""
    rows = ["| bag | segment | " + " | ".join(h for _, h in FIGURES) + " |", "|---|---|" + "---|" * len(FIGURES)]
    for sig in bags:
        for i, seg in enumerate(segments(sig, stop_window_s)):
            f = segment_figures(sig, seg)
            rows.append(f"| {sig.name} | {i + 1}: {seg.kind} ({seg.direction}) | "
                        + " | ".join(_fmt(f[k]) for k, _ in FIGURES) + " |")
    return "\n".join(rows)


def compare(before: BagSignals, after: BagSignals, stop_window_s: float = STOP_WINDOW_S) -> str:
    """The two bags' segments side by side (in order), with the reduction of each figure."""
    sa, sb = segments(before, stop_window_s), segments(after, stop_window_s)
    if [s.kind for s in sa] != [s.kind for s in sb]:
        raise ConfigError("bags", f"{before.name}, {after.name}",
                          f"the levers differ: {[s.kind for s in sa]} against {[s.kind for s in sb]}")
    rows = [f"| segment | figure | {before.name} | {after.name} | reduction |", "|---|---|---|---|---|"]
    for i, (a, b) in enumerate(zip(sa, sb)):
        fa, fb = segment_figures(before, a), segment_figures(after, b)
        # a stop's reduction bought with a boom that sinks or ends elsewhere fails
        fails = (stop_fails(fb["drift_deg"], fa["drift_deg"], fb["final_deg"] - fa["final_deg"], fb["from_release_deg"],
                            fa["from_release_deg"]) if a.kind == "stop" else "")
        for key, head in FIGURES:
            red = 100.0 * (1.0 - fb[key] / fa[key]) if key not in POSITIONS and fa[key] else math.nan
            text = "-" if math.isnan(red) else f"{red:+.0f} %" + (f" (fails: {fails})" if fails else "")
            rows.append(f"| {i + 1}: {a.kind} ({a.direction}) | {head} | {_fmt(fa[key])} | {_fmt(fb[key])} | {text} |")
    return "\n".join(rows)


def plot(bags: list[BagSignals], path: Path, stop_window_s: float = STOP_WINDOW_S) -> None:
    """Angle, pressures and tip acceleration of each bag over time, the stops shaded."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    for sig in bags:
        t0 = sig.lever.t[0]
        if sig.angle is not None:
            axes[0].plot(sig.angle.t - t0, sig.angle.v, lw=0.9, label=f"{sig.name} ({sig.angle_source})")
        if sig.p_raise is not None:
            axes[1].plot(sig.p_raise.t - t0, sig.p_raise.v, lw=0.7, label=f"{sig.name} p_WR")
        if sig.accel is not None:
            axes[2].plot(sig.accel.t - t0, sig.accel.v - np.median(sig.accel.v), lw=0.6, label=sig.name)
    for seg in segments(bags[0], stop_window_s):
        if seg.kind == "stop":
            for ax in axes:
                ax.axvspan(seg.t0 - bags[0].lever.t[0], seg.t1 - bags[0].lever.t[0], color="0.9")
    axes[0].set_ylabel(f"{bags[0].section} angle, deg")
    axes[1].set_ylabel("raise workport, bar")
    axes[2].set_ylabel("tip acceleration\n(about its median), m/s^2")
    axes[2].set_xlabel("time from the bag's first lever message, s (stops shaded)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp report", __doc__)
    ap.add_argument("bags", nargs="+", help="bag directories (rosbag2 + MCAP, as the recorder writes them)")
    ap.add_argument("--machine", default="crane", help="machine description the bags come from: a name in config/ or a path")
    ap.add_argument("--section", default=None, help="the section whose lever cuts the segments (default: the last)")
    ap.add_argument("--stop-window-s", type=float, default=STOP_WINDOW_S, help="length of a stop's segment, s")
    ap.add_argument("--compare", action="store_true", help="two bags, before and after: side by side with the reduction")
    ap.add_argument("--out", default="out/report", help="directory of table.md and episodes.png")
    ap.add_argument("--force", action="store_true", help="replace an existing OUT/table.md")
    a = ap.parse_args(argv)

    def body() -> int:
        if a.compare and len(a.bags) != 2:
            raise ConfigError("--compare", a.bags, "takes exactly two bags: before and after")
        out = Path(a.out)
        cli.refuse_existing(out / "table.md", a.force, "out")
        machine = load_machine(resolve_config(a.machine))
        bags = [read_bag(b, machine, a.section) for b in a.bags]
        text = compare(*bags, a.stop_window_s) if a.compare else table(bags, a.stop_window_s)
        out.mkdir(parents=True, exist_ok=True)
        (out / "table.md").write_text(text + "\n")
        plot(bags, out / "episodes.png", a.stop_window_s)
        print(text)
        print(f"\nwrote {out / 'table.md'} and {out / 'episodes.png'}")
        return 0
    return cli.run("hydrodamp report", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
