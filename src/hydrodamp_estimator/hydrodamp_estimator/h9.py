"""Block H9 (seed 4.2.7, Fig. 18 and 45): load mass and actuator motion from p_W and i_n.

Per sample: workport flows (block 1) -> chamber pressures and strokes per section (H8, blocks 2-3)
-> load mass (H7) from quasi-static stretches -> filtered stroke, rate, acceleration (7.5.3) -> boom
angles and the accelerometer reading at the tip (block 4, 6.4.4). H7 and H8 feed each other as in
Fig. 18: H8's hidden bore chamber is held by H7's load, H7 reads H8's strokes and pressures.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydrodamp_common.machine import Machine, piston_areas, section_geometry

from .actuator_position import ActuatorEstimator
from .chamber_pressure import MotionCase
from .kinematics import AccelerometerModel, StrokeAngleMap
from .load_mass import LoadMassEstimator
from .motion_filter import MotionFilter
from .valve_flow import WorkportFlowModel


@dataclass
class Estimate:
    stroke: np.ndarray          # m, per section (filtered)
    stroke_rate: np.ndarray     # m/s
    stroke_acc: np.ndarray      # m/s^2
    force: np.ndarray           # N, hydraulic force p_Ce A_e - p_Cr A_r
    angle: np.ndarray           # rad, published joint angles
    angle_rate: np.ndarray      # rad/s
    load_mass: float            # kg
    load_settled: bool
    cases: list[MotionCase]
    accelerometers: np.ndarray  # rows [f_along, f_across, omega] at the machine's accelerometer points


class H9Estimator:
    def __init__(self, machine: Machine, dt: float, sensors: str = "workport",
                 initial_angles: dict[str, float] | None = None, cutoff_hz: float = 12.0):
        self.machine, self.dt = machine, dt
        self.flows = WorkportFlowModel(machine, dt, sensors)
        self.kin = StrokeAngleMap(machine)
        self.accel = AccelerometerModel(machine)
        self.filter = MotionFilter(cutoff_hz, dt, n=len(machine.sections))
        # the load balance pairs torques with the filtered joint rate, late by the filter's delay at
        # the booms' ringing frequencies (2-5 Hz on the crane)
        self.load = LoadMassEstimator(machine, dt, omega_delay=round(self.filter.rate_delay_samples(3.0)))
        self.areas = [piston_areas(s.cylinder) for s in machine.sections]
        names = machine.section_names
        self.acc_points = [(names.index(a.link), a.position[0], a.position[1]) for a in machine.sensors.accelerometers]
        self.sections = []
        for s in machine.sections:
            g = section_geometry(s)
            ang = (initial_angles or {}).get(s.name, s.joint.initial)
            self.sections.append(ActuatorEstimator(machine, s, g.stroke_at(s.cylinder, ang - s.joint.angle_offset)))
        n = len(machine.sections)
        self._q_cache = None
        self._lever_cache = None
        self._strokes = np.zeros(n)
        self._qf, self._lf = np.zeros(n), np.zeros(n)
        self._v = np.zeros(len(machine.sections))

    def step(self, p_wr, p_wl, current, p_supply: float | None = None, p_tank: float | None = None) -> Estimate:
        p_wr = p_wr if type(p_wr) is np.ndarray else np.asarray(p_wr, float)
        p_wl = p_wl if type(p_wl) is np.ndarray else np.asarray(p_wl, float)
        current = current if type(current) is np.ndarray else np.asarray(current, float)
        q_r, q_l = self.flows.step(current, p_wr, p_wl, p_supply, p_tank)
        n = len(self.sections)
        if self._q_cache is None:           # angles and moment arms of the previous step's strokes
            self._cache([a.state.x for a in self.sections])
        q, levers = self._q_cache, self._lever_cache
        t0, t1 = self.load.gravity.torques(q)
        forces = np.zeros(n)
        eligible = None
        for k, act in enumerate(self.sections):
            a_e, a_r = self.areas[k]
            p_cr = act.state.p_cr if act.state.p_cr == act.state.p_cr else p_wr[k]
            p_static = (-(t0[k] + self.load.mass * t1[k]) / levers[k] + p_cr * a_r) / a_e
            st = act.step(q_r[k], q_l[k], p_wr[k], p_wl[k], self.flows.spool[k], self.dt, p_static)
            forces[k] = st.p_ce * a_e - st.p_cr * a_r
            if st.both_known and abs(t1[k]) > 1.0 and (eligible is None or abs(t1[k]) > abs(t1[eligible[0]])):
                eligible = (k, forces[k] * levers[k], st.x, levers[k], self._v[k] / levers[k])
        for k, act in enumerate(self.sections):
            self._strokes[k] = act.state.x
        self._cache(self._strokes)
        if eligible is None:
            self.load.update(q, 0, None)
        else:                                # torques of the step's start: the stroke moved < 0.2 mm
            self.load.update(q, *eligible, torques=(t0, t1))
        xf, v, a = self.filter.step(self._strokes)
        self._v = v
        qf, lf = self._qf, self._lf
        self.kin.evaluate(xf, qf, lf)
        qd = v / lf
        qdd = a / lf
        acc = np.empty((len(self.acc_points), 3))
        for j, pt in enumerate(self.acc_points):
            acc[j] = self.accel.read(qf, qd, qdd, *pt)
        return Estimate(xf, v, a, forces, qf + self.kin.offsets, qd, self.load.mass, self.load.settled,
                        [s.state.case for s in self.sections], acc)

    def _cache(self, strokes) -> None:
        q, lev = np.empty(len(self.sections)), np.empty(len(self.sections))
        self.kin.evaluate(np.asarray(strokes, float), q, lev)
        self._q_cache, self._lever_cache = q, lev
