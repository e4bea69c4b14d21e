"""The damping controller of seed Fig. 27: i_n = C_n + H10(s/(s + w_HP) y), per section, scheduled.

Feedback signal y per section (the schedule's ``feedback``), in the units the gains are given in:

| feedback | y | unit |
|---|---|---|
| pressure | p_WR - p_WL, the section's workport pressure difference (the seed's main method) | MPa |
| raise_pressure | p_WR alone: one sensor is enough where p_WL A_L << p_WR A_R (the wheel loader, 10.1) | MPa |
| rod | the estimator's cylinder stroke (H9) | m |
| acceleration | the across-boom specific force of the tip accelerometer (the variant of seed 4.6) | m/s^2 |

The gains P*, I*, D* come from the gain schedule (Eq. 4.16) at the operating point (M_L, p_WR,
p_WL, |C_n|, joint angle when the lever last left zero), raise or lower table by the sign of the
operator command (the last non-zero sign while it is zero, so the stop after a raise keeps the raise
gains); a gain set live overrides the table.
A section with a boom angle compensator in the schedule (``angle_hold``, Fig. 80) adds its PI
correction towards the angle at which its lever returned to zero. Every section's output goes
through its :class:`SectionSupervisor`.

A schedule's ``valve_overlap`` (normalised current at which the valve's metering edges open) makes
a non-zero correction jump the overlap while the lever is inside it: with the lever at rest the
correction is all that can meter, and a small one would otherwise vanish in the spool's overlap (the
wheel loader rides with the lever at zero and a 5 % overlap). Zero corrections stay zero, so the
boom at rest still gets exactly zero current; a lever that meters on its own gets the correction as
it is. Its ``lowering_balance`` (gain_schedule.LoweringBalance) scales a lowering correction, in
the same condition, by the ratio of the valve's flow gains at the measured raise pressure, so the
correction moves as much oil down as up.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .boom_angle_compensator import BoomAngleCompensator
from .compensator import H10Compensator
from .gain_schedule import GainSchedule
from .supervisor import Mode, SectionSupervisor, SupervisorConfig, input_fault

FEEDBACK_SCALE = {"pressure": 1e-6, "raise_pressure": 1e-6, "rod": 1.0, "acceleration": 1.0}
# Soft dead band on the high-passed signal (signal units): about 5 sigma of the sensor noise
# (0.3 bar pressure, 0.05 m/s^2 accelerometer, ~0.1 mm estimated stroke), so noise alone gives
# exactly zero correction: the boom at rest with a zero command gets zero current.
FEEDBACK_DEADBAND = {"pressure": 0.15, "raise_pressure": 0.15, "rod": 5e-4, "acceleration": 0.25}


@dataclass(kw_only=True)
class InputLimits:
    timeout_s: float = 0.05                  # older inputs are stale
    load_timeout_s: float = 0.5              # M_L changes slowly: only a scheduling variable
    angle_timeout_s: float = 0.2             # the joint angle: latched for the schedule, slow for the angle hold
    pressure_min: float = -1e5               # Pa: the 0-500 bar sensors, with a bar of noise margin
    pressure_max: float = 500e5
    load_max: float = 5000.0                 # kg
    stroke_max: float = 10.0                 # m
    accel_max: float = 200.0                 # m/s^2


@dataclass
class SectionStatus:
    mode: Mode
    reason: str
    gains: np.ndarray = field(default_factory=lambda: np.zeros(3))
    in_table: bool = True
    correction: float = 0.0


class DampingController:
    def __init__(self, sections: list[str], dt: float, schedule: GainSchedule,
                 supervisor: SupervisorConfig | None = None, limits: InputLimits | None = None,
                 deadband: float | None = None):
        missing = [s for s in sections if s not in schedule.tables]
        if missing:
            raise ValueError(f"gain schedule has no tables for section {missing[0]}")
        self.sections, self.dt, self.schedule = list(sections), dt, schedule
        self.limits = limits or InputLimits()
        cfg = supervisor or SupervisorConfig()
        db = FEEDBACK_DEADBAND[schedule.feedback] if deadband is None else deadband
        self.compensators = [H10Compensator(dt, schedule.hp_cutoff_hz, deadband=db, lowpass_hz=schedule.lp_cutoff_hz)
                             for _ in sections]
        self.overlap = schedule.valve_overlap
        self.balance = schedule.lowering_balance
        self.supervisors = [SectionSupervisor(cfg, dt) for _ in sections]
        self.overrides: dict[tuple[str, str], np.ndarray] = {}
        self.status = [SectionStatus(Mode.FALLBACK, s.reason) for s in self.supervisors]
        self._direction = ["raise"] * len(sections)
        self._labels = [(f"{n} raise pressure", f"{n} lower pressure") for n in sections]   # not per sample
        self._point = np.zeros(5)
        self.needs_load = any("load_kg" in t.axes for d in schedule.tables.values() for t in d.values())
        self.holds = [BoomAngleCompensator(schedule.angle_hold[s], dt) if schedule.angle_hold and s in schedule.angle_hold
                      else None for s in sections]
        self.needs_angle = (any("angle_deg" in t.axes for d in schedule.tables.values() for t in d.values())
                            or any(h is not None for h in self.holds))
        self._latched_angle = np.full(len(sections), math.nan)
        self._last_command = np.zeros(len(sections))
        self.feedback = schedule.feedback
        self.scale = FEEDBACK_SCALE[self.feedback]
        # load the compiled lookup now: its first call reads numba's cache (up to a second in a new
        # process), which in a node must not happen on the first sample with the lever moving
        for dirs in schedule.tables.values():
            for t in dirs.values():
                t.lookup(self._point)

    def set_override(self, section: str, direction: str, gains: np.ndarray | None) -> None:
        """Gains set live (ROS parameters): used instead of the table until cleared with None."""
        if gains is None:
            self.overrides.pop((section, direction), None)
        else:
            self.overrides[(section, direction)] = np.asarray(gains, float).copy()

    def leaves_zero(self, command) -> bool:
        """Whether this command moves a lever off zero: the sample at which a schedule over
        ``angle_deg`` latches the angle (a node converts its newest estimate just then)."""
        c = np.asarray(command, float)
        return bool(np.any((c != 0.0) & (self._last_command == 0.0)))

    def step(self, command, p_raise, p_lower, pressure_age, load_mass: float = 0.0, load_age: float = math.inf,
             stroke=None, estimate_age: float = math.inf, estimate_valid: bool = False,
             accel: float = math.nan, accel_age: float = math.inf, open_loop: bool = False,
             angles=None) -> np.ndarray:
        """One control period. Arrays are per section (SI); ages in s since the input's sample.

        ``angles``: the sections' joint angles (rad, the estimator's, as old as ``estimate_age``),
        needed only by a schedule over ``angle_deg``."""
        lim = self.limits
        out = np.empty(len(self.sections))
        load_fault = None
        if self.needs_load:
            load_fault = input_fault("load mass", load_mass, load_age, lim.load_timeout_s, 0.0, lim.load_max)
        for k, name in enumerate(self.sections):
            c = float(command[k])
            leaves_zero = c != 0.0 and self._last_command[k] == 0.0
            raise_label, lower_label = self._labels[k]
            fault = input_fault(raise_label, p_raise[k], pressure_age[k], lim.timeout_s, lim.pressure_min, lim.pressure_max)
            if fault is None and self.feedback != "raise_pressure":
                fault = input_fault(lower_label, p_lower[k], pressure_age[k], lim.timeout_s, lim.pressure_min, lim.pressure_max)
            fault = fault or load_fault
            if self.needs_angle and fault is None:
                ang = math.nan if angles is None else float(angles[k])
                fault = input_fault("estimated joint angle", ang, estimate_age, lim.angle_timeout_s, -2 * math.pi, 2 * math.pi)
                # the angle axis is the angle at which the lever left zero, held through the motion
                # and the stop after it: the gains tuned for a motion from there (tuner episodes)
                if fault is None and (leaves_zero or math.isnan(self._latched_angle[k])):
                    self._latched_angle[k] = ang
            self._last_command[k] = c
            if self.feedback == "pressure":
                y = (p_raise[k] - p_lower[k]) * self.scale
            elif self.feedback == "raise_pressure":
                y = p_raise[k] * self.scale
            elif self.feedback == "rod":
                x = math.nan if stroke is None else float(stroke[k])
                fault = fault or input_fault("estimated stroke", x, estimate_age, lim.timeout_s, 0.0, lim.stroke_max)
                if fault is None and not estimate_valid:
                    fault = "estimator reports its estimate invalid"
                y = x
            else:
                fault = fault or input_fault("tip acceleration", accel, accel_age, lim.timeout_s, -lim.accel_max, lim.accel_max)
                y = accel
            previous = self._direction[k]
            if c > 0.0:
                self._direction[k] = "raise"
            elif c < 0.0:
                self._direction[k] = "lower"
            direction = self._direction[k]
            # a new motion - the lever leaving zero, or reversing - takes its table's gains at once
            # (the supervisor's slew limit keeps the correction continuous): ramping from the gains
            # of the lever at rest or of the other direction would run the motion's first 0.2 s,
            # where most of its vibration is, on gains nobody tuned for it
            starts = leaves_zero or direction != previous
            st = self.status[k]
            comp = self.compensators[k]
            if fault is None:
                over = self.overrides.get((name, direction))
                if over is None:
                    self._point[0] = load_mass
                    self._point[1] = p_raise[k]
                    self._point[2] = p_lower[k] if self.feedback != "raise_pressure" else 0.0
                    self._point[3] = abs(c)
                    if self.needs_angle:
                        self._point[4] = self._latched_angle[k]
                    gains, st.in_table = self.schedule.tables[name][direction].lookup(self._point)
                else:
                    gains, st.in_table = over, True
                comp.set_gains(gains, immediately=starts or not self.supervisors[k].healthy)
                u = comp.step(y)
                if u != 0.0 and abs(c) < self.overlap:        # the lever at rest: the correction meters alone
                    if u < 0.0 and self.balance is not None:
                        u *= self.balance.factor(float(p_raise[k]))
                    u += math.copysign(self.overlap, u)
                if self.holds[k] is not None:
                    u += self.holds[k].step(c, float(angles[k]))
            else:
                # the hold keeps its target through a fault: re-latching after it would ratchet the
                # carry angle down by whatever the boom sagged meanwhile
                comp.reset()
                u = 0.0
            out[k] = self.supervisors[k].step(c, u, fault, open_loop)
            st.mode, st.reason = self.supervisors[k].mode, self.supervisors[k].reason
            st.gains, st.correction = comp.gains.copy(), out[k] - min(max(c, -1.0), 1.0)
        return out
