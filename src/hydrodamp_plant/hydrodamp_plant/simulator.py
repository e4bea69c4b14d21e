"""In-process simulator: the machine model advanced sample by sample, with truth and sensor readings.

This is the core that the plant node, the tuner's in-process backend and the benchmarks all drive:

    sim = Simulator(load_machine("config/crane.yaml"))
    for k in range(n):
        sim.step(command, 0.002)          # normalised valve currents, held for one sample
        truth, reading = sim.truth(), sim.read_sensors()
"""
from __future__ import annotations

import numpy as np

from hydrodamp_common.machine import Machine, section_geometry

from . import boom_model as bm
from .loader_dynamics import LoaderSimulator
from .sensors import Reading, SensorModel
from .truth import SectionTruth, Truth


class Simulator:
    """Fixed-step RK4 of :mod:`boom_model` with the valve currents held over each call to step()."""

    def __init__(self, machine: Machine, seed: int | None = 0, noise: bool = True,
                 initial_angles: dict[str, float] | None = None):
        self.machine = machine
        self.params, self.section_params = bm.pack(machine)
        self.dt = machine.integration.step
        self.n = len(machine.sections)
        self.geometry = [section_geometry(s) for s in machine.sections]
        names = machine.section_names
        self._acc = np.array([[names.index(a.link), a.position[0], a.position[1]]
                              for a in machine.sensors.accelerometers], float).reshape(-1, 3)
        self.sensors = SensorModel(machine.sensors, seed=seed, enabled=noise)
        self.initial_angles = initial_angles
        self.command = np.zeros(self.n)
        self._sec_out = np.zeros((self.n, bm.NO))
        self._acc_out = np.zeros((len(self._acc), 3))
        self.reset()

    # -- control -----------------------------------------------------------------------------
    def reset(self, initial_angles: dict[str, float] | None = None) -> None:
        """Back to the configured (or given) initial state at rest; clears time and energy."""
        if initial_angles is not None:
            self.initial_angles = initial_angles
        self.state = bm.initial_state(self.machine, self.initial_angles)
        self.time = 0.0
        self._energy = self.n * bm.NS + bm.G_ENERGY
        self._power = 0.0
        self.command[:] = 0.0
        self.sensors.reset()
        self._outputs_fresh = False

    def step(self, command, duration: float) -> None:
        """Advance by ``duration`` seconds with the given normalised currents (clamped to [-1, 1])."""
        self.command[:] = np.clip(np.asarray(command, float), -1.0, 1.0)
        steps = max(1, int(round(duration / self.dt)))
        e0 = self.state[self._energy]
        bm.advance(self.state, self.command, self.params, self.section_params, duration / steps, steps)
        self._power = (self.state[self._energy] - e0) / duration
        self.time += duration
        self._outputs_fresh = False

    def invalidate(self) -> None:
        """After ``state``, ``time`` or ``command`` were set from outside: outputs are recomputed."""
        self._outputs_fresh = False

    def _outputs(self) -> None:
        """Truth outputs of the current state, evaluated once however many readers ask."""
        if not self._outputs_fresh:
            bm.outputs(self.state, self.command, self.params, self.section_params, self._acc,
                       self._sec_out, self._acc_out)
            self._outputs_fresh = True

    # -- observation -------------------------------------------------------------------------
    def truth(self) -> Truth:
        self._outputs()
        o = self._sec_out
        secs = [SectionTruth(o[k, bm.O_Q] + self.geometry[k].angle_offset, o[k, bm.O_QD], o[k, bm.O_QDD],
                             o[k, bm.O_X], o[k, bm.O_XD], o[k, bm.O_PWR], o[k, bm.O_PWL],
                             o[k, bm.O_PCR], o[k, bm.O_PCL], o[k, bm.O_F], o[k, bm.O_TAU]) for k in range(self.n)]
        g = self.n * bm.NS
        pp = self.state[g + bm.G_PP]
        # the supply's power over the last step: p_P Q_P on a constant-flow supply, p_P times what
        # the sections took on a load-sensing one (the energy state integrates either)
        power = pp * self.machine.supply.flow if self.machine.supply.kind == "constant_flow" else self._power
        return Truth(self.time, secs, pp, self.machine.supply.tank_pressure,
                     power, self.state[g + bm.G_ENERGY], self._acc_out.copy())

    def read_sensors(self) -> Reading:
        """Sensor readings from the lagged pressures (the lag is part of the ODE) and accelerometers."""
        x = self.state
        idx = np.arange(self.n) * bm.NS
        g = self.n * bm.NS
        self._outputs()
        return self.sensors.read(x[idx + bm.S_WR], x[idx + bm.S_WL], x[g + bm.G_SP],
                                 self.machine.supply.tank_pressure, self._acc_out)

    def angles(self) -> np.ndarray:
        """Published joint angles (rad) straight from the state, cheaper than truth()."""
        idx = np.arange(self.n) * bm.NS
        return self.state[idx + bm.Q] + np.array([geo.angle_offset for geo in self.geometry])

    def measured_angles(self) -> np.ndarray:
        """The joint angles (rad) as the description's angle sensors (``sensors.angles``) read them."""
        return self.sensors.angles(self.angles())



def make_simulator(machine, seed: int | None = 0, noise: bool = True, initial_angles: dict[str, float] | None = None):
    """The simulator for a machine description: the crane's :class:`Simulator`, or the wheel loader's
    :class:`~hydrodamp_plant.loader_dynamics.LoaderSimulator` (same interface)."""
    if getattr(machine, "kind", "") == "wheel_loader":
        return LoaderSimulator(machine, seed=seed, noise=noise, initial_angles=initial_angles)
    return Simulator(machine, seed=seed, noise=noise, initial_angles=initial_angles)
