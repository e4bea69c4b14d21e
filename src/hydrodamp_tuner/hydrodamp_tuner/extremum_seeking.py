"""Discrete-time extremum seeking of seed Fig. 29 (after Ariyur and Krstic, 2003), for several gains.

One iteration k is one episode: the gains theta(k) are run, the episode's cost J(k) measured, and

    eta(k)       = J(k) - J(k-1) - phi eta(k-1)             high-pass (z - 1)/(z + phi) of Fig. 29
    xi_i(k)      = eta(k) beta cos(w_i k - Phi_i)            demodulation, one frequency per gain
    theta^_i(k+1) = theta^_i(k) - gamma xi_i(k)              integration, times -gamma
    theta_i(k+1)  = theta^_i(k+1) + alpha cos(w_i (k+1))     plus the dither

The seed writes the filter's pole as z = -phi: a high-pass needs it inside the unit circle, |phi| < 1;
phi < 0 puts it on the positive real axis (a smooth first-order high-pass), phi = 0 is a plain
difference. With J(k) ~ J0 + g_i alpha cos(w_i k) the high-passed cost is |H| g_i alpha
cos(w_i k + arg H(w_i)); demodulating with cos(w_i k - Phi_i) leaves a mean of |H| g_i alpha
cos(arg H + Phi_i) / 2, so the phase Phi_i defaults to -arg H(w_i): xi_i is then in phase with the
dither's effect on J and its mean is the gradient, E[xi_i] = alpha beta |H(w_i)| dJ/du_i / 2.

Every gain is searched in normalised units u in [-1, 1] over its bounds (so gains of different
size, P* per MPa and D* per MPa/s, move alike) - linearly, or, for a gain with a ``scale``, through
asinh(gain / scale): then a step in u moves a gain near zero by about ``scale`` times it and a large
gain by a fixed fraction of itself, so a point whose best gain is a tenth of the bound (the crane's
part-lever points) is resolved as finely as one whose best gain is near it. The estimate theta^ is kept alpha inside the bounds
so the perturbed gains never leave them, and each gain has its own dither frequency (a shared one
could not tell the gains' effects apart). The cost should be normalised (the tuner divides by the
open-loop cost), so gamma is dimensionless and one setting suits every scheduling point.

Two additions to the seed's loop, both off with ``alpha_decay = 1`` and ``max_step = inf``: the
dither shrinks geometrically to ``alpha_min`` (a large dither explores early, a small one leaves a
precise end point; the demodulation amplitude shrinks with it, so noise in J is not integrated at
full gain at the end), and one iteration moves theta^ at most ``max_step`` (a cost jump, an episode
that went badly, cannot throw the gains across the range).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

# rad per iteration; distinct, none a multiple or a sum/difference of the others, below Nyquist (pi)
DEFAULT_OMEGAS = (0.71 * math.pi, 0.53 * math.pi, 0.37 * math.pi, 0.89 * math.pi)


@dataclass(frozen=True)
class GainBounds:
    """One tuned parameter: its name, the range it may take and where the search starts; ``scale``
    (the gain's unit, > 0) normalises through asinh(gain / scale) instead of linearly."""
    name: str
    lower: float
    upper: float
    start: float = 0.0          # the seed starts from zero gains (the machine without control)
    scale: float | None = None

    def __post_init__(self) -> None:
        if not self.lower < self.upper:
            raise ValueError(f"{self.name}: lower bound {self.lower} must be below upper bound {self.upper}")
        if not self.lower <= self.start <= self.upper:
            raise ValueError(f"{self.name}: start {self.start} outside [{self.lower}, {self.upper}]")
        if self.scale is not None and not self.scale > 0.0:
            raise ValueError(f"{self.name}: scale {self.scale} must be positive")

    def linear(self) -> "GainBounds":
        """The same bounds normalised linearly (the seed's search), whatever the ``scale``."""
        return replace(self, scale=None)

    def _warp(self, value: float) -> float:
        return value if self.scale is None else math.asinh(value / self.scale)

    def normalise(self, value: float) -> float:
        lo, hi = self._warp(self.lower), self._warp(self.upper)
        return (2.0 * self._warp(value) - hi - lo) / (hi - lo)

    def denormalise(self, u: float) -> float:
        lo, hi = self._warp(self.lower), self._warp(self.upper)
        v = 0.5 * (hi + lo) + 0.5 * u * (hi - lo)
        if self.scale is not None:
            v = self.scale * math.sinh(v)
        return min(max(v, self.lower), self.upper)      # no rounding spill past a bound at u = +-1


@dataclass(frozen=True)
class ESConfig:
    # a wide first dither: a saturating valve leaves the cost flat around zero gains, and the
    # search sees a gradient only once the dither reaches past that plateau
    alpha: float = 0.35                 # dither amplitude, normalised units
    beta: float = 1.0                   # demodulation amplitude
    gamma: float = 2.0                  # integrator gain (cost normalised to ~1)
    phi: float = -0.3                   # high-pass of Fig. 29: pole at z = -phi
    omegas: tuple[float, ...] = DEFAULT_OMEGAS
    phases: tuple[float, ...] | None = None   # Phi_i; None: -arg H(w_i), the high-pass's phase undone
    alpha_decay: float = 0.97           # dither shrinks by this per iteration ...
    alpha_min: float = 0.03             # ... down to this, so the end point is precise
    max_step: float = 0.15              # largest move of theta^ per iteration (normalised)

    def __post_init__(self) -> None:
        if not 0.0 < self.alpha < 0.5 or not 0.0 < self.alpha_min <= self.alpha:
            raise ValueError(f"alpha {self.alpha}, alpha_min {self.alpha_min}: need 0 < alpha_min <= alpha < 0.5 (normalised)")
        if not abs(self.phi) < 1.0:
            raise ValueError(f"phi {self.phi}: the high-pass pole -phi must lie inside the unit circle")
        if self.gamma <= 0 or self.beta <= 0:
            raise ValueError("gamma and beta must be positive")
        if len(set(self.omegas)) != len(self.omegas) or not all(0 < w < math.pi for w in self.omegas):
            raise ValueError(f"dither frequencies {self.omegas} must be distinct and in (0, pi) rad/iteration")


@dataclass
class ESState:
    k: int = 0
    j_prev: float = math.nan
    eta: float = 0.0
    theta_hat: np.ndarray = field(default_factory=lambda: np.zeros(0))   # normalised
    alpha: float = 0.0


class ExtremumSeeker:
    """Ask :meth:`gains` what to run, run it, give the cost to :meth:`update`; repeat."""

    def __init__(self, bounds: list[GainBounds], config: ESConfig | None = None):
        cfg = config or ESConfig()
        n = len(bounds)
        if n == 0:
            raise ValueError("nothing to tune: no gains given")
        if n > len(cfg.omegas):
            raise ValueError(f"{n} gains need {n} dither frequencies, the config has {len(cfg.omegas)}")
        self.bounds, self.cfg = list(bounds), cfg
        self.omegas = np.array(cfg.omegas[:n])
        self.phases = (np.array(cfg.phases[:n]) if cfg.phases is not None
                       else -np.array([self.highpass_phase(w) for w in self.omegas]))
        u0 = np.array([b.normalise(b.start) for b in bounds])
        self.state = ESState(theta_hat=u0, alpha=cfg.alpha)
        self._limit()

    def highpass_phase(self, w: float) -> float:
        """arg H(e^{jw}) of the high-pass (z - 1)/(z + phi), rad."""
        z = np.exp(1j * w)
        return float(np.angle((z - 1.0) / (z + self.cfg.phi)))

    def _limit(self) -> None:
        # keep the estimate alpha inside the bounds: theta = theta^ + alpha cos(.) never leaves them
        m = 1.0 - self.state.alpha
        np.clip(self.state.theta_hat, -m, m, out=self.state.theta_hat)

    def normalised(self) -> np.ndarray:
        """theta(k) in normalised units: the estimate plus this iteration's dither."""
        s = self.state
        return s.theta_hat + s.alpha * np.cos(self.omegas * s.k)

    def gains(self) -> np.ndarray:
        """theta(k): the gains to run at this iteration, in their own units."""
        return np.array([b.denormalise(u) for b, u in zip(self.bounds, self.normalised())])

    def estimate(self) -> np.ndarray:
        """theta^(k): the current estimate of the optimum, without dither, in the gains' units."""
        return np.array([b.denormalise(u) for b, u in zip(self.bounds, self.state.theta_hat)])

    def update(self, cost: float) -> None:
        """Feed J(k) of the gains :meth:`gains` returned; advances to iteration k + 1."""
        if not math.isfinite(cost):
            raise ValueError(f"cost {cost} at iteration {self.state.k} is not finite")
        s, c = self.state, self.cfg
        if math.isnan(s.j_prev):
            s.eta = 0.0                      # the filter starts at rest on the first cost
        else:
            s.eta = cost - s.j_prev - c.phi * s.eta
        s.j_prev = cost
        # beta shrinks with the dither: measurement noise in J is not integrated at full gain once
        # the dither (and with it the gradient signal) is small
        xi = s.eta * c.beta * (s.alpha / c.alpha) * np.cos(self.omegas * s.k - self.phases)
        step = np.clip(-c.gamma * xi, -c.max_step, c.max_step)
        s.theta_hat = s.theta_hat + step
        s.k += 1
        s.alpha = max(c.alpha_min, s.alpha * c.alpha_decay)
        self._limit()
