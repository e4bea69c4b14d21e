"""The controller core on the simulated machine, in-process: what the tuner and the grid search run.

Each sample: the plant's sensor readings -> DampingController -> valve currents held for one sample.
The same cores run in the nodes; here there is no DDS and no executor jitter.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydrodamp_plant.machine import Machine
from hydrodamp_plant.operator_profile import OperatorProfile
from hydrodamp_plant.simulator import Simulator

from .controller import DampingController
from .gain_schedule import GainSchedule
from .supervisor import SupervisorConfig


@dataclass
class LoopRun:
    time: np.ndarray          # s
    angles: np.ndarray        # (k, N) published joint angles, rad (truth)
    commands: np.ndarray      # (k, N) operator lever
    currents: np.ndarray      # (k, N) valve currents sent
    p_wr: np.ndarray          # (k, N) Pa, readings
    p_wl: np.ndarray
    supply_energy: np.ndarray


def run_closed_loop(machine: Machine, profile: OperatorProfile, schedule: GainSchedule | None,
                    load: float = 0.0, dt: float = 0.002, noise: bool = True, seed: int = 1,
                    supervisor: SupervisorConfig | None = None) -> LoopRun:
    """``schedule`` None: open loop (the valve gets the lever). The load mass is given to the
    controller as known (the estimator's job is tested on its own)."""
    m = machine.with_load(load)
    sim = Simulator(m, seed=seed, noise=noise, initial_angles=profile.initial_angles or None)
    names = m.section_names
    ctl = None
    if schedule is not None:
        sup = supervisor or SupervisorConfig(recovery_hold_s=0.0, recovery_ramp_s=0.0)
        ctl = DampingController(names, dt, schedule, sup)
    n = int(round(profile.duration / dt))
    k = len(names)
    t, energy = np.empty(n), np.empty(n)
    ang, cmd, cur, pwr, pwl = (np.empty((n, k)) for _ in range(5))
    ages = np.zeros(k)
    for i in range(n):
        c = profile.command(i * dt, names)
        rd = sim.read_sensors()
        u = c if ctl is None else ctl.step(c, rd.p_wr, rd.p_wl, ages, load, 0.0)
        sim.step(u, dt)
        tr = sim.truth()
        t[i], energy[i] = sim.time, tr.supply_energy
        ang[i] = [s.angle for s in tr.sections]
        cmd[i], cur[i], pwr[i], pwl[i] = c, u, rd.p_wr, rd.p_wl
    return LoopRun(t, ang, cmd, cur, pwr, pwl, energy)
