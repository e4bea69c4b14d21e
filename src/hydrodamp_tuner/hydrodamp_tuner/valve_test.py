"""The valve threshold test: where each direction's flow starts and where it saturates, model-free.

What the service tools of the trade do by hand, run by the suite: with the machine enabled by the
operator (the dead-man), the valve current of one section is ramped slowly away from centre, one
direction at a time, and the currents at which something happens are read off the workport pressures
and the boom's angle - no machine description is used:

- **first flow**: the first metering edge of the direction to pass oil, seen as a workport pressure
  leaving its trend (a meter-out edge drains its port towards tank, a meter-in edge fills its port
  once the supply exceeds it; with the load held by stiction or by the oil, no motion shows it);
- **motion**: the current at which the boom starts to move in the ramp's direction: the edge that
  meters the load (the seed's overlap, Fig. 60: what the controller's correction must jump,
  :mod:`hydrodamp_controller.valve_command`);
- **saturation**: after motion the ramp goes on faster, within the travel limit; the current above
  which the boom's speed rises no more (the edge fully open, or the pump's whole flow used), if the
  travel allows it to be reached.

Each onset is found where the signal, smoothed over ``SMOOTH_S``, leaves the straight line fitted
over the ``TREND_S`` before it (a held boom's pressures drift slowly with leakage) by more than
``THRESHOLD_SIGMA`` of its noise for ``CONFIRM_S``; the onset's current is then refined by fitting a
line plus a quadratic rise from the onset (an edge's notch opens linearly with the ramp, so the
flow it passes rises linearly and what it moves rises with the square of the time since) and taking
the best onset time. The currents include the pilot stage's hysteresis as the ramp meets it, moving
away from centre: what a correction that jumps the overlap from rest meets.

Directions alternate (lowering first: the pressure a ramp leaves trapped in a port is what the next
ramp's first edge can show), ``repeats`` times each; the result is each threshold's mean and spread
over the repeats. The test stays within ``travel_limit_deg`` of the boom's angle at its start, sends
zero at once and stops when the lever moves, and drops a ramp (to run it again) when the dead-man is
released. :class:`RampProcedure` is the online part (the current to send, sample by sample), run
in-process by :func:`run_in_process` and live by :mod:`.valve_test_node`; :func:`analyse` the
offline part, on what was recorded.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import uniform_filter1d
from scipy.signal import savgol_filter

MAX_RAMP_RATE = 0.03     # per second: faster, a port's transient overlaps the next edge's onset
SMOOTH_S = 0.05          # moving average of the signals before the trend test
TREND_S = 2.0            # the trailing straight line a signal must leave
TREND_GAP_S = 0.3        # between the trend's window and the sample tested (the onset's own start)
THRESHOLD_SIGMA = 6.0    # of the smoothed signal's noise
CONFIRM_S = 0.08         # the deviation must hold this long
QUIET_FACTOR = 2.0       # a quiet trend: its scatter within this many times the smoothed noise
GROW_S = 0.5             # a motion's departure must keep growing ...
GROW_FACTOR = 3.0        # ... to this many thresholds
LOAD_LOOKBACK_S = 1.5    # the load port's pressure may move this long before the boom
LOAD_GROW_FACTOR = 3.0   # its growth: a port filling against the load held by friction, not the tail of a change
LOAD_TREND_S = 0.8       # its trend: short, to start after what the first edge did to the port
REFINE_BEFORE_S = 1.5    # the onset fit's window before the detection
REFINE_AFTER_S = 0.1
SPEED_WINDOW_S = 0.2     # Savitzky-Golay window of the boom's speed in the fast phase
PLATEAU_SHARE = 0.95     # saturated: the speed within this share of its maximum ...
PLATEAU_CURRENT = 0.05   # ... over at least this much more current


@dataclass(frozen=True)
class RampSettings:
    """How the ramps run (normalised current, seconds, degrees)."""
    start_current: float = 0.05      # below any overlap: the trend is fitted from here
    ramp_rate: float = 0.02          # per second, through the overlaps
    fast_rate: float = 0.25          # per second, after motion, towards saturation
    max_current: float = 1.0
    travel_limit_deg: float = 8.0    # from the boom's angle at the test's start, either way
    motion_confirm_deg: float = 1.0  # online: moved this far in the ramp's direction - motion, go faster
    settle_s: float = 3.0            # at zero current before each ramp: the last stop rings out
    repeats: int = 3
    lever_abort: float = 0.05        # |lever| above this stops the test at once
    directions: tuple[int, ...] = (-1, 1)

    def __post_init__(self) -> None:
        checks = (("start_current", 0.0 <= self.start_current < 0.5), ("ramp_rate", 0.001 <= self.ramp_rate <= MAX_RAMP_RATE),
                  ("fast_rate", self.ramp_rate <= self.fast_rate <= 2.0),
                  ("max_current", self.start_current < self.max_current <= 1.0),
                  ("travel_limit_deg", 0.5 <= self.travel_limit_deg <= 45.0),
                  ("motion_confirm_deg", 0.05 <= self.motion_confirm_deg < self.travel_limit_deg),
                  ("settle_s", 0.5 <= self.settle_s <= 30.0), ("repeats", 1 <= self.repeats <= 20),
                  ("lever_abort", 0.0 < self.lever_abort < 0.5),
                  ("directions", bool(self.directions) and set(self.directions) <= {-1, 1}))
        for name, ok in checks:
            if not ok:
                raise ValueError(f"{name} = {getattr(self, name)!r} is out of range")


@dataclass
class RampRecord:
    """One ramp as sent and measured: the slow part (``fast`` False) and the fast one after motion."""
    direction: int
    repeat: int
    t: list[float] = field(default_factory=list)
    current: list[float] = field(default_factory=list)
    p_wr: list[float] = field(default_factory=list)
    p_wl: list[float] = field(default_factory=list)
    angle: list[float] = field(default_factory=list)      # rad
    fast: list[bool] = field(default_factory=list)
    end: str = ""

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(getattr(self, k), float) for k in ("t", "current", "p_wr", "p_wl", "angle", "fast")}


class TestAborted(Exception):
    """The lever moved, or the boom left its travel limit outside a ramp: the test stopped."""


class RampProcedure:
    """The test's current, sample by sample: :meth:`step` takes what the sensors read and returns the
    current to send (signed, normalised). ``done`` once every ramp ran; ``aborted`` (with its reason)
    when the lever moved. Never a non-zero current while the dead-man is released."""

    def __init__(self, settings: RampSettings) -> None:
        self.s = settings
        self.plan = [(d, r) for r in range(settings.repeats) for d in settings.directions]
        self.records: list[RampRecord] = []
        self.dropped = 0
        self.state = "settle"
        self.t_state = None
        self.angle0 = None           # the test's start
        self.ramp_angle0 = None
        self.current = 0.0
        self.record: RampRecord | None = None
        self.aborted: str | None = None
        self.events: list[str] = []

    @property
    def done(self) -> bool:
        return self.state in ("done", "aborted")

    def step(self, t: float, p_wr: float, p_wl: float, angle: float, lever: float, enabled: bool) -> float:
        s = self.s
        if self.done:
            return 0.0
        if not all(math.isfinite(v) for v in (p_wr, p_wl, angle)):
            return self._abort("a sensor reads NaN or inf")
        if abs(lever) > s.lever_abort:
            return self._abort(f"the lever moved ({lever:+.2f})")
        if self.angle0 is None:
            self.angle0 = angle
        if not enabled:
            if self.state in ("ramp", "fast"):
                self.dropped += 1
                self.events.append(f"enable released during ramp {len(self.records) + 1}: dropped, run again")
                self.record = None
            self.state, self.t_state = "settle", None
            return self._send(0.0)
        if self.t_state is None:
            self.t_state = t
        moved = math.degrees(angle - self.angle0)
        if self.state == "settle":
            if t - self.t_state < s.settle_s:
                return self._send(0.0)
            d, r = self.plan[len(self.records)]
            if d * moved > s.travel_limit_deg - s.motion_confirm_deg:
                return self._abort(f"the boom is {moved:+.1f} deg from the test's start: no travel left to "
                                   f"{'raise' if d > 0 else 'lower'} within the limit of {s.travel_limit_deg:g} deg")
            self.record = RampRecord(d, r)
            self.state, self.t_state, self.ramp_angle0 = "ramp", t, angle
        rec = self.record
        d = rec.direction
        if self.state == "ramp":
            i = s.start_current + s.ramp_rate * (t - self.t_state)
            if self._moving(rec, angle):
                self.state, self.t_state, self.i_fast = "fast", t, i
        if self.state == "fast":
            i = self.i_fast + s.fast_rate * (t - self.t_state)
        end = ""
        if d * moved > s.travel_limit_deg:
            end = "travel limit"
        elif i >= s.max_current:
            end = "maximum current"
        if end:
            rec.end = end
            self.records.append(rec)
            self.record = None
            self.state, self.t_state = ("done" if len(self.records) == len(self.plan) else "settle"), None
            return self._send(0.0)
        rec.t.append(t)
        rec.current.append(d * i)
        rec.p_wr.append(p_wr)
        rec.p_wl.append(p_wl)
        rec.angle.append(angle)
        rec.fast.append(self.state == "fast")
        return self._send(d * i)

    def _moving(self, rec: RampRecord, angle: float) -> bool:
        """Online: the boom moved ``motion_confirm_deg`` from the ramp's start in its direction (well
        past the onset :func:`find_onset` looks for, and beyond the shift a released port gives)."""
        return rec.direction * math.degrees(angle - self.ramp_angle0) > self.s.motion_confirm_deg

    def _send(self, i: float) -> float:
        self.current = i
        return i

    def _abort(self, why: str) -> float:
        self.state, self.aborted, self.record = "aborted", why, None
        return self._send(0.0)


def run_in_process(plant, settings: RampSettings, dt: float = 0.002, section: int = 0,
                   probe: Callable | None = None) -> RampProcedure:
    """The procedure on a plant stepped like the suite's simulators (``step``, ``read_sensors`` with
    ``p_wr``, ``p_wl``, ``angles``), held enabled, the lever at rest. ``probe(t, current)`` is
    called after each step (a test's look at the plant's truth)."""
    proc = RampProcedure(settings)
    t, i = 0.0, 0.0
    budget = settings.repeats * len(settings.directions) * (settings.settle_s + 1.2 / settings.ramp_rate) + 60.0
    while not proc.done:
        rd = plant.read_sensors()
        i = proc.step(t, float(rd.p_wr[section]), float(rd.p_wl[section]), float(rd.angles[section]), 0.0, True)
        cmd = np.zeros(len(rd.p_wr))
        cmd[section] = i
        plant.step(cmd, dt)
        t += dt
        if probe is not None:
            probe(t, i)
        if t > budget:
            raise RuntimeError(f"valve test did not end in {budget:.0f} s of simulated time")
    return proc


@dataclass(frozen=True)
class Onset:
    current: float          # signed
    signal: str             # p_wr+ (rose), p_wl- (fell), angle+ ...


@dataclass(frozen=True)
class RampResult:
    direction: int
    repeat: int
    first_flow: Onset | None
    motion: Onset | None
    saturation: float | None
    why: str                # what could not be found, or ""


def _rolling_line(t: np.ndarray, y: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least-squares line over each trailing window of n samples ending at k: (slope, the line's
    value at t[k], the residuals' RMS about it) by cumulative sums, so a 20 s ramp costs O(samples)."""
    def window(c):
        c = np.concatenate(([0.0], np.cumsum(c)))
        out = np.full(len(t), np.nan)
        out[n - 1:] = c[n:] - c[:-n]
        return out
    tc = t - t[0]
    yc = y - y[0]                     # the sums' cancellation stays small
    st, sy, stt, sty, syy = window(tc), window(yc), window(tc * tc), window(tc * yc), window(yc * yc)
    with np.errstate(invalid="ignore", divide="ignore"):
        vt = stt - st * st / n
        slope = (sty - st * sy / n) / vt
        icpt = (sy - slope * st) / n
        rms = np.sqrt(np.maximum(syy - sy * sy / n - slope * slope * vt, 0.0) / n)
    return slope, y[0] + icpt + slope * tc, rms


def _updates(y: np.ndarray) -> np.ndarray:
    """The signal without the samples that repeat the one before (a sensor read slower than the
    pressures is held between its updates: a CAN angle frame at 100 Hz on the 500 Hz samples)."""
    return y[np.r_[True, np.diff(y) != 0.0]] if len(y) else y


def noise_sigma(y: np.ndarray) -> float:
    """The signal's noise per update, from its update-to-update differences (trends cancel)."""
    d = np.diff(_updates(y))
    return float(1.4826 * np.median(np.abs(d - np.median(d))) / math.sqrt(2.0)) if len(d) else 0.0


def find_onset(t: np.ndarray, y: np.ndarray, sign: int, sigma: float, quantum: float = 0.0,
               motion: bool = False, trend_s: float = TREND_S, growing: bool | None = None,
               quiet: bool = False, grow_factor: float = GROW_FACTOR, not_before: float = -math.inf) -> float | None:
    """The time at which y leaves its trailing trend in the direction ``sign`` (see the module), or
    None. The threshold is THRESHOLD_SIGMA times the smoothed signal's noise plus half a
    quantisation step; for a pressure, times its scatter about the trend's line where that is
    larger (a port still settling from the last ramp's stop is no onset). ``motion``: the angle,
    whose trend is the boom's motion itself once it accelerates (no scatter term), and whose
    departure counts only if it goes on growing (``grow_factor`` times the threshold within GROW_S,
    against the line frozen at the detection): a motion, not a one-off shift as the boom gives when
    a port's trapped pressure is released. ``growing`` asks for the growth without the rest of
    ``motion`` (a port filling against a load held by friction); ``quiet``: only from a trend whose
    scatter is within QUIET_FACTOR of the noise (the port at rest before, not the tail of a change);
    ``not_before``: an onset earlier than this is passed over for the next departure."""
    dt = float(np.median(np.diff(t)))
    ys = uniform_filter1d(y, max(1, int(round(SMOOTH_S / dt))), mode="nearest")
    n, gap = int(round(trend_s / dt)), int(round(TREND_GAP_S / dt))
    if len(t) < n + gap + 2:
        return None
    slope, line_end, rms = _rolling_line(t, ys, n)
    m = len(t) - gap
    pred, scatter = np.full(len(t), np.nan), np.full(len(t), np.nan)
    pred[n - 1 + gap:] = line_end[n - 1:m] + slope[n - 1:m] * (t[n - 1 + gap:] - t[n - 1:m])
    scatter[n - 1 + gap:] = rms[n - 1:m]
    # the smoothing averages as many independent values as the signal updates within its window
    share = max(len(_updates(y)) - 1, 1) / max(len(y) - 1, 1)
    noise = sigma / math.sqrt(max(1.0, share * SMOOTH_S / dt))
    thr = THRESHOLD_SIGMA * (np.full(len(t), noise) if motion else np.maximum(noise, scatter)) + 0.5 * quantum
    with np.errstate(invalid="ignore"):
        out = sign * (ys - pred) > thr
    hold = max(1, int(round(CONFIRM_S / dt)))
    run = np.convolve(out.astype(int), np.ones(hold, int), "full")[:len(out)]
    grow = int(round(GROW_S / dt))
    for k in np.flatnonzero(run >= hold):
        k_d = k - hold + 1
        if quiet and not scatter[k_d] <= QUIET_FACTOR * noise:
            continue
        if motion if growing is None else growing:
            j = k_d - gap                   # the line as it stood at the detection
            ahead = slice(k_d, min(len(t), k_d + grow))
            frozen = line_end[j] + slope[j] * (t[ahead] - t[j])
            if not np.any(sign * (ys[ahead] - frozen) > grow_factor * thr[k_d]):
                continue
        # the fit reaches no further back than the trend the departure was tested against
        t0 = _refine(t, y, k_d, dt, min(REFINE_BEFORE_S, trend_s + TREND_GAP_S))
        if t0 >= not_before:
            return t0
    return None


def _refine(t: np.ndarray, y: np.ndarray, k_d: int, dt: float, before_s: float) -> float:
    """The onset time t0 minimising the squared error of a + b t + c max(0, t - t0)^2 over the
    ``before_s`` before the detection and REFINE_AFTER_S after it."""
    lo = max(0, k_d - int(round(before_s / dt)))
    hi = min(len(t), k_d + int(round(REFINE_AFTER_S / dt)) + 1)
    tt, yy = t[lo:hi] - t[k_d], y[lo:hi]
    best, t_best = math.inf, t[k_d]
    for k in range(0, k_d - lo + 1, 2):
        t0 = tt[k]
        a = np.column_stack((np.ones_like(tt), tt, np.maximum(0.0, tt - t0) ** 2))
        coef, res, *_ = np.linalg.lstsq(a, yy, rcond=None)
        sse = float(res[0]) if len(res) else float(np.sum((a @ coef - yy) ** 2))
        if sse < best:
            best, t_best = sse, t0 + t[k_d]
    return t_best


def _load_port_onset(t: np.ndarray, p: np.ndarray, direction: int, t_motion: float, quantum: float) -> float | None:
    """An onset of the load's port (the raise port, which carries the load: filled raising, drained
    lowering) within LOAD_LOOKBACK_S before the boom moved at ``t_motion``, or None. Looked for in
    that window only, so that what the direction's first edge did to the port long before (a
    released rod side) is no part of it."""
    lo = np.searchsorted(t, t_motion - LOAD_LOOKBACK_S - LOAD_TREND_S - TREND_GAP_S)
    if lo == 0 and t[0] > t_motion - LOAD_LOOKBACK_S - LOAD_TREND_S - TREND_GAP_S:
        return None
    hi = np.searchsorted(t, t_motion + GROW_S)          # room for its growth to show
    tp = find_onset(t[lo:hi], p[lo:hi], direction, noise_sigma(p[lo:hi]), quantum, trend_s=LOAD_TREND_S, growing=True,
                    quiet=True, grow_factor=LOAD_GROW_FACTOR, not_before=t_motion - LOAD_LOOKBACK_S)
    return tp if tp is not None and t_motion - LOAD_LOOKBACK_S <= tp < t_motion else None


def analyse_ramp(rec: RampRecord, quantum_pa: float = 0.0, quantum_rad: float = 0.0) -> RampResult:
    """The ramp's first flow, motion onset and saturation (see the module)."""
    a = rec.arrays()
    d = rec.direction
    slow = a["fast"] < 0.5
    t, i = a["t"], a["current"]
    why = []

    def at(tk: float | None) -> float | None:
        return None if tk is None else float(np.interp(tk, t, i))

    flows = []
    for name in ("p_wr", "p_wl"):
        y = a[name][slow]
        sigma = noise_sigma(y)
        for sign in (1, -1):
            tk = find_onset(t[slow], y, sign, sigma, quantum_pa)
            if tk is not None:
                flows.append((tk, f"{name}{'+' if sign > 0 else '-'}"))
    first = min(flows) if flows else None
    first_flow = None if first is None else Onset(at(first[0]), first[1])
    if first_flow is None:
        why.append("no workport pressure left its trend")
    ang = a["angle"][slow]
    tm = find_onset(t[slow], ang, d, noise_sigma(ang), quantum_rad, motion=True)
    motion = None if tm is None else Onset(at(tm), "angle+" if d > 0 else "angle-")
    if tm is not None:
        # the load held by friction: its port's pressure moves before the boom does
        tp = _load_port_onset(t[slow], a["p_wr"][slow], d, tm, quantum_pa)
        if tp is not None:
            motion = Onset(at(tp), "p_wr+" if d > 0 else "p_wr-")
    if motion is None:
        why.append(f"no motion before the ramp ended ({rec.end})")
    sat = None
    fast = a["fast"] > 0.5
    if motion is not None and fast.sum() * np.median(np.diff(t)) > 2 * SPEED_WINDOW_S:
        dt = float(np.median(np.diff(t)))
        w = int(round(SPEED_WINDOW_S / dt)) | 1
        v = d * savgol_filter(a["angle"], w, 2, deriv=1, delta=dt)[fast]
        ifast = d * i[fast]
        top = np.flatnonzero(v >= PLATEAU_SHARE * v.max())
        if len(top) and ifast[-1] - ifast[top[0]] >= PLATEAU_CURRENT and v[-1] >= PLATEAU_SHARE * v.max():
            sat = float(d * ifast[top[0]])
        else:
            why.append(f"speed still rising at the ramp's end ({rec.end}, {d * i[-1]:.2f})")
    elif motion is not None:
        why.append(f"no room to look for saturation ({rec.end})")
    return RampResult(d, rec.repeat, first_flow, motion, sat, "; ".join(why))


@dataclass(frozen=True)
class Threshold:
    """One threshold over the repeats: mean, spread (max - min) and how many repeats found it."""
    mean: float | None
    spread: float | None
    found: int
    of: int

    def as_dict(self) -> dict:
        r = (lambda v: None if v is None else round(v, 4))
        return {"mean": r(self.mean), "spread": r(self.spread), "found": self.found, "of": self.of}


def summarise(results: list[RampResult]) -> dict[str, dict[str, Threshold]]:
    """Per direction (``raise``, ``lower``): ``first_flow``, ``motion``, ``saturation``, in |current|."""
    out = {}
    for d, name in ((1, "raise"), (-1, "lower")):
        rs = [r for r in results if r.direction == d]
        if not rs:
            continue
        row = {}
        for key in ("first_flow", "motion", "saturation"):
            vals = [getattr(r, key) for r in rs]
            vals = [abs(v.current if isinstance(v, Onset) else v) for v in vals if v is not None]
            row[key] = Threshold(float(np.mean(vals)) if vals else None, float(np.ptp(vals)) if vals else None,
                                 len(vals), len(rs))
        out[name] = row
    return out
