"""The controller core on the simulated machine, in-process: what the tuner and the grid search run.

Each sample: the plant's sensor readings -> DampingController -> valve currents held for one sample.
The same cores run in the nodes; here there is no DDS and no executor jitter. ``delay_samples``
holds each command back that many samples more, to model a graph's sample-to-command latency
(bench/loop_latency.py measures it) when a result must carry over to the nodes.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hydrodamp_common.machine import Machine
from hydrodamp_common.operator_profile import OperatorProfile
from hydrodamp_controller.controller import DampingController
from hydrodamp_controller.gain_schedule import GainSchedule
from hydrodamp_controller.rest_watch import RestWatchConfig
from hydrodamp_controller.supervisor import Mode, SupervisorConfig
from hydrodamp_plant.simulator import make_simulator


@dataclass
class LoopRun:
    time: np.ndarray          # s
    angles: np.ndarray        # (k, N) published joint angles, rad (truth)
    commands: np.ndarray      # (k, N) operator lever
    currents: np.ndarray      # (k, N) valve currents sent
    p_wr: np.ndarray          # (k, N) Pa, readings
    p_wl: np.ndarray
    supply_energy: np.ndarray  # J since the start
    accelerometers: np.ndarray  # (k, A, 3) readings [f_along, f_across, omega] per accelerometer
    supply_power: np.ndarray   # W
    accelerometer_names: tuple = ()
    strokes: np.ndarray | None = None  # (k, N) cylinder strokes, m (truth)
    damping: np.ndarray | None = None  # (k, N) bool: the section's supervisor was damping (None: open loop)


def run_closed_loop(machine: Machine, profile: OperatorProfile, schedule: GainSchedule | None,
                    load: float = 0.0, dt: float = 0.002, noise: bool = True, seed: int = 1,
                    supervisor: SupervisorConfig | None = None, delay_samples: int = 0,
                    deadband: float | None = None, balance_at_rest: bool = True,
                    rest_watch: RestWatchConfig | None = None, plant: Callable | None = None,
                    watch_at_rest: bool = True) -> LoopRun:
    """``schedule`` None: open loop (the valve gets the lever). The load mass and the cylinder
    strokes are given to the controller as known (the estimator's job is tested on its own); the
    acceleration feedback gets the first accelerometer's second reading (across the boom on the crane,
    vertical on the wheel loader: its cab). ``deadband``: the compensators' soft dead band (signal
    units), the feedback's default if None. ``plant``: the machine the loop runs on, if not the
    description's own simulator - ``plant(load, seed, noise, initial_angles)`` returning an object
    stepped like one (hydrodamp_second_plant): the controller still knows only ``machine``.
    ``watch_at_rest`` False: the controller without its watch at rest (an analysis of the loop itself)."""
    m = machine.with_load(load)
    make = plant or (lambda _load, seed, noise, initial_angles: make_simulator(m, seed=seed, noise=noise,
                                                                               initial_angles=initial_angles))
    sim = make(load, seed, noise, profile.initial_angles or None)
    names = m.section_names
    ctl = None
    if schedule is not None:
        sup = supervisor or SupervisorConfig(recovery_hold_s=0.0, recovery_ramp_s=0.0)
        ctl = DampingController.for_machine(m, dt, schedule, sup, deadband=deadband, balance_at_rest=balance_at_rest,
                                            rest_watch=rest_watch, watch_at_rest=watch_at_rest)
    n = int(round(profile.duration / dt))
    k = len(names)
    t, energy, power = np.empty(n), np.empty(n), np.empty(n)
    ang, cmd, cur, pwr, pwl, strokes = (np.empty((n, k)) for _ in range(6))
    damping = np.zeros((n, k), bool) if ctl is not None else None
    acc = np.empty((n, len(m.sensors.accelerometers), 3))
    ages = np.zeros(k)
    pending = [np.zeros(k)] * delay_samples
    tr = sim.truth()
    for i in range(n):
        c = profile.command(i * dt, names)
        rd = sim.read_sensors()
        if ctl is None:
            u = c
        else:
            stroke = np.array([s.stroke for s in tr.sections])
            a = float(rd.accelerometers[0, 1]) if len(rd.accelerometers) else float("nan")
            u = ctl.step(c, rd.p_wr, rd.p_wl, ages, load, 0.0, stroke, 0.0, True, a, 0.0,
                         angles=[s.angle for s in tr.sections], p_supply=rd.p_supply)
        if delay_samples:
            pending.append(u)
            u = pending.pop(0)
        sim.step(u, dt)
        tr = sim.truth()
        t[i], energy[i], power[i] = sim.time, tr.supply_energy, tr.supply_power
        ang[i] = [s.angle for s in tr.sections]
        strokes[i] = [s.stroke for s in tr.sections]
        cmd[i], cur[i], pwr[i], pwl[i] = c, u, rd.p_wr, rd.p_wl
        acc[i] = rd.accelerometers
        if ctl is not None:
            damping[i] = [st.mode is Mode.DAMPING for st in ctl.status]
    return LoopRun(t, ang, cmd, cur, pwr, pwl, energy, acc, power,
                   tuple(a.name for a in m.sensors.accelerometers), strokes, damping)
