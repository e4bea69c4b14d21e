"""Cost functions J(k): one number per episode for how much the target output vibrated.

| kind | formula | seed |
|---|---|---|
| ``j_psi`` | int_{t1}^{t2} abs(psi(k, t) - psi_D(t)) dt, psi_D the polynomial fit of iteration 1 | Eq. 6.41, 7.2 |
| ``integral_abs`` | int_{t1}^{t2} abs(y(k, t)) dt (y an acceleration: J_cab, J_bkt) | Eq. 9.3 |
| ``fft_band`` | int_{f1}^{f2} mod_FFT(y) df, the one-sided amplitude spectrum over a band | Eq. 9.4 |
| ``travel_loss`` | max(0, abs(dpsi(k) - dpsi(1)) / abs(dpsi(1)) - tol), dpsi = psi(t2) - psi(t1): the share of the motion lost or gained beyond a tolerance | (speed kept) |
| ``final_offset`` | max(0, abs(y(k, t2) - y(1, t2)) - tol), tol in the target's unit: where the boom ends against where the open loop ends, beyond a tolerance (a damped stop must not leave the boom elsewhere). ``from_t1``: max(0, abs(dy(k) - dy(1)) - tol), dy = y(t2) - y(t1), 0 if dy(k) lies between 0 and dy(1): where the boom ends from where it was at t1 (a stop: the release), as ``performance.stop_fails`` judges it | (position kept) |
| ``creep`` | max(0, abs(dy(k) - dy(1)) - tol), dy = y(t2) - y(t1) (each the mean of 10 samples): how far the boom moves over a window after a stop beyond the open loop's own drift, tol in the target's unit | (position kept) |
| ``weighted`` | sum_i w_i J_i / J_i(1), each term normalised by its own iteration-1 value (a term that is 0 at iteration 1, like ``travel_loss``, is taken as it is) | 10.4 trade-off |

``integral_abs`` and ``fft_band`` take an optional zero-phase high-pass (``highpass_hz``): an
accelerometer on a boom that changes angle reads a slowly changing share of g that is not vibration.
Each function is pure (arrays in, float out); :class:`Cost` holds what iteration 1 fixes (psi_D,
the normalisers) so that every later iteration is scored against the same reference.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from scipy import signal

from hydrodamp_controller.performance import Reference, j_psi, reference_fit

# older plans name the tuned section's joint angle ``psi`` (the crane's outer boom); it is ``angle`` on every machine
TARGET_ALIASES = {"psi": "angle"}

COST_KINDS = ("j_psi", "integral_abs", "fft_band", "travel_loss", "final_offset", "creep", "weighted")


def _window(t: np.ndarray, t1: float, t2: float) -> np.ndarray:
    s = (t >= t1) & (t <= t2)
    if s.sum() < 10:
        raise ValueError(f"cost window [{t1}, {t2}] s holds fewer than 10 samples of the episode")
    return s


def _highpass(t: np.ndarray, y: np.ndarray, cutoff_hz: float | None) -> np.ndarray:
    if not cutoff_hz:
        return y
    fs = 1.0 / float(np.median(np.diff(t)))
    sos = signal.butter(2, cutoff_hz, "highpass", fs=fs, output="sos")
    return signal.sosfiltfilt(sos, y)


def integral_abs(t: np.ndarray, y: np.ndarray, t1: float, t2: float, highpass_hz: float | None = None) -> float:
    """Eq. 9.3: J = int_{t1}^{t2} |y| dt (trapezoidal rule)."""
    yf = _highpass(t, np.asarray(y, float), highpass_hz)
    s = _window(t, t1, t2)
    return float(np.trapezoid(np.abs(yf[s]), t[s]))


def travel(t: np.ndarray, y: np.ndarray, t1: float, t2: float) -> float:
    """y(t2) - y(t1): how far the boom went over the window (mean of the last 10 samples at t2)."""
    s = _window(t, t1, t2)
    ys = np.asarray(y)[s]
    return float(np.mean(ys[-10:]) - ys[0])


def end_value(t: np.ndarray, y: np.ndarray, t2: float) -> float:
    """y at t2: the mean of the 10 samples up to it (a sensor's noise averaged)."""
    i = int(np.searchsorted(t, t2, side="right"))
    if i < 10:
        raise ValueError(f"fewer than 10 samples up to t = {t2} s")
    return float(np.mean(np.asarray(y)[i - 10:i]))


def drift(t: np.ndarray, y: np.ndarray, t1: float, t2: float) -> float:
    """y(t2) - y(t1), each the mean of the 10 samples up to it: where a boom at rest went."""
    return end_value(t, y, t2) - end_value(t, y, t1)


def amplitude_spectrum(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum: a sine of amplitude A on a bin reads A there."""
    n = len(y)
    dt = float(np.median(np.diff(t)))
    mag = np.abs(np.fft.rfft(y)) * 2.0 / n
    mag[0] *= 0.5
    return np.fft.rfftfreq(n, dt), mag


def fft_band(t: np.ndarray, y: np.ndarray, t1: float, t2: float, f1: float = 0.0, f2: float = 8.0,
             highpass_hz: float | None = None) -> float:
    """Eq. 9.4: J = int_{f1}^{f2} mod_FFT(y) df over the samples in [t1, t2] (seed: 0-8 Hz)."""
    if not 0.0 <= f1 < f2:
        raise ValueError(f"band [{f1}, {f2}] Hz must satisfy 0 <= f1 < f2")
    yf = _highpass(t, np.asarray(y, float), highpass_hz)
    s = _window(t, t1, t2)
    f, mag = amplitude_spectrum(t[s], yf[s])
    b = (f >= f1) & (f <= f2)
    if b.sum() < 2:
        raise ValueError(f"band [{f1}, {f2}] Hz holds fewer than 2 FFT bins of a {t[s][-1] - t[s][0]:.2f} s window")
    return float(np.trapezoid(mag[b], f[b]))


@dataclass
class CostSpec:
    """What the episode YAML says about the cost (``cost:`` block).

    ``target`` names the signal the cost is computed on (see ``episode.TARGETS``): for example
    ``psi`` (the tuned section's angle, deg), ``accelerometer`` (its across-boom reading, m/s^2) or
    ``p_raise`` (the raise workport pressure, bar)."""
    kind: str = "j_psi"
    target: str = "angle"
    t1: float | None = None          # s; None: the first lever step of the episode
    t2: float | None = None          # s; None: the end of the episode
    f1: float = 0.0                  # Hz (fft_band)
    f2: float = 8.0
    highpass_hz: float | None = None
    end_tol: float = 0.1             # j_psi: psi_D meets iteration 1 at t1, t2 within this (deg)
    tolerance: float = 0.0           # travel_loss: this share of the motion may be lost for free;
                                     # final_offset: this much (target unit) off the open loop's end is free;
                                     # creep: this much drift (target unit) beyond the open loop's is free
    terms: list[tuple[float, "CostSpec"]] = field(default_factory=list)   # weighted: (w_i, spec_i)
    from_t1: bool = False            # final_offset: the end from y(t1), not the absolute end (see judged_from_t1)

    def __post_init__(self) -> None:
        if self.kind not in COST_KINDS:
            raise ValueError(f"cost kind {self.kind!r}: must be one of {', '.join(COST_KINDS)}")
        if self.kind == "weighted" and not self.terms:
            raise ValueError("a weighted cost needs terms: [[weight, {kind: ...}], ...]")
        self.target = TARGET_ALIASES.get(self.target, self.target)

    def targets(self) -> set[str]:
        return set().union(*(t.targets() for _, t in self.terms)) if self.kind == "weighted" else {self.target}


def judged_from_t1(spec: CostSpec) -> CostSpec:
    """``spec`` with every final_offset term judged from y(t1) (a stop's release) instead of the
    absolute end. For live episodes: on a machine the travel before a release differs from run to
    run at the same gains by more than the tolerance (the lever's timing, the valve, the machine's
    own scatter: at full lever a tenth of a second is over a degree), and the absolute end charged
    that to the stop. In-process the runs are repeatable and the plan's own judgement holds."""
    if spec.kind == "weighted":
        return replace(spec, terms=[(w, judged_from_t1(s)) for w, s in spec.terms])
    return replace(spec, from_t1=True) if spec.kind == "final_offset" else spec


def target_signal(signals: dict[str, np.ndarray], target: str) -> np.ndarray:
    """The target's array from ``signals``, found under its name or any of its aliases."""
    if target in signals:
        return signals[target]
    for alias, name in TARGET_ALIASES.items():
        if name == target and alias in signals:
            return signals[alias]
    raise KeyError(f"no signal for the cost target {target!r} (have {', '.join(sorted(signals))})")


class Cost:
    """A cost fixed by iteration 1: ``Cost(spec, t, signals_1)``, then ``cost(t, signals_k)``.

    ``signals`` maps target names to arrays over t (psi in deg for j_psi)."""

    def __init__(self, spec: CostSpec, t: np.ndarray, signals1: dict[str, np.ndarray], t_step: float = 0.0):
        self.spec = spec
        self.t1 = spec.t1 if spec.t1 is not None else t_step
        self.t2 = spec.t2 if spec.t2 is not None else float(t[-1])
        self.reference: Reference | None = None
        self.terms: list[tuple[float, Cost, float]] = []
        self.travel1 = 0.0
        self.final1 = 0.0                  # final_offset: the open loop's y(t2) - y(t1)
        self.drift1 = 0.0
        if spec.kind == "travel_loss":
            self.travel1 = travel(t, target_signal(signals1, spec.target), self.t1, self.t2)
            if self.travel1 == 0.0:
                raise ValueError(f"travel_loss: {spec.target} does not move in [{self.t1}, {self.t2}] s at iteration 1")
        elif spec.kind == "final_offset":
            y1 = target_signal(signals1, spec.target)
            self.final1 = drift(t, y1, self.t1, self.t2) if spec.from_t1 else end_value(t, y1, self.t2)
        elif spec.kind == "creep":
            self.drift1 = drift(t, target_signal(signals1, spec.target), self.t1, self.t2)
        elif spec.kind == "j_psi":
            self.reference = reference_fit(t, target_signal(signals1, spec.target), self.t1, self.t2, spec.end_tol)
        elif spec.kind == "weighted":
            for w, sub in spec.terms:
                c = Cost(sub, t, signals1, t_step)
                self.terms.append((w, c, c(t, signals1) or 1.0))

    @property
    def notes(self) -> list[str]:
        """What iteration 1's references say of themselves (a j_psi fit that misses its ends)."""
        if self.reference is not None and self.reference.note:
            return [self.reference.note]
        return [n for _, c, _ in self.terms for n in c.notes]

    def __call__(self, t: np.ndarray, signals: dict[str, np.ndarray]) -> float:
        s = self.spec
        if s.kind == "weighted":
            return float(sum(w * c(t, signals) / n for w, c, n in self.terms))
        y = target_signal(signals, s.target)
        if s.kind == "j_psi":
            return j_psi(t, y, self.reference)
        if s.kind == "travel_loss":
            return max(0.0, abs(travel(t, y, self.t1, self.t2) - self.travel1) / abs(self.travel1) - s.tolerance)
        if s.kind == "final_offset":
            if not s.from_t1:
                return max(0.0, abs(end_value(t, y, self.t2) - self.final1) - s.tolerance)
            d, o = drift(t, y, self.t1, self.t2), self.final1
            if abs(d) <= abs(o) and d * o >= 0.0:
                return 0.0                 # stopped closer to where it was at t1, on the same side
            return max(0.0, abs(d - o) - s.tolerance)
        if s.kind == "creep":
            return max(0.0, abs(drift(t, y, self.t1, self.t2) - self.drift1) - s.tolerance)
        if s.kind == "integral_abs":
            return integral_abs(t, y, self.t1, self.t2, s.highpass_hz)
        return fft_band(t, y, self.t1, self.t2, s.f1, s.f2, s.highpass_hz)
