"""Live fine-tuning in tens of episodes: a Gaussian-process model of J over the gains, searched
inside a trust region and a safe set.

Extremum seeking (the seed's Table 3) estimates the gradient from a dither and needs hundreds of
episodes; a machine gives tens, each a real motion. Here every episode's J / J_ol is kept and a
Gaussian process models it over the gains (normalised to [-1, 1] over their bounds):

    J(g) / J_ol  ~  m(g) + f(g),      f ~ GP(0, c^2 RBF(l)),      y = J / J_ol + e,  e ~ N(0, s_n^2)

- m is the prior mean: the offline model's J / J_ol at the gains relative to its J at the start,
  anchored at the start's measured cost, m(g) = J_start + J_model(g) - J_model(g_0) (the
  description the schedule was tuned on, scored in-process on a grid and interpolated), so the
  episodes only have to correct what the model got wrong in shape, not its level; without one, the
  start's cost (a constant). The model is a hypothesis the episodes test: a GP is fitted with each
  mean, and the model's is used only while its log marginal likelihood is no lower than the
  constant's. A description of another structure than the machine may put its optimum at the start
  (the offline tuner put the start there) where the machine's is elsewhere: with its mean nothing
  but the start is safe, and no episode could ever show it wrong - so where the model would only
  re-run the start, the constant's safe set proposes (the episodes alone, as without a model).
- s_n is measured: the spread of the start's repeats (``START_REPEATS``, floored at
  ``NOISE_FLOOR``) is its lower bound, and the marginal likelihood may raise it where the episodes
  scatter more; c and l are fitted the same way within bounds (scikit-learn's
  GaussianProcessRegressor: a maintained implementation of exactly this, its hyperparameter fit
  included, where a hand-written Cholesky would be the same algebra and none of the checks).
- the next gains minimise the lower confidence bound mu - beta sd (optimism: they either improve or
  teach the model most where it might) over candidates inside the **trust region** (a box of
  half-width ``radius`` about the best mean so far, in normalised units: no jump across the range
  on a model of a handful of points; widened after an improvement or an episode that cost what the
  start does - a plateau, where only a wider step finds the slope -, narrowed after one that cost
  more) and
  inside the **safe set**: candidates whose upper bound mu + beta sd is no worse than the start
  as one more run of it could score (its measured mean plus beta s_n). A candidate the model
  cannot promise to be safe is never run; the start always is.
- the result is the gains of lowest posterior mean plus one sd among those run (not the single
  best episode: that is luck as often as not); the caller confirms it by interleaved repeats
  before writing it.
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .extremum_seeking import GainBounds

START_REPEATS = 3         # episodes at the start: its cost and the noise
NOISE_FLOOR = 0.02        # J / J_ol: below this three repeats' spread is their luck, not the noise
BETA = 2.0                # confidence bounds at +/- 2 sd
GRID = 41                 # candidates per gain axis in the trust region
RADIUS = (0.05, 0.15, 0.6)   # trust region half-width: smallest, first, largest (normalised units)
GROW, SHRINK = 1.6, 0.5
MODEL_ERROR, MODEL_ERROR_MIN = 0.2, 0.05   # the prior sd of the model's error in J / J_ol, and its floor


@dataclass
class SafeBayesConfig:
    beta: float = BETA
    radius: float = RADIUS[1]
    noise_floor: float = NOISE_FLOOR
    seed: int = 0


@dataclass
class SafeBayes:
    """The search's state: the episodes run (normalised gains, J / J_ol), the trust region."""
    bounds: list[GainBounds]
    start: np.ndarray                                   # gains, plan order
    prior: Callable[[np.ndarray], np.ndarray] | None = None   # (n, d) gains -> (n,) J / J_ol of the model
    cfg: SafeBayesConfig = field(default_factory=SafeBayesConfig)

    def __post_init__(self) -> None:
        self.lo = np.array([b.lower for b in self.bounds])
        self.hi = np.array([b.upper for b in self.bounds])
        self.X: list[np.ndarray] = []
        self.y: list[float] = []
        self.radius = self.cfg.radius
        self.gp = None
        self.use_prior = self.prior is not None      # the model's mean in use (else the constant's)
        self._gps: dict[bool, object] = {}
        self._lml: dict[bool, float] = {}

    # -- units ---------------------------------------------------------------------------------
    def normalise(self, g) -> np.ndarray:
        return 2.0 * (np.asarray(g, float) - self.lo) / (self.hi - self.lo) - 1.0

    def gains_of(self, u) -> np.ndarray:
        # clipped: u = 1 comes back a rounding past the bound, and the controller refuses that
        return np.clip(self.lo + (np.asarray(u, float) + 1.0) * 0.5 * (self.hi - self.lo), self.lo, self.hi)

    def _m(self, U: np.ndarray, with_prior: bool | None = None) -> np.ndarray:
        with_prior = self.use_prior if with_prior is None else with_prior
        if self.prior is None or not with_prior:
            return np.full(len(U), self.start_cost)
        g = self.gains_of(U)
        at_start = float(np.asarray(self.prior(np.atleast_2d(self.start)), float)[0])
        return np.asarray(self.prior(g), float) - at_start + self.start_cost

    # -- what the episodes said ------------------------------------------------------------------
    @property
    def start_runs(self) -> list[float]:
        u0 = self.normalise(self.start)
        return [y for x, y in zip(self.X, self.y) if np.allclose(x, u0)]

    @property
    def start_cost(self) -> float:
        return float(np.mean(self.start_runs)) if self.start_runs else math.nan

    @property
    def noise(self) -> float:
        runs = self.start_runs
        sd = float(np.std(runs, ddof=1)) if len(runs) > 1 else 0.0
        return max(sd, self.cfg.noise_floor)

    @property
    def safe_limit(self) -> float:
        """The upper bound no candidate may exceed: the start's cost as one more run of it could
        score it (its mean plus beta times the episodes' noise)."""
        return self.start_cost + self.cfg.beta * self.noise

    def observe(self, gains, cost: float) -> None:
        """One episode's J / J_ol at ``gains``; the trust region follows what it said, and the model
        is refitted."""
        u = self.normalise(gains)
        searched = len(self.start_runs) >= START_REPEATS and not np.allclose(u, self.normalise(self.start))
        if searched:
            best_run = min(self.y)
            if cost < best_run - self.noise / 2 or abs(cost - self.start_cost) <= 2.0 * self.noise:
                # an improvement, or a plateau (the dither of a saturated valve): look further
                self.radius = min(self.radius * GROW, RADIUS[2])
            else:
                self.radius = max(self.radius * SHRINK, RADIUS[0])
        self.X.append(u)
        self.y.append(float(cost))
        self._fit()

    def _fit(self) -> None:
        """The GP of the episodes about the constant mean, and about the model's if there is one;
        the model's is used while its log marginal likelihood is no lower than the constant's. Before
        the start has run there is no level to model about (an episode elsewhere waits for it)."""
        if not self.start_runs:
            self.gp = None
            return
        for with_prior in ((False, True) if self.prior is not None else (False,)):
            self._gps[with_prior], self._lml[with_prior] = self._fit_one(with_prior)
        self.use_prior = self.prior is not None and self._lml[True] >= self._lml[False] - 1e-9
        self.gp = self._gps[self.use_prior]

    def _fit_one(self, with_prior: bool):
        from sklearn.gaussian_process import GaussianProcessRegressor
        from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
        X, y = np.array(self.X), np.array(self.y)
        resid = y - self._m(X, with_prior)
        d = X.shape[1]
        # the model's error is a priori some tenths of J_ol (a wrong description's optimum scored 0.2-0.5
        # from the machine's); fitted, it may not shrink below MODEL_ERROR_MIN on a handful of points
        amp = max(float(np.var(resid)), MODEL_ERROR ** 2)
        # the noise no lower than the start's repeats say: elsewhere (stick-slip, a valve near its
        # overlap) the episodes may scatter more, and the likelihood may say so
        n2 = self.noise ** 2
        kernel = (ConstantKernel(amp, (MODEL_ERROR_MIN ** 2, 4.0)) * RBF(np.full(d, 0.3), (0.05, 3.0))
                  + WhiteKernel(n2, (n2, max(16.0 * n2, 1e-3))))
        gp = GaussianProcessRegressor(kernel, normalize_y=False, n_restarts_optimizer=2,
                                      random_state=self.cfg.seed)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")        # a length scale at its bound is an answer, not an error
            gp.fit(X, resid)
        return gp, float(gp.log_marginal_likelihood_value_)

    @property
    def fitted_noise(self) -> float:
        """The episodes' noise sd the model settled on (at least the start's repeats')."""
        if self.gp is None:
            return self.noise
        return float(math.sqrt(self.gp.kernel_.k2.noise_level))

    def predict(self, gains) -> tuple[np.ndarray, np.ndarray]:
        """Posterior mean and sd of J / J_ol at ``gains`` ((n, d)), the noise excluded."""
        U = self.normalise(np.atleast_2d(gains))
        if self.gp is None:
            return self._m(U), np.full(len(U), math.inf)
        mu, sd = self.gp.predict(U, return_std=True)
        sd = np.sqrt(np.maximum(sd ** 2 - self.fitted_noise ** 2, 0.0))
        return self._m(U) + mu, sd

    # -- the next episode --------------------------------------------------------------------------
    def best(self) -> np.ndarray:
        """The gains run whose posterior mean plus one sd is lowest: of two gains the model rates
        alike, the one more runs stand behind (one lucky episode does not make a result)."""
        if not self.X:
            return np.array(self.start, float)
        G = self.gains_of(np.array(self.X))
        mu, sd = self.predict(G)
        return G[int(np.argmin(mu + sd))]

    def propose(self) -> np.ndarray | None:
        """The next gains to run: the start until it has ``START_REPEATS`` runs, then the lowest
        lower bound in the trust region among the safe candidates; None if none is safe but the ones
        already run (the search has nothing to learn it could risk)."""
        if len(self.start_runs) < START_REPEATS:
            return np.array(self.start, float)
        g = self._propose()
        if self.use_prior and (g is None or np.allclose(self.normalise(g), self.normalise(self.start))):
            # the model holds nothing but the start safe: an episode there teaches nothing, and the
            # model could never be shown wrong - the episodes alone propose
            self.use_prior, self.gp = False, self._gps[False]
            g = self._propose()
        return g

    def _propose(self) -> np.ndarray | None:
        c = self.normalise(self.best())
        axes = [np.clip(np.linspace(ci - self.radius, ci + self.radius, GRID), -1.0, 1.0) for ci in c]
        U = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=1)
        G = self.gains_of(U)
        mu, sd = self.predict(G)
        safe = mu + self.cfg.beta * sd <= self.safe_limit
        if not safe.any():
            return None
        lcb = np.where(safe, mu - self.cfg.beta * sd, np.inf)
        return G[int(np.argmin(lcb))]


def model_prior(score: Callable[[np.ndarray], float], bounds: list[GainBounds], centre: np.ndarray,
                half_width: float = RADIUS[2], n: int = 5) -> Callable[[np.ndarray], np.ndarray]:
    """The offline model's J / J_ol as a prior mean: ``score`` (gains -> J / J_ol, in-process) on an
    n x n ... grid of half-width ``half_width`` (normalised) about ``centre``, linearly interpolated
    (scipy's RegularGridInterpolator; outside the grid its nearest edge)."""
    from scipy.interpolate import RegularGridInterpolator
    lo = np.array([b.lower for b in bounds])
    hi = np.array([b.upper for b in bounds])
    c = 2.0 * (np.asarray(centre, float) - lo) / (hi - lo) - 1.0
    axes = [np.unique(np.clip(np.linspace(ci - half_width, ci + half_width, n), -1.0, 1.0)) for ci in c]
    pts = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=1)
    gains = lo + (pts + 1.0) * 0.5 * (hi - lo)
    values = np.array([min(score(g), 10.0) for g in gains]).reshape([len(a) for a in axes])
    interp = RegularGridInterpolator(axes, values, bounds_error=False, fill_value=None)

    def prior(g: np.ndarray) -> np.ndarray:
        u = 2.0 * (np.atleast_2d(g) - lo) / (hi - lo) - 1.0
        u = np.clip(u, [a[0] for a in axes], [a[-1] for a in axes])
        return interp(u)
    return prior
