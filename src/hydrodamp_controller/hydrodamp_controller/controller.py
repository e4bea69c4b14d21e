"""The damping controller of seed Fig. 27, per section, scheduled: i_n = V(C_n, H10(s/(s + w_HP) y)).

Feedback signal y per section (the schedule's ``feedback``), in the units the gains are given in:

| feedback | y | unit |
|---|---|---|
| pressure | p_WR - p_WL, the section's workport pressure difference (the seed's main method) | MPa |
| raise_pressure | p_WR alone: one sensor is enough where p_WL A_L << p_WR A_R (the wheel loader, 10.1) | MPa |
| rod | the estimator's cylinder stroke (H9) | m |
| acceleration | the across-boom specific force of the tip accelerometer (the variant of seed 4.6) | m/s^2 |

H10's output is a demand for metered opening Delta m (a share of the valve's full opening) that
:mod:`valve_command` turns into the coil current through the section's metering map V from the
machine description: with the lever at rest the correction jumps the overlap, at the saturated
top it acts at once, and a zero correction passes the lever as it is (exactly zero current for a
boom at rest with a zero lever). The supervisor limits Delta m (authority, slew) before it is shaped.

The gains P*, I*, D* come from the gain schedule (Eq. 4.16) at the operating point (M_L, p_WR,
p_WL, |C_n|, joint angle when the lever last left zero): the raise or lower table by the sign of
the operator command while the lever moves; once it is back at zero the schedule's
``rest_after_raise`` / ``rest_after_lower`` table if it has one (the stop), else the last
direction's table (the stop after a raise keeps the raise gains). A gain set live overrides the
table it is set for (moving or rest). A new motion (the lever leaving zero or reversing) and a stop (the lever returning to
zero onto a rest table) take their table's gains at once; otherwise gains ramp (bumpless).

A section with a boom angle compensator in the schedule (``angle_hold``, Fig. 80) adds its PI
demand towards the angle at which its lever returned to zero. A schedule's ``lowering_balance``
(gain_schedule.LoweringBalance) scales a lowering demand while the lever is inside the overlap by
the ratio of the valve's flow gains at the measured raise pressure, so the correction moves as
much oil down as up. With the lever at rest :mod:`rest_watch` holds the correction to the release
position and withdraws it when the boom travels, creeps or the correction keeps metering one way
(on the machine's angle sensor, else the estimator's angle). Every section's output goes through its
:class:`SectionSupervisor`, and its
workport readings through :mod:`hydrodamp_common.sensor_plausibility` (a frozen or contradictory
reading is a fault, like a stale one).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hydrodamp_common.sensor_plausibility import PlausibilityConfig, SectionPlausibility  # noqa: F401 - the type of ``plausibility``
from hydrodamp_common.sensor_plausibility import config_for as plausibility_config

from .boom_angle_compensator import BoomAngleCompensator
from .compensator import H10Compensator
from .gain_schedule import GainSchedule
from .rest_watch import RestWatch, RestWatchConfig
from .supervisor import Mode, SectionSupervisor, SupervisorConfig, input_fault
from .valve_command import MeteringMap, metering_maps

FEEDBACK_SCALE = {"pressure": 1e-6, "raise_pressure": 1e-6, "rod": 1.0, "acceleration": 1.0}
# Soft dead band on the high-passed signal (signal units): about 5 sigma of the sensor noise
# (0.3 bar pressure, 0.05 m/s^2 accelerometer, ~0.1 mm estimated stroke), so noise alone gives
# exactly zero correction: the boom at rest with a zero command gets zero current.
FEEDBACK_DEADBAND = {"pressure": 0.15, "raise_pressure": 0.15, "rod": 5e-4, "acceleration": 0.25}

# Quiet at rest. With the lever at rest every non-zero demand jumps the valve's overlap, and the main
# spool (zeta 0.8) overshoots such a step by exp(-pi zeta / sqrt(1 - zeta^2)) = 1.5 % of it: a demand
# below that share of the overlap asks for less than the overshoot opens, and near the dead band such
# demands kept a small limit cycle going at the metering edge (measured on the excavator: thousands
# of non-zero commands in the seconds after a damped stop). So at rest a demand below
# SPOOL_OVERSHOOT x overlap is zero, and once the demand has been zero for QUIET_S the correction
# restarts only when the high-passed signal exceeds RESTART_DEADBANDS times the dead band (a new
# disturbance, not the tail of the last one); a lever that moves re-arms it.
SPOOL_OVERSHOOT = 0.015
QUIET_S = 0.3
RESTART_DEADBANDS = 3.0

# Hard limit on the valve current's step per sample with the lever held, fixed in the code and raised
# by no parameter: beyond the metering edges the current moves by at most METERING_STEP of full
# current from one sample to the next (metering_distance: the overlap, where the spool meters
# nothing, counts as no distance, so a correction may still jump it at rest and reverse from one
# edge to the other in one sample, which the stop needs). What it cuts is a slam from deep in one
# direction to deep in the other (seen at 1.17 of full current in one sample with a live authority
# and slew far above the shipped ones). Shipped settings never reach it: 20 /s of opening is 0.04
# of opening per 2 ms sample. A limit of the raw current instead (the overlap plus 0.1) delayed the
# open-centre crane's raising corrections at rest, whose current must first close the centre
# bypass, behind its lowering ones, and the boom crept 0.13 deg after a stop (0.05 without).
# Exempt: the lever's own move, and the correction's removal (a fault's pass-through, open loop),
# which must act in the sample it is decided in.
METERING_STEP = 0.5


def metering_distance(shaper: MeteringMap, i: float) -> float:
    """The current beyond the metering edge it is on (signed): 0 inside the overlap, where the spool
    meters nothing; |i| - start beyond it."""
    if i > shaper.raise_edge.start:
        return i - shaper.raise_edge.start
    if i < -shaper.lower_edge.start:
        return i + shaper.lower_edge.start
    return 0.0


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
    correction: float = 0.0          # current sent minus the lever
    table: str = "raise"             # the gain table in use
    withdrawn: str | None = None     # why the rest watch withdrew the correction (None: it has not)


def _floats(a):
    """A per-section array as a list of Python floats (None stays None)."""
    if a is None:
        return None
    return a.tolist() if isinstance(a, np.ndarray) else [float(v) for v in a]


class DampingController:
    def __init__(self, sections: list[str], dt: float, schedule: GainSchedule,
                 supervisor: SupervisorConfig | None = None, limits: InputLimits | None = None,
                 deadband: float | None = None, maps: list[MeteringMap] | None = None,
                 plausibility: list[PlausibilityConfig] | None = None, rest_watch: RestWatchConfig | None = None,
                 watch_at_rest: bool = True):
        """``maps``: each section's metering map (valve_command.metering_maps of the machine
        description); None: an opening linear in the current beyond the schedule's ``valve_overlap``.
        ``plausibility``: each section's sensor-plausibility settings (sensor_plausibility.config_for);
        None: no plausibility checks (a core fed with synthetic signals); :meth:`for_machine`, which
        the node and the in-process loop use, always sets them. ``rest_watch``: the bounds of the
        watch on the boom at rest (:mod:`rest_watch`), the schedule's or the defaults if None;
        ``watch_at_rest`` False runs without it - only for an analysis of the loop itself (the tuner's
        stability check asks whether a rest table is stable, which the watch would hide by
        withdrawing it); no node parameter reaches it."""
        missing = [s for s in sections if s not in schedule.tables]
        if missing:
            raise ValueError(f"gain schedule has no tables for section {missing[0]}")
        n = len(sections)
        self.sections, self.dt, self.schedule = list(sections), dt, schedule
        self.limits = limits or InputLimits()
        cfg = supervisor or SupervisorConfig()
        db = FEEDBACK_DEADBAND[schedule.feedback] if deadband is None else deadband
        self.compensators = [H10Compensator(dt, schedule.hp_cutoff_hz, deadband=db, lowpass_hz=schedule.lp_cutoff_hz)
                             for _ in sections]
        self.maps = maps if maps is not None else [MeteringMap.linear(schedule.valve_overlap) for _ in sections]
        if len(self.maps) != n:
            raise ValueError(f"{len(self.maps)} metering maps for {n} sections")
        # the maps of a machine description balance the flows at rest themselves (valve_command);
        # a schedule's lowering_balance acts only for a controller built without one
        self.balance = schedule.lowering_balance if all(m.at_rest is None for m in self.maps) else None
        self.supervisors = [SectionSupervisor(cfg, dt) for _ in sections]
        self.watches = [RestWatch(rest_watch or schedule.rest_watch or RestWatchConfig(), dt) if watch_at_rest else None
                        for _ in sections]
        self.overrides: dict[tuple[str, str], np.ndarray] = {}
        self.status = [SectionStatus(Mode.FALLBACK, s.reason) for s in self.supervisors]
        self._direction = ["raise"] * n
        self._table = ["raise"] * n
        self._labels = [(f"{s} raise pressure", f"{s} lower pressure") for s in sections]   # not per sample
        self.plausibility = (None if plausibility is None else
                             [SectionPlausibility(c, lb) for c, lb in zip(plausibility, self._labels)])
        self._sent = np.zeros(n)
        self._point = np.zeros(5)
        tables = [t for d in schedule.tables.values() for t in d.values()]
        self.needs_load = any("load_kg" in t.axes for t in tables)
        self.holds = [BoomAngleCompensator(schedule.angle_hold[s], dt) if schedule.angle_hold and s in schedule.angle_hold
                      else None for s in sections]
        self.needs_angle = any("angle_deg" in t.axes for t in tables) or any(h is not None for h in self.holds)
        self._latched_angle = np.full(n, math.nan)
        self._last_command = np.zeros(n)
        self._quiet_s = np.zeros(n)            # how long the demand has been zero with the lever at rest
        self._restart = db * RESTART_DEADBANDS
        self._min_demand = [SPOOL_OVERSHOOT * max(m.overlap(1.0), m.overlap(-1.0)) for m in self.maps]
        self._previous = [(0.0, 0.0)] * n      # (lever, current sent), last sample
        self.feedback = schedule.feedback
        self.scale = FEEDBACK_SCALE[self.feedback]
        # load the compiled lookup now: its first call reads numba's cache (up to a second in a new
        # process), which in a node must not happen on the first sample with the lever moving
        for t in tables:
            t.lookup(self._point)

    @classmethod
    def for_machine(cls, machine, dt: float, schedule: GainSchedule, supervisor: SupervisorConfig | None = None,
                    limits: InputLimits | None = None, deadband: float | None = None,
                    balance_at_rest: bool = True, rest_watch: RestWatchConfig | None = None,
                    watch_at_rest: bool = True) -> "DampingController":
        """The controller for a machine description: its sections, their metering maps (the
        schedule's ``valve_overlap`` as an override of the edges' overlap; ``balance_at_rest`` False
        leaves the flows at rest unbalanced, to show what the balance is for) and the plausibility
        checks' settings from its sensors and valves."""
        overlap = schedule.valve_overlap or None
        maps = metering_maps(machine, overlap)
        if not balance_at_rest:
            maps = [MeteringMap(m.raise_edge, m.lower_edge) for m in maps]
        return cls(machine.section_names, dt, schedule, supervisor, limits, deadband, maps,
                   [plausibility_config(machine, k) for k in range(len(machine.sections))], rest_watch, watch_at_rest)

    def set_rest_watch(self, cfg: RestWatchConfig) -> None:
        """New bounds for the watch at rest (a live parameter): they apply from the next release."""
        for w in self.watches:
            if w is not None:
                w.cfg = cfg

    def set_override(self, section: str, table: str, gains: np.ndarray | None) -> None:
        """Gains set live (ROS parameters) for one of the section's tables (raise, lower, or a rest
        table the schedule has): used instead of the table until cleared with None."""
        if table not in self.schedule.tables[section]:
            raise ValueError(f"{section} has no {table} table in its schedule")
        if gains is None:
            self.overrides.pop((section, table), None)
        else:
            self.overrides[(section, table)] = tuple(float(v) for v in gains)

    def _quiet_at_rest(self, k: int, u: float, high_passed: float, starts: bool) -> float:
        """The demand with the lever at rest, quieted (see SPOOL_OVERSHOOT, QUIET_S)."""
        if starts:
            self._quiet_s[k] = 0.0
        if abs(u) < self._min_demand[k]:
            u = 0.0
        if self._quiet_s[k] >= QUIET_S and abs(high_passed) <= self._restart:
            return 0.0
        if u == 0.0:
            self._quiet_s[k] += self.dt
        else:
            self._quiet_s[k] = 0.0
        return u

    def _limit_step(self, k: int, lever: float, current: float) -> float:
        """The current sent: with the lever held, at most METERING_STEP from the last sample's in
        :func:`metering_distance`, unless the correction is removed (the current is the lever's)."""
        last_lever, last = self._previous[k]
        out = current
        if current != lever and lever == last_lever:
            m = self.maps[k]
            z0, z1 = metering_distance(m, last), metering_distance(m, current)
            if abs(z1 - z0) > METERING_STEP:
                z = z0 + math.copysign(METERING_STEP, z1 - z0)
                out = m.raise_edge.start + z if z > 0.0 else (-m.lower_edge.start + z if z < 0.0 else lever)
        self._previous[k] = (lever, out)
        return out

    def leaves_zero(self, command) -> bool:
        """Whether this command moves a lever off zero: the sample at which a schedule over
        ``angle_deg`` latches the angle (a node converts its newest estimate just then)."""
        c = np.asarray(command, float)
        return bool(np.any((c != 0.0) & (self._last_command == 0.0)))

    def step(self, command, p_raise, p_lower, pressure_age, load_mass: float = 0.0, load_age: float = math.inf,
             stroke=None, estimate_age: float = math.inf, estimate_valid: bool = False,
             accel: float = math.nan, accel_age: float = math.inf, open_loop: bool = False,
             angles=None, p_supply: float | None = None, sample_fault: str | None = None,
             section_faults=None, sensed_angles=None, sensed_age: float = math.inf) -> np.ndarray:
        """One control period. Arrays are per section (SI); ages in s since the input's sample.
        ``sample_fault``: why the node cannot use this pressure sample as a whole (its stamp), which
        sends every section to pass-through like a fault of its own inputs; ``section_faults``: per
        section, why its valve cannot be trusted with a correction (its driver's feedback), or None.

        ``angles``: the sections' joint angles (rad, the estimator's, as old as ``estimate_age``),
        for a schedule over ``angle_deg`` and the watch at rest; ``sensed_angles``: the machine's
        angle sensors' (as old as ``sensed_age``), which the watch prefers. ``p_supply`` (Pa): the
        supply pressure if it is measured, for the plausibility check of the workports it feeds."""
        lim = self.limits
        out = np.empty(len(self.sections))
        # Python floats from here on: arithmetic on numpy scalars costs several times as much, and
        # this loop runs per section at 500 Hz (bench/controller_step.py)
        command, p_raise, p_lower, pressure_age = (_floats(a) for a in (command, p_raise, p_lower, pressure_age))
        angles, stroke = _floats(angles), _floats(stroke)
        load_fault = None
        if self.needs_load:
            load_fault = input_fault("load mass", load_mass, load_age, lim.load_timeout_s, 0.0, lim.load_max)
        for k, name in enumerate(self.sections):
            c = command[k]
            c = min(max(c, -1.0), 1.0) if c == c else 0.0      # a NaN lever is neutral, as at the valve driver
            leaves_zero = c != 0.0 and self._last_command[k] == 0.0
            self._last_command[k] = c
            pr, pl = p_raise[k], p_lower[k]
            # 1. inputs and supervision
            fault = (sample_fault or (section_faults[k] if section_faults is not None else None)
                     or self._input_fault(k, pr, pl, pressure_age[k], p_supply) or load_fault)
            if self.needs_angle and fault is None:
                fault = self._latch_angle(k, angles, estimate_age, leaves_zero)
            y, fault = self._feedback_signal(k, pr, pl, stroke, estimate_age, estimate_valid, accel, accel_age, fault)
            # 2. schedule lookup
            table, starts = self._select_table(k, c, leaves_zero)
            st = self.status[k]
            comp = self.compensators[k]
            if fault is None:
                gains, st.in_table = self._gains(name, table, load_mass, pr, pl, c, self._latched_angle[k])
                comp.set_gains(gains, immediately=starts or not self.supervisors[k].healthy)
                # 3. compensator
                u = self._correction(k, comp.step(y), c, pr, starts, angles)
            else:
                # the hold keeps its target through a fault: re-latching after it would ratchet the
                # carry angle down by whatever the boom sagged meanwhile
                comp.reset()
                u = 0.0
            # 4. shaping and limits
            watch = self.watches[k]
            if c == 0.0 and watch is not None:
                # after the quieting: a demand the hold cuts still counts as a demand there, so the
                # correction is not taken for quiet while the boom swings out of the band (held before
                # it, the excavator's 45 deg / 0 kg stop after a lowering ended 0.35 deg off the open loop's)
                u = watch.hold(u)
            dm = self.supervisors[k].limited(u, fault, open_loop)
            if watch is not None:
                share = watch.step(c, self._watched_angle(k, angles, estimate_age, sensed_angles, sensed_age), dm or 0.0)
                if dm is not None and share < 1.0:
                    dm *= share
            out[k] = self._limit_step(k, c, c if dm is None else self.maps[k].command(c, dm, pr))
            self._sent[k] = out[k]
            st.mode, st.reason, st.table = self.supervisors[k].mode, self.supervisors[k].reason, table
            st.withdrawn = watch.reason if watch is not None else None
            if st.withdrawn is not None and self.supervisors[k].healthy:
                st.reason = st.withdrawn
            st.gains, st.correction = comp.gains, out[k] - c
        return out

    def _watched_angle(self, k: int, angles, estimate_age: float, sensed=None, sensed_age: float = math.inf) -> float | None:
        """The joint angle the rest watch may trust this sample: the machine's angle sensor's if it
        has one and it is fresh, else the estimator's (H9: integrated through the description's
        valve model, which a valve it does not describe exactly leads astray while the correction
        meters), else None."""
        for source, age in ((sensed, sensed_age), (angles, estimate_age)):
            if source is not None and age <= self.limits.angle_timeout_s:
                a = source[k]
                if a == a:
                    return float(a)
        return None

    def _input_fault(self, k: int, pr: float, pl: float, age: float, p_supply: float | None) -> str | None:
        """Why the section's workport readings are unusable: stale, NaN, out of range, implausible."""
        lim, fb = self.limits, self.feedback
        raise_label, lower_label = self._labels[k]
        fault = input_fault(raise_label, pr, age, lim.timeout_s, lim.pressure_min, lim.pressure_max)
        if fault is None and fb != "raise_pressure":
            fault = input_fault(lower_label, pl, age, lim.timeout_s, lim.pressure_min, lim.pressure_max)
        if fault is None and self.plausibility is not None:
            fault = self.plausibility[k].step(pr, pl if fb != "raise_pressure" else 0.0, self._sent[k], self.dt, p_supply)
        return fault

    def _latch_angle(self, k: int, angles, estimate_age: float, leaves_zero: bool) -> str | None:
        """Checks the estimated joint angle; the angle axis is the angle at which the lever left zero,
        held through the motion and the stop after it (the gains tuned for a motion from there)."""
        ang = math.nan if angles is None else angles[k]
        lim = self.limits
        fault = input_fault("estimated joint angle", ang, estimate_age, lim.angle_timeout_s, -2 * math.pi, 2 * math.pi)
        if fault is None and (leaves_zero or math.isnan(self._latched_angle[k])):
            self._latched_angle[k] = ang
        return fault

    def _feedback_signal(self, k: int, pr: float, pl: float, stroke, estimate_age: float, estimate_valid: bool,
                         accel: float, accel_age: float, fault: str | None) -> tuple[float, str | None]:
        """The feedback signal y of the schedule's kind (module docstring), and the fault so far or its own."""
        fb, lim = self.feedback, self.limits
        if fb == "pressure":
            return (pr - pl) * self.scale, fault
        if fb == "raise_pressure":
            return pr * self.scale, fault
        if fb == "rod":
            x = math.nan if stroke is None else stroke[k]
            fault = fault or input_fault("estimated stroke", x, estimate_age, lim.timeout_s, 0.0, lim.stroke_max)
            if fault is None and not estimate_valid:
                fault = "estimator reports its estimate invalid"
            return x, fault
        fault = fault or input_fault("tip acceleration", accel, accel_age, lim.timeout_s, -lim.accel_max, lim.accel_max)
        return accel, fault

    def _select_table(self, k: int, c: float, leaves_zero: bool) -> tuple[str, bool]:
        """The gain table for lever ``c`` and whether its gains apply at once. A new motion - the lever
        leaving zero, or reversing - and a stop onto a rest table take their table's gains at once (the
        supervisor's slew limit keeps the correction continuous): ramping from the gains of the lever
        at rest or of the other direction would run the motion's first 0.2 s, where most of its
        vibration is, on gains nobody tuned for it."""
        previous = self._direction[k]
        if c > 0.0:
            self._direction[k] = "raise"
        elif c < 0.0:
            self._direction[k] = "lower"
        direction = self._direction[k]
        table = direction
        if c == 0.0 and "rest_after_" + direction in self.schedule.tables[self.sections[k]]:
            table = "rest_after_" + direction
        starts = leaves_zero or direction != previous or table != self._table[k]
        self._table[k] = table
        return table, starts

    def _gains(self, name: str, table: str, load_mass: float, pr: float, pl: float, c: float,
               latched_angle: float) -> tuple:
        """The gains at the operating point (Eq. 4.16), or the ones set live; and whether the point
        lies inside the table."""
        over = self.overrides.get((name, table))
        if over is not None:
            return over, True
        pt = self._point
        pt[0] = load_mass
        pt[1] = pr
        pt[2] = pl if self.feedback != "raise_pressure" else 0.0
        pt[3] = abs(c)
        if self.needs_angle:
            pt[4] = latched_angle
        return self.schedule.tables[name][table].lookup(pt)

    def _correction(self, k: int, u: float, c: float, pr: float, starts: bool, angles) -> float:
        """H10's demand, quieted at rest, balanced while it meters alone, plus the angle hold's."""
        if c == 0.0:
            u = self._quiet_at_rest(k, u, self.compensators[k].high_passed, starts)
        if u < 0.0 and self.balance is not None and self.maps[k].inside_overlap(c):
            u *= self.balance.factor(pr)     # the lever at rest: the correction meters alone
        if self.holds[k] is not None:
            u += self.holds[k].step(c, angles[k])
        return u
