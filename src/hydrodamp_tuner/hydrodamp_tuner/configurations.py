"""The crane's four configurations of seed 7.4 (Fig. 54) on a working cycle (Fig. 56, 57).

| configuration | counterbalance setting | control |
|---|---|---|
| 1 | dissipative (commercial, Table 6: pilot ratio 4) | open loop |
| 2 | dissipative | damped, the schedule tuned on that machine |
| 3 | energy-efficient (pilot ratio 10) | open loop |
| 4 | energy-efficient | damped, a schedule tuned for that setting |

A cycle is an operator profile whose tuned section goes through raise, hold, lower, hold (the
phases follow from the lever's breakpoints). For each configuration: the energy drawn from the
supply, int p_P Q_P dt, in total and per phase, the peak supply power, and the vibration (Eq. 9.3
on the tip accelerometer's across-boom reading, high-passed like the tuner's cost) of the lowering
step (Fig. 57) and of the ``stop_window`` after each sudden stop. The constant-flow pump delivers
Q_P all the time, so its standby (the open centres in series) is part of every phase's energy: that
is what a machine with this supply draws.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import OperatorProfile
from hydrodamp_controller.gain_schedule import load_schedule
from hydrodamp_controller.supervisor import SupervisorConfig
from hydrodamp_tuner.closed_loop import LoopRun, run_closed_loop

from .costs import integral_abs


@dataclass(frozen=True)
class Configuration:
    number: int
    machine: str                  # machine description (config name or path)
    schedule: str | None          # gain schedule; None = open loop
    label: str


CONFIGURATIONS = (
    Configuration(1, "crane", None, "dissipative, open loop"),
    Configuration(2, "crane", "gain_schedule_crane", "dissipative, damped"),
    Configuration(3, "crane_energy_efficient", None, "energy-efficient, open loop"),
    Configuration(4, "crane_energy_efficient", "gain_schedule_crane_energy_efficient", "energy-efficient, damped"),
)


@dataclass(frozen=True)
class Phase:
    kind: str      # raise, lower or hold
    start: float   # s
    end: float


def cycle_phases(profile: OperatorProfile, section: str) -> list[Phase]:
    """The section's lever breakpoints as phases: a positive lever raises, a negative one lowers."""
    bp = profile.commands[section]
    times = list(bp[:, 0]) + [profile.duration]
    out = []
    for (t0, c), t1 in zip(bp, times[1:]):
        if t1 > t0:
            out.append(Phase("raise" if c > 0 else "lower" if c < 0 else "hold", float(t0), float(t1)))
    return out


@dataclass
class CycleFigures:
    configuration: Configuration
    energy: float                  # J over the cycle
    peak_power: float              # W
    phase_energy: list[float]      # J per phase of cycle_phases
    lowering_vibration: float      # Eq. 9.3 over the lowering step(s)
    stop_vibration: float          # Eq. 9.3 over stop_window after each stop, summed
    phase_travel: list[float]      # rad the section moved over each phase (to the next phase's start)
    run: LoopRun = field(repr=False)


def _energy_between(run: LoopRun, t0: float, t1: float) -> float:
    """Supply energy over [t0, t1]: the sampled running integral, from just before t0."""
    e = np.concatenate([[0.0], run.supply_energy])
    t = np.concatenate([[0.0], run.time])
    return float(np.interp(t1, t, e) - np.interp(t0, t, e))


def run_configuration(cfg: Configuration, profile: OperatorProfile, section: str, load: float,
                      supervisor: SupervisorConfig | None = None, delay_samples: int = 1,
                      stop_window: float = 1.5, highpass_hz: float = 0.5, seed: int = 1) -> CycleFigures:
    machine = load_machine(resolve_config(cfg.machine))
    schedule = None
    if cfg.schedule is not None:
        schedule = load_schedule(resolve_config(cfg.schedule), machine.section_names)
    run = run_closed_loop(machine, profile, schedule, load=load, supervisor=supervisor,
                          delay_samples=delay_samples, seed=seed)
    phases = cycle_phases(profile, section)
    tip = run.accelerometers[:, 0, 1]
    lowering = sum(integral_abs(run.time, tip, p.start, p.end, highpass_hz) for p in phases if p.kind == "lower")
    stops = [p.start for i, p in enumerate(phases) if p.kind == "hold" and i > 0 and phases[i - 1].kind != "hold"]
    stop_vib = sum(integral_abs(run.time, tip, s, min(s + stop_window, profile.duration), highpass_hz)
                   for s in stops)
    k = machine.section_names.index(section)
    angle = lambda t: float(np.interp(t, run.time, run.angles[:, k]))  # noqa: E731
    # a motion's travel counts to the end of the hold after it, where the boom has come to rest
    travel = [angle(phases[i + 1].end if i + 1 < len(phases) else p.end) - angle(p.start) if p.kind != "hold" else 0.0
              for i, p in enumerate(phases)]
    return CycleFigures(cfg, float(run.supply_energy[-1]), float(run.supply_power.max()),
                        [_energy_between(run, p.start, p.end) for p in phases], lowering, stop_vib, travel, run)


def plot_cycle(path, figures: list[CycleFigures], section_index: int, phases: list[Phase], title: str) -> None:
    """Supply power over the cycle for every configuration, the boom angle above (seed Fig. 56)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_a, ax_p) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True, gridspec_kw={"height_ratios": [1, 2]})
    for f in figures:
        lbl = f"{f.configuration.number}: {f.configuration.label} ({f.energy / 1e3:.1f} kJ)"
        ax_a.plot(f.run.time, np.degrees(f.run.angles[:, section_index]), lw=1)
        ax_p.plot(f.run.time, f.run.supply_power / 1e3, lw=0.8, label=lbl)
    for p in phases:
        for ax in (ax_a, ax_p):
            ax.axvline(p.start, color="0.8", lw=0.6)
        ax_a.text((p.start + p.end) / 2, 0.92, p.kind, transform=ax_a.get_xaxis_transform(), ha="center", fontsize=8)
    ax_a.set_ylabel("boom angle [deg]")
    ax_p.set_ylabel("supply power p_P Q_P [kW]")
    ax_p.set_xlabel("time [s]")
    ax_p.legend(fontsize=8)
    ax_a.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
