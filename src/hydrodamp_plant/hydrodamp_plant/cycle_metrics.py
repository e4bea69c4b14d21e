"""Running an operator profile in-process, and the figures of a test cycle (seed 7.1, Fig. 51).

Figures: peak-to-peak of the boom-angle oscillation after each sudden stop (and its frequency), and
the energy drawn from the supply over the cycle. They take plain arrays so that the demo computes
them the same way from what the plant node published.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydrodamp_common.machine import Machine
from hydrodamp_common.operator_profile import OperatorProfile

from .simulator import Simulator


@dataclass
class Run:
    time: np.ndarray            # s
    angles: np.ndarray          # (k, N) published joint angles, rad
    commands: np.ndarray        # (k, N) valve currents
    p_wr: np.ndarray            # (k, N) Pa, truth
    p_wl: np.ndarray
    supply_energy: np.ndarray   # J since start


def run_profile(machine: Machine, profile: OperatorProfile, noise: bool = False, sample: float = 0.002,
                seed: int = 0, load: float | None = None) -> Run:
    """Open loop: the operator's C_n drive the valves directly, sampled every ``sample`` s.

    ``load`` (kg) overrides the profile's load, which overrides the machine description's.
    """
    load = profile.load if load is None else load
    if load is not None:
        machine = machine.with_load(load)
    sim = Simulator(machine, seed=seed, noise=noise, initial_angles=profile.initial_angles or None)
    names = machine.section_names
    n = int(round(profile.duration / sample))
    t = np.empty(n)
    ang, cmd, pwr, pwl = (np.empty((n, len(names))) for _ in range(4))
    energy = np.empty(n)
    for i in range(n):
        c = profile.command(i * sample, names)
        sim.step(c, sample)
        tr = sim.truth()
        t[i] = sim.time
        ang[i] = [s.angle for s in tr.sections]
        pwr[i] = [s.p_wr for s in tr.sections]
        pwl[i] = [s.p_wl for s in tr.sections]
        cmd[i] = c
        energy[i] = tr.supply_energy
    return Run(t, ang, cmd, pwr, pwl, energy)


@dataclass
class StopOscillation:
    stop_time: float
    peak_to_peak_deg: float
    frequency_hz: float


def oscillation_after(t: np.ndarray, angle: np.ndarray, t_stop: float, settle: float = 0.25,
                      window: float = 2.5, t_next: float = float("inf")) -> StopOscillation:
    """Oscillation of ``angle`` (rad) in [t_stop + settle, min(t_stop + settle + window, t_next)].

    ``t_next`` is the operator's next lever step: what follows it is commanded motion, not the stop.
    The slow drift is removed by a linear fit; the frequency is that of the largest FFT peak of the
    Hann-windowed residual (0.5-20 Hz).
    """
    sel = (t >= t_stop + settle) & (t <= min(t_stop + settle + window, t_next))
    if sel.sum() < 16:
        return StopOscillation(t_stop, float("nan"), float("nan"))
    tt, a = t[sel], np.degrees(angle[sel])
    resid = a - np.polyval(np.polyfit(tt, a, 1), tt)
    dt = float(np.median(np.diff(tt)))
    nfft = 1 << int(np.ceil(np.log2(len(resid) * 8)))
    spec = np.abs(np.fft.rfft(resid * np.hanning(len(resid)), nfft))
    freq = np.fft.rfftfreq(nfft, dt)
    band = (freq >= 0.5) & (freq <= 20.0)
    f_peak = float(freq[band][np.argmax(spec[band])])
    return StopOscillation(t_stop, float(np.ptp(a)), f_peak)


def next_step_times(t: np.ndarray, lever: np.ndarray, stops) -> list[float]:
    """For each stop, the time of the next lever step (|C_n| > 0.5), or +inf."""
    moving = t[np.abs(lever) > 0.5]
    return [float(moving[moving > ts][0]) if np.any(moving > ts) else float("inf") for ts in stops]


def stop_oscillations(run: Run, stops, section: int) -> list[StopOscillation]:
    nxt = next_step_times(run.time, run.commands[:, section], stops)
    return [oscillation_after(run.time, run.angles[:, section], ts, t_next=tn) for ts, tn in zip(stops, nxt)]
