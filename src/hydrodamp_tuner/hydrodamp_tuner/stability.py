"""Small-signal stability of a tuned point: the poles of plant and controller, open against closed loop.

Seed 6.3 linearised the crane at a scheduling point and compared the poles with and without the
controller. Here, per point:

1. Operating point: the simulator (no sensor noise or quantisation) starts at the point's angle and
   load and runs ``settle_s`` at a steady lever ``lever`` (signed by the point's direction), open
   loop: a steady motion. The default lever, 0.7, is where the valve meters (at the full lever the
   saturated valve makes every gain invisible to a linear analysis; the schedule has no current axis,
   so the point's gains also act at part lever, which is what this check is for).
2. Plant: the one-sample map x_{k+1} = F(x_k, u_k) (RK4 over one control period dt, valve current
   held) is linearised by central differences about that state: A = dF/dx, B = dF/du of the tuned
   section; the feedback y = C x is the pressure sensors' lagged states (p_WR - p_WL in MPa). The
   supply-energy integrator does not act on anything and is left out. The boom angle itself is a
   slow state (the motion goes on); its eigenvalue sits at about 1.
3. Controller: the compensator's own recursion (high-pass, derivative with roll-off, integrator:
   states y_prev, hp_prev, e_prev, der_prev, integral) written as x_c' = A_c x_c + B_c y,
   u = C_c x_c + D_c y, with the soft dead band taken as passing (an oscillation beyond it) and
   ``delay_samples`` unit delays on u, as the tuner ran it.
4. Closed loop: [[A + B D_c C, B C_c], [B_c C, A_c]]; discrete poles z -> s = ln(z) / dt, natural
   frequency |s| / 2 pi and damping ratio -Re(s) / |s|.

A point is **flagged** when the closed loop has a pole outside the unit circle by more than
``INTEGRATOR_TOL`` (|z| <= 1 + 1e-4 tolerates the slow position mode and the integrator, whose poles
sit at z = 1 up to round-off; and never less than the open loop's own largest |z|: the open-loop
motion itself linearises to a mode at 1 + 3e-4 at some points), or when its least damped oscillatory mode in [0.3, 30] Hz is less
damped than the open loop's by more than ``DAMPING_TOL``.

**Rest tables** (the lever at zero after a stop) are judged in the nonlinear simulation instead
(:func:`check_rest`): with the lever at rest the correction jumps the valve's overlap one way or the
other and passes the controller's quiet-at-rest threshold, a relay, not a linear gain. The
small-signal model about the spool held at an edge is still computed and recorded (``linear``), and
on the crane it shows what the workport sensors can see at rest: with the counterbalance valves
closed the boom's mode does not move with any gain (the workports read about tank pressure), while
the few cm^3 trapped between valve and counterbalance valve form a 10-25 Hz mode that any derivative
gain destabilises in the linear model - a mode the relay never lets ring (the simulated correction
falls back to exactly 0.0 within a second). A rest point is flagged when, after the stop, the
command does not return to exactly 0.0 over the last ``REST_TAIL_S`` of ``REST_HOLD_S`` at rest (a
limit cycle, chatter at the metering edge), or the tip vibration over that tail exceeds the open
loop's by ``REST_TAIL_TOL``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hydrodamp_controller.compensator import H10Compensator
from hydrodamp_controller.valve_command import metering_maps
from hydrodamp_plant.simulator import make_simulator

INTEGRATOR_TOL = 1e-4          # |z| - 1 allowed (slow position mode, integrator)
DAMPING_TOL = 0.005            # closed loop may be this much less damped than open loop
BAND_HZ = (0.3, 30.0)          # modes considered oscillatory and relevant
REST_MOTION_S = 1.0            # the full-lever motion before a rest point's stop
REST_HOLD_S = 4.0              # at rest after it: long enough for a limit cycle to establish
REST_TAIL_S = 1.5              # the command must be exactly 0.0 over this last part
REST_TAIL_TOL = 1.5            # tail vibration may not exceed the open loop's by more than this factor


@dataclass
class Modes:
    z: np.ndarray                 # discrete poles
    s: np.ndarray                 # their continuous equivalents ln(z) / dt, 1/s
    wn_hz: np.ndarray
    zeta: np.ndarray

    @classmethod
    def of(cls, a: np.ndarray, dt: float) -> "Modes":
        z = np.linalg.eigvals(a)
        with np.errstate(divide="ignore", invalid="ignore"):   # z = 0 (pure delays): s = -inf
            s = np.log(z.astype(complex)) / dt
            wn = np.abs(s)
            zeta = np.where(wn > 0, -s.real / np.where(wn > 0, wn, 1.0), 1.0)
        return cls(z, s, wn / (2 * math.pi), zeta)

    def dominant(self) -> tuple[float, float]:
        """(natural frequency Hz, damping ratio) of the least damped oscillatory mode in BAND_HZ."""
        osc = (self.wn_hz >= BAND_HZ[0]) & (self.wn_hz <= BAND_HZ[1]) & (np.abs(np.angle(self.z)) > 1e-9)
        if not osc.any():
            return math.nan, math.nan
        i = np.argmin(np.where(osc, self.zeta, np.inf))
        return float(self.wn_hz[i]), float(self.zeta[i])

    @property
    def max_abs(self) -> float:
        return float(np.max(np.abs(self.z)))


@dataclass
class StabilityResult:
    lever: float
    open_loop: Modes
    closed_loop: Modes

    @property
    def stable(self) -> bool:
        """No pole further out than the open loop's own slowest (the position mode, ~1) or 1 + tol."""
        return self.closed_loop.max_abs <= max(1.0, self.open_loop.max_abs) + INTEGRATOR_TOL

    @property
    def damped_as_open_loop(self) -> bool:
        _, z_ol = self.open_loop.dominant()
        _, z_cl = self.closed_loop.dominant()
        if math.isnan(z_cl) or math.isnan(z_ol):
            return True
        return z_cl >= z_ol - DAMPING_TOL

    @property
    def flagged(self) -> bool:
        return not (self.stable and self.damped_as_open_loop)

    def record(self) -> dict:
        f_ol, z_ol = self.open_loop.dominant()
        f_cl, z_cl = self.closed_loop.dominant()
        return {"lever": self.lever, "stable": self.stable, "flagged": self.flagged,
                "max_abs_z": round(self.closed_loop.max_abs, 6),
                "open_loop": {"f_hz": round(f_ol, 3), "zeta": round(z_ol, 4)},
                "closed_loop": {"f_hz": round(f_cl, 3), "zeta": round(z_cl, 4)}}


@dataclass
class RestResult:
    """A rest point judged in the nonlinear simulation (module docstring); ``linear`` is recorded."""
    linear: StabilityResult
    quiet: bool                 # the command exactly 0.0 over the tail
    tail_ratio: float           # tip vibration over the tail, closed against open loop
    lever: float = 0.0

    @property
    def open_loop(self) -> Modes:
        return self.linear.open_loop

    @property
    def closed_loop(self) -> Modes:
        return self.linear.closed_loop

    @property
    def stable(self) -> bool:
        return self.quiet and self.tail_ratio <= REST_TAIL_TOL

    @property
    def flagged(self) -> bool:
        return not self.stable

    def record(self) -> dict:
        rec = self.linear.record()
        rec.update({"check": "nonlinear at rest", "stable": self.stable, "flagged": self.flagged,
                    "quiet_tail": self.quiet, "tail_vibration_ratio": round(self.tail_ratio, 4),
                    "linear_flagged": self.linear.flagged})
        return rec


FEEDBACK_SCALE = {"pressure": 1e-6, "raise_pressure": 1e-6, "rod": 1.0, "acceleration": 1.0}


def feedback_of(sim, k: int, feedback: str) -> float:
    """The noise-free feedback signal y of section k in the controller's units (controller.FEEDBACK_SCALE):
    what the controller would read from the simulator's present state."""
    if feedback == "rod":
        return float(sim.truth().sections[k].stroke)
    rd = sim.read_sensors()
    if feedback == "pressure":
        return float(rd.p_wr[k] - rd.p_wl[k]) * 1e-6
    if feedback == "raise_pressure":
        return float(rd.p_wr[k]) * 1e-6
    return float(rd.accelerometers[0, 1]) if len(rd.accelerometers) else math.nan


def operating_point(machine, section: str, load: float, angles: dict[str, float], lever: float,
                    settle_s: float = 0.4, dt: float = 0.002, edge: float = 0.0):
    """A simulator (no sensor noise) at a steady open-loop motion at ``lever`` on ``section``, or, with
    ``edge`` (a signed current at the edge of the valve's overlap) and a zero lever, at rest with the
    spool held at that edge: the state a correction at rest starts from. Returns (simulator, the
    valve currents of the point)."""
    sim = make_simulator(machine.with_load(load), seed=None, noise=False, initial_angles=angles)
    u = np.zeros(len(machine.section_names))
    u[machine.section_names.index(section)] = lever if lever != 0.0 else edge
    for _ in range(int(round(settle_s / dt))):
        sim.step(u, dt)
    return sim, u


def plant_linearisation(sim, u0: np.ndarray, k: int, feedback: str, shaper, lever: float, dt: float = 0.002,
                        one_sided: float = 0.0):
    """A, B, C of the one-sample map of the plant seen by the correction, about the simulator's state:
    z = [x, u_prev] (the current held over the last sample sets the accelerometer's reading),
    z' = F(z, dm) with the current u_k = shaper(lever, dm) (valve_command: the correction is a demand
    for metered opening); y = C z the noise-free feedback (:func:`feedback_of`). Central differences;
    ``one_sided`` (+1 / -1) takes dm only on that side (where the map has a kink at dm = 0: the lever
    at the saturated top, or at rest against one edge). The supply-energy integrator acts on
    nothing and is left out by the caller's tolerance."""
    x0 = sim.state.copy()
    t0 = sim.time
    c_prev = u0.copy()

    def put(x, u_prev):
        sim.state[:] = x
        sim.time = t0
        sim.command[:] = u_prev
        sim.invalidate()

    def step(x, u_prev, dm):
        put(x, u_prev)
        u = u_prev.copy()
        u[k] = shaper(lever, dm)
        sim.step(u, dt)
        return np.concatenate([sim.state, [u[k]]])

    def out(x, u_prev):
        put(x, u_prev)
        return feedback_of(sim, k, feedback)

    n = len(x0)
    z0 = np.concatenate([x0, [c_prev[k]]])
    m = n + 1
    A = np.zeros((m, m))
    Cy = np.zeros(m)
    for i in range(m):
        h = 1e-6 * max(1.0, abs(z0[i]))
        if 0.0 < abs(z0[i]) < 1e-3:       # small states (openings, stroke rates): a relative step
            h = 1e-6
        zp, zm = z0.copy(), z0.copy()
        zp[i] += h
        zm[i] -= h
        up, um = c_prev.copy(), c_prev.copy()
        up[k], um[k] = zp[n], zm[n]
        A[:, i] = (step(zp[:n], up, 0.0) - step(zm[:n], um, 0.0)) / (2 * h)
        Cy[i] = (out(zp[:n], up) - out(zm[:n], um)) / (2 * h)
    d = 1e-4
    if one_sided:
        B = one_sided * (step(x0, c_prev, one_sided * d) - step(x0, c_prev, 0.0)) / d
    else:
        B = (step(x0, c_prev, d) - step(x0, c_prev, -d)) / (2 * d)
    put(x0, c_prev)
    return A, B, Cy


def compensator_state_space(dt: float, hp_cutoff_hz: float, gains, delay_samples: int = 0,
                            lp_cutoff_hz: float | None = None):
    """The H10 recursion of ``compensator`` (dead band passing) and the delay, as (A_c, B_c, C_c, D_c),
    behind the feedback's low-pass if there is one (a valve overlap's jump and the lowering balance are
    not linear: not in it)."""
    if lp_cutoff_hz is not None:
        return _series(_lowpass_state_space(dt, hp_cutoff_hz, lp_cutoff_hz),
                       compensator_state_space(dt, hp_cutoff_hz, gains, delay_samples))
    comp = H10Compensator(dt, hp_cutoff_hz, deadband=0.0)
    b0, b1, a1 = comp.hp
    c0, c1, c2 = comp.der
    p, i_gain, d = (float(v) for v in gains)
    # states: y_prev, hp_prev, e_prev, der_prev, integral, its high-pass
    E, eD = np.array([b1, -a1, 0.0, 0.0, 0.0, 0.0]), b0                 # e = y_u = E x + eD y
    DE, dD = c0 * E + np.array([0.0, 0.0, c1, -c2, 0.0, 0.0]), c0 * b0   # de
    IN, iD = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0]) + i_gain * dt * E, i_gain * dt * eD   # integral'
    IU = b0 * IN + np.array([0.0, 0.0, 0.0, 0.0, b1, -a1]), b0 * iD    # its high-pass
    Ac = np.vstack([np.zeros(6), E, E, DE, IN, IU[0]])
    Bc = np.array([1.0, eD, eD, dD, iD, IU[1]])
    Cc = p * E + IU[0] + d * DE
    Dc = p * eD + IU[1] + d * dD
    if delay_samples:                       # u passes a chain of unit delays
        m = delay_samples
        k = len(Bc)
        n = k + m
        A2 = np.zeros((n, n))
        A2[:k, :k] = Ac
        A2[k, :k] = Cc
        for j in range(1, m):
            A2[k + j, k + j - 1] = 1.0
        B2 = np.concatenate([Bc, [Dc], np.zeros(m - 1)])
        C2 = np.zeros(n)
        C2[-1] = 1.0
        return A2, B2, C2, 0.0
    return Ac, Bc, Cc, Dc


def _lowpass_state_space(dt: float, hp_cutoff_hz: float, lp_cutoff_hz: float):
    """The compensator's low-pass biquad (transposed direct form II, its states) as (A, B, C, D)."""
    b0, b1, b2, a1, a2 = H10Compensator(dt, hp_cutoff_hz, lowpass_hz=lp_cutoff_hz).lowpass
    # y = b0 u + s1;  s1' = b1 u - a1 y + s2;  s2' = b2 u - a2 y
    A = np.array([[-a1, 1.0], [-a2, 0.0]])
    B = np.array([b1 - a1 * b0, b2 - a2 * b0])
    return A, B, np.array([1.0, 0.0]), b0


def _series(first, second):
    """State-space of ``second`` driven by ``first``'s output (SISO, discrete)."""
    A1, B1, C1, D1 = first
    A2, B2, C2, D2 = second
    n1, n2 = len(B1), len(B2)
    A = np.block([[A1, np.zeros((n1, n2))], [np.outer(B2, C1), A2]])
    B = np.concatenate([B1, B2 * D1])
    C = np.concatenate([D2 * C1, C2])
    return A, B, C, D2 * D1


def closed_loop_matrix(A, B, C, comp) -> np.ndarray:
    Ac, Bc, Cc, Dc = comp
    top = np.hstack([A + Dc * np.outer(B, C), np.outer(B, Cc)])
    bottom = np.hstack([np.outer(Bc, C), Ac])
    return np.vstack([top, bottom])


def linearise(machine, section: str, load: float, angles: dict[str, float], direction: str, lever: float,
              feedback: str = "pressure", dt: float = 0.002):
    """A, B, C of the plant about the point (steps 1 and 2), through the section's metering map.

    ``direction`` raise / lower with ``lever`` > 0: a steady motion at that lever; a lever at or
    beyond the edges' saturation is linearised at the saturation with the correction taken on the
    closing side only (beyond it the lever opens nothing more, and what a correction does there is
    close). ``lever`` 0 (a rest table: rest_after_raise / rest_after_lower): the boom at rest. The
    correction jumps the overlap there, one way or the other each half-cycle, so each side is linear
    on its own: the plant is linearised with the spool held at the raise edge for raising demands and
    at the lowering edge for lowering ones, and the two models averaged (the describing function of a
    correction that swings equally both ways, which the metering map's flow balance makes it do)."""
    k = machine.section_names.index(section)
    shaper = metering_maps(machine)[k]
    sign = 1.0 if direction in ("raise", "rest_after_raise") else -1.0
    if lever == 0.0:
        sides = []
        for side in (1.0, -1.0):
            edge = side * shaper.overlap(side)
            sim, u0 = operating_point(machine, section, load, angles, 0.0, dt=dt, edge=edge)
            p_raise = float(sim.read_sensors().p_wr[k])

            def shape(lv, dm, side=side, edge=edge, p_raise=p_raise):
                # the spool held at the edge moves on from there for a demand on its side
                return shaper.command(0.0, dm, p_raise) if dm * side > 0.0 else edge
            sides.append(plant_linearisation(sim, u0, k, feedback, shape, 0.0, dt, one_sided=side))
        A, B, C = (0.5 * (a + b) for a, b in zip(*sides))
        return 0.0, (A, B, C)
    saturation = shaper.raise_edge.end if sign > 0 else shaper.lower_edge.end
    top = abs(lever) >= saturation - 1e-9
    signed = sign * (min(abs(lever), saturation - 1e-3))
    sim, u0 = operating_point(machine, section, load, angles, signed, dt=dt)
    p_raise = float(sim.read_sensors().p_wr[k])
    return signed, plant_linearisation(sim, u0, k, feedback, lambda lv, dm: shaper.command(lv, dm, p_raise), signed, dt,
                                       one_sided=-sign if top else 0.0)


def check_point(machine, section: str, load: float, angles: dict[str, float], direction: str,
                gains, hp_cutoff_hz: float, feedback: str = "pressure", delay_samples: int = 0,
                lever: float = 0.7, dt: float = 0.002, lp_cutoff_hz: float | None = None,
                motion: dict | None = None) -> StabilityResult:
    """Open- and closed-loop modes of one point, any feedback, any machine (``lever`` 0 with a rest
    table's ``direction``: judged by :func:`check_rest` on a schedule of these gains in both rest
    tables and ``motion``'s moving tables (raise, lower) during the motion before the stop, as the
    controller runs them - behind the crane's moving tables a grid corner's rest gains kept the valve
    cycling at -0.8 for good, alone they passed; with a moving one, by the linear model at rest)."""
    signed, (A, B, C) = linearise(machine, section, load, angles, direction, lever, feedback, dt)
    comp = compensator_state_space(dt, hp_cutoff_hz, gains, delay_samples, lp_cutoff_hz)
    zero = compensator_state_space(dt, hp_cutoff_hz, (0.0, 0.0, 0.0), delay_samples, lp_cutoff_hz)
    ol = Modes.of(closed_loop_matrix(A, B, C, zero), dt)
    cl = Modes.of(closed_loop_matrix(A, B, C, comp), dt)
    linear = StabilityResult(signed, ol, cl)
    from hydrodamp_controller.gain_schedule import REST_TABLES, constant_schedule
    if lever != 0.0 or direction not in REST_TABLES:
        # a moving table met with the lever at zero (the loader's ride, which has no rest tables)
        # runs continuously about the metering edges: the linear model at rest is its check
        return linear
    g = tuple(float(v) for v in gains)
    schedule = constant_schedule(machine.section_names, {section: {"rest_after_raise": g, "rest_after_lower": g}},
                                 feedback, hp_cutoff_hz, lp_cutoff_hz=lp_cutoff_hz)
    if motion:
        schedule.tables[section].update(motion)
    return check_rest(machine, section, load, angles, direction, schedule, linear, delay_samples, dt)


def check_rest(machine, section: str, load: float, angles: dict[str, float], direction: str, schedule,
               linear: StabilityResult, delay_samples: int = 0, dt: float = 0.002) -> RestResult:
    """A full-lever motion of ``REST_MOTION_S`` in the rest table's direction, the lever released,
    ``REST_HOLD_S`` at rest with sensor noise: the schedule as the controller runs it against open loop."""
    from hydrodamp_common.operator_profile import OperatorProfile

    from .closed_loop import run_closed_loop
    sign = 1.0 if direction.endswith("raise") else -1.0
    t_stop = 0.3 + REST_MOTION_S
    prof = OperatorProfile("rest_check", t_stop + REST_HOLD_S,
                           {section: np.array([[0.0, 0.0], [0.3, sign], [t_stop, 0.0]])},
                           load=load, initial_angles=angles)
    k = machine.section_names.index(section)
    tails = []
    for sched in (None, schedule):
        # without the watch at rest: it would withdraw a rest table that rings or creeps on, and the
        # check is whether the table itself is stable and quiet
        run = run_closed_loop(machine, prof, sched, load, dt, noise=True, delay_samples=delay_samples,
                              watch_at_rest=False)
        tail = run.time > prof.duration - REST_TAIL_S
        if sched is not None:
            quiet = bool(np.all(run.currents[tail, k] == 0.0))
        tails.append(rest_vibration(run, tail))
    return RestResult(linear, quiet, tails[1] / max(tails[0], 1e-12))


def rest_vibration(run, tail: np.ndarray) -> float:
    """Mean |tip acceleration| (the first accelerometer across the boom, high-passed 0.5 Hz) over ``tail``."""
    from scipy import signal
    a = run.accelerometers[:, 0, 1] if run.accelerometers.shape[1] else run.angles[:, 0]
    sos = signal.butter(2, 0.5, "highpass", fs=1.0 / float(np.median(np.diff(run.time))), output="sos")
    return float(np.mean(np.abs(signal.sosfiltfilt(sos, a)[tail])))


def root_locus(machine, section: str, load: float, angles: dict[str, float], direction: str,
               gains, hp_cutoff_hz: float, delay_samples: int = 0, lever: float = 0.7, dt: float = 0.002,
               scales=np.linspace(0.0, 2.0, 21), lp_cutoff_hz: float | None = None,
               feedback: str = "pressure") -> list[tuple[float, Modes]]:
    """Closed-loop modes as the point's gains are scaled from 0 (open loop) to twice the tuned."""
    _, (A, B, C) = linearise(machine, section, load, angles, direction, lever, feedback, dt)
    g = np.asarray(gains, float)
    return [(float(s), Modes.of(closed_loop_matrix(A, B, C, compensator_state_space(dt, hp_cutoff_hz, s * g, delay_samples,
                                                                                     lp_cutoff_hz)), dt))
            for s in scales]


@dataclass
class CheckedPoint:
    table: str                 # raise | lower | rest_after_raise | rest_after_lower
    load_kg: float
    angle_deg: float           # the section's angle the motion starts from
    lever: float               # |C_n| (0 for a rest table)
    gains: tuple[float, float, float]
    in_table: bool             # False: the controller clamps this point to the table's edge
    result: StabilityResult

    def row(self) -> str:
        rec = self.result.record()
        where = "in the table" if self.in_table else "clamped"
        return (f"| {self.table} | {self.load_kg:g} | {self.angle_deg:.1f} | {self.lever:.2f} | {where} | "
                f"{self.gains[0]:.4g} / {self.gains[2]:.4g} | {rec['open_loop']['f_hz']:.2f} / {rec['open_loop']['zeta']:.3f} | "
                f"{rec['closed_loop']['f_hz']:.2f} / {rec['closed_loop']['zeta']:.3f} | {rec['max_abs_z']:.5f} | "
                f"{'FLAGGED' if rec['flagged'] else 'no'} |")


def _between(grid) -> list[float]:
    """The grid, the midpoints between its values."""
    g = sorted(float(v) for v in grid)
    return sorted(set(g) | {0.5 * (a + b) for a, b in zip(g[:-1], g[1:])})


def schedule_points(machine, schedule, section: str) -> list[tuple[str, float, float, float]]:
    """(table, load kg, angle deg, |lever|) the controller will run for ``section``: every grid point,
    the midpoints between them (interpolated gains), and beyond the grid (clamped gains) at the
    machine's rated load and 10 deg past each end of the angle axis; moving tables at levers in the
    valve's shaped region and at its saturation (and at rest, in a schedule without rest tables),
    rest tables at rest."""
    from hydrodamp_controller.gain_schedule import AXIS_SCALE, REST_TABLES
    k = machine.section_names.index(section)
    tables = schedule.tables[section]
    shaper = metering_maps(machine)[k]
    first = tables["raise"]
    axes = {a: (g / AXIS_SCALE[a]).tolist() for a, g in zip(first.axes, first.grids)}
    loads = _between(axes["load_kg"]) if "load_kg" in axes else [machine.load.mass]
    loads = sorted(set(loads) | {0.0, float(machine.load.max_mass)})
    s = machine.sections[k]
    lo_deg = math.degrees(section_range(machine, k)[0]) + 1.0
    hi_deg = math.degrees(section_range(machine, k)[1]) - 1.0
    if "angle_deg" in axes:
        g = axes["angle_deg"]
        angles = sorted(set(_between(g)) | {max(lo_deg, g[0] - 10.0), min(hi_deg, g[-1] + 10.0)})
    else:
        angles = [math.degrees(s.joint.initial)]
    e = shaper.raise_edge
    levers = [e.start + f * (e.end - e.start) for f in (0.25, 0.5, 0.75)] + [1.0]
    if not any(name in REST_TABLES for name in tables):
        # without rest tables the controller runs the moving ones with the lever at zero too
        levers = [0.0] + levers
    out = []
    for name in tables:
        for load in loads:
            for ang in angles:
                for lev in ([0.0] if name in REST_TABLES else levers):
                    out.append((name, load, ang, lev))
    return out


def section_range(machine, k: int) -> tuple[float, float]:
    """The section's published-angle range (rad): its joint's end stops."""
    sec = machine.sections[k]
    if hasattr(machine, "stand_pivot"):
        from hydrodamp_common.machine import section_geometry
        g = section_geometry(sec)
        return g.q_min + g.angle_offset, g.q_max + g.angle_offset
    from hydrodamp_common.wheel_loader import beta_range
    return beta_range(sec.cylinder)


def check_schedule(machine, schedule, section: str, delay_samples: int = 1,
                   other_angles: dict[str, float] | None = None, progress=None) -> list[CheckedPoint]:
    """Seed 6.3 on what the controller will really run (:func:`schedule_points`), with the gains
    looked up in the schedule's tables as the controller looks them up. ``other_angles``: the other
    sections' angles (rad; default their descriptions' initial angles)."""
    from hydrodamp_controller.gain_schedule import AXES, AXIS_SCALE
    k = machine.section_names.index(section)
    angles0 = {s.name: s.joint.initial for s in machine.sections}
    angles0.update(other_angles or {})
    out = []
    # a rest point is checked behind the schedule's own moving tables (check_point)
    motion = {d: schedule.tables[section][d] for d in ("raise", "lower") if d in schedule.tables[section]}
    points = schedule_points(machine, schedule, section)
    for i, (name, load, ang, lev) in enumerate(points):
        point = np.zeros(len(AXES))
        point[AXES.index("load_kg")] = load
        point[AXES.index("current")] = lev
        point[AXES.index("angle_deg")] = ang * AXIS_SCALE["angle_deg"]
        gains, inside = schedule.tables[section][name].lookup(point)
        g = tuple(float(v) for v in gains)
        angles = dict(angles0)
        angles[machine.section_names[k]] = math.radians(ang)
        direction = name if name.startswith("rest_") else name
        r = check_point(machine, section, load, angles, direction, g, schedule.hp_cutoff_hz, schedule.feedback,
                        delay_samples, lev, lp_cutoff_hz=schedule.lp_cutoff_hz, motion=motion)
        out.append(CheckedPoint(name, load, ang, lev, g, inside, r))
        if progress:
            progress(i + 1, len(points))
    return out


def plot_root_locus(path, locus: list[tuple[float, Modes]], title: str) -> None:
    """Dominant poles in the s-plane (Hz) as the gains scale; open loop (x), tuned (o)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5.5))
    cmap = plt.get_cmap("viridis")
    for s, m in locus:
        with np.errstate(invalid="ignore"):            # the delays' poles at s = -inf
            sp = m.s / (2 * math.pi)
        keep = (m.wn_hz >= BAND_HZ[0]) & (m.wn_hz <= BAND_HZ[1]) & (sp.imag >= 0)
        mk = "x" if s == 0.0 else ("o" if abs(s - 1.0) < 1e-9 else ".")
        ax.scatter(sp.real[keep], sp.imag[keep], color=cmap(s / 2.0), marker=mk, s=40 if mk != "." else 12)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("Re(s) / 2 pi, 1/s")
    ax.set_ylabel("Im(s) / 2 pi, Hz")
    ax.set_title(title + "\n(x open loop, o tuned gains, dots: gains x 0.1 .. x 2, colour by scale)", fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)

