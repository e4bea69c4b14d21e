"""The in-process backend: seed Table 3 on the plant and controller cores, no DDS.

Iteration 1 runs the episode with zero gains (the machine without control): it fixes the cost's
reference (psi_D of Eq. 6.41) and the open-loop cost J_ol that every later cost is divided by, so
the extremum seeker sees J(k) / J_ol, about 1 at the start whatever the point. Iterations 2.. run
the gains the seeker asks for, until theta^ has moved less than ``tolerance`` (normalised) over
``window`` iterations or ``max_iterations`` ran. The point's result is the better of theta^ (run
once more) and the best gains any iteration ran: in-process episodes are repeatable (the sensor
noise is seeded), so the best iteration's cost is a true cost of those gains.

The points of a plan are independent: :func:`plan_tuning.tune_plan` maps :func:`tune_point` over any
``concurrent.futures.Executor`` (a ``ProcessPoolExecutor`` on this machine, a cluster's executor,
for example Dask's ``Client.get_executor()``, for a large machine family).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.machine import Machine
from hydrodamp_controller.gain_schedule import GAIN_NAMES, GainTable, constant_schedule
from hydrodamp_controller.performance import drift_after_stop, stop_fails
from hydrodamp_tuner.closed_loop import LoopRun, run_closed_loop

from .costs import Cost
from .episode import Episode, signals
from .extremum_seeking import ExtremumSeeker, GainBounds
from .plan import TuningPlan
from .robust import RobustScorer
from .stability import check_point

# progress(point name, iteration, max iterations, normalised cost of that iteration)
Progress = Callable[[str, int, int, float], None]


class QueueProgress:
    """A Progress that puts its calls on a queue (picklable with a ``multiprocessing.Manager``
    queue): how worker processes report iterations to the parent's progress bar."""

    def __init__(self, queue):
        self.queue = queue

    def __call__(self, name: str, k: int, n: int, cost: float) -> None:
        self.queue.put((name, k, n, cost))


@dataclass
class Iteration:
    k: int
    gains: np.ndarray            # theta(k), in the plan's gain order
    cost: float                  # J(k) / J_ol
    estimate: np.ndarray         # theta^(k) after the update


@dataclass
class PointResult:
    episode: Episode
    gain_names: list[str]
    gains: np.ndarray            # the gains written to the schedule
    cost: float                  # J at those gains (the cost's own unit)
    open_loop_cost: float        # J at zero gains (iteration 1)
    iterations: int              # episodes the search ran (without iteration 1 and the final check)
    converged: bool
    history: list[Iteration] = field(default_factory=list)
    error: str = ""              # why the point failed, if it did
    note: str = ""               # why it is not converged, if the search can tell
    stability: dict | None = None   # stability.StabilityResult.record() of the written gains
    position: "StopPosition | None" = None   # a stop's: where the boom went with the written gains

    @property
    def flagged(self) -> bool:
        return bool(self.stability and self.stability.get("flagged"))

    @property
    def reduction_pct(self) -> float:
        return 100.0 * (1.0 - self.cost / self.open_loop_cost) if self.open_loop_cost > 0 else float("nan")

    def gain(self, name: str) -> float:
        return float(self.gains[self.gain_names.index(name)]) if name in self.gain_names else 0.0


def gains_tuple(names: list[str], values) -> tuple[float, float, float]:
    g = dict(zip(names, (float(v) for v in values)))
    return tuple(g.get(n, 0.0) for n in GAIN_NAMES)


def point_schedule(plan: TuningPlan, sections: list[str], section: str, gains, at_rest: bool = False,
                   motion: dict[str, GainTable] | None = None):
    """The schedule of one set of ``gains`` (plan order) on ``section``, with the plan's feedback,
    high-pass and angle hold: in both moving tables so they act whatever the lever does, or for a
    stop point (``at_rest``) in both tables for the lever at rest only. ``motion``: the moving tables
    (raise, lower) that damp the motion before the stop; None leaves that motion undamped."""
    g = gains_tuple([b.name for b in plan.gains], gains)
    tables = {"rest_after_raise": g, "rest_after_lower": g} if at_rest else {"raise": g, "lower": g}
    sched = constant_schedule(sections, {section: tables}, plan.feedback, plan.hp_cutoff_hz,
                              plan.angle_hold, plan.lp_cutoff_hz, plan.valve_overlap, plan.lowering_balance,
                              plan.rest_watch)
    if at_rest and motion:
        sched.tables[section].update(motion)
    return sched


def run_episode(plan: TuningPlan, machine: Machine, episode: Episode, gains,
                motion: dict[str, GainTable] | None = None, plant=None) -> LoopRun:
    """One episode with ``gains`` (plan order, see :func:`point_schedule`); None runs open loop (the
    valve gets the lever, ``motion`` or not). ``plant``: the machine the loop runs on if not the
    description's simulator (closed_loop.run_closed_loop; the controller still knows ``machine``)."""
    schedule = None if gains is None else point_schedule(plan, machine.section_names, episode.section, gains,
                                                         episode.at_rest, motion)
    return run_closed_loop(machine, episode.profile, schedule, episode.load, noise=plan.noise,
                           supervisor=plan.supervisor, delay_samples=plan.delay_samples, plant=plant)


class EpisodeScorer:
    """J of an episode's run against the reference its open-loop run (iteration 1) fixed.

    ``motion`` (a stop point): the moving tables that damp the motion before the stop in every run
    scored; the reference stays the machine without control, so a stop is judged against the open
    loop's ringing and final angle, as the controller that runs both tables will be."""

    def __init__(self, plan: TuningPlan, machine: Machine, episode: Episode,
                 motion: dict[str, GainTable] | None = None, plant=None):
        self.plan, self.machine, self.episode, self.plant = plan, machine, episode, plant
        self.motion = motion if episode.at_rest else None
        self.k = machine.section_names.index(episode.section)
        zero = np.zeros(len(plan.gains))
        run = run_episode(plan, machine, episode, zero, plant=plant)
        t, sig = self._signals(run)
        self.cost = Cost(episode.cost, t, sig, episode.t_window)
        self.open_loop_cost = self.cost(t, sig)
        self.open_loop_run = run
        if not self.open_loop_cost > 0.0:
            raise ValueError(f"{episode.name}: the open-loop cost is {self.open_loop_cost}: nothing to damp")
        # what zero gains of the point cost: the open loop, or for a stop with ``motion`` the damped
        # motion left to ring
        self.zero_cost = self.open_loop_cost if self.motion is None else self(zero)

    def _signals(self, run: LoopRun):
        return run.time, signals(run, self.k)

    def __call__(self, gains) -> float:
        """J (the cost's unit) of the episode with these gains."""
        return self.score(run_episode(self.plan, self.machine, self.episode, gains, self.motion, self.plant))

    def score(self, run: LoopRun) -> float:
        t, sig = self._signals(run)
        j = self.cost(t, sig)
        return j if math.isfinite(j) else math.inf


def converged(history: list[Iteration], window: int, tolerance: float, bounds: list[GainBounds]) -> bool:
    """theta^ moved less than ``tolerance`` over the last ``window`` iterations, in the search's own
    normalised units (half the range is 1; with a ``scale``, asinh units: near zero the fine search
    moves by a fraction of the scale, and measured against the range it looked converged early)."""
    if len(history) <= window:
        return False
    a, b = history[-1 - window].estimate, history[-1].estimate
    return bool(max(abs(bd.normalise(y) - bd.normalise(x)) for bd, x, y in zip(bounds, a, b)) < tolerance)


FINE_SUFFIX = " (fine)"   # the progress name of a point's second search
GRID_SUFFIX = " (grid)"   # ... and of a stop point's grid of candidates

FLAT = 0.01     # J/J_ol spread below this over every iteration: the dither never left a plateau


def flat_note(history: list[Iteration]) -> str:
    """Why the point is not converged if the cost did not change with the gains the search ran (a
    saturated valve, no authority within the dither, looks like this, and a 'converged' estimate
    there means nothing); "" otherwise."""
    c = [it.cost for it in history]
    flat = len(c) > 1 and max(c) - min(c) < FLAT
    return f"cost flat within {100 * FLAT:g} % over every iteration: no gradient seen" if flat else ""


def _search(plan: TuningPlan, score: EpisodeScorer, bounds: list[GainBounds], name: str,
            progress: Progress | None) -> tuple[np.ndarray, float, list[Iteration], bool]:
    """One extremum-seeking run from the plan's start gains: (gains, J, history, converged)."""
    j_ol = score.open_loop_cost
    es = ExtremumSeeker(bounds, plan.es)
    history: list[Iteration] = []
    best_g, best_j = np.zeros(len(bounds)), score.zero_cost
    if progress:
        progress(name, 0, plan.max_iterations, 1.0)
    is_converged = False
    for k in range(1, plan.max_iterations + 1):
        g = es.gains()
        j = score(g)
        jn = min(j / j_ol, 1e3)             # a diverging episode must not wreck the filter's state
        es.update(jn)
        history.append(Iteration(k, g, jn, es.estimate()))
        if j < best_j:
            best_g, best_j = g.copy(), j
        if progress:
            progress(name, k, plan.max_iterations, jn)
        if k >= plan.min_iterations and converged(history, plan.window, plan.tolerance, bounds):
            is_converged = True
            break
    est = es.estimate()
    j_est = score(est)
    gains, j = (est, j_est) if j_est <= best_j else (best_g, best_j)
    return gains, j, history, is_converged


def tune_point(plan: TuningPlan, episode: Episode, progress: Progress | None = None,
               motion: dict[str, GainTable] | None = None, incumbent: np.ndarray | None = None) -> PointResult:
    """Seed Table 3 for one scheduling point.

    The search normalises the gains linearly over their bounds. If the plan gives a gain a
    ``scale``, a second search from the same start runs in asinh(gain / scale) units (fine near
    zero, see extremum_seeking) and the point keeps the better of the two: at the crane's full lever
    the cost is flat around zero gains and only a wide dither finds the slope, at part lever the
    best gains are a tenth of the bound and a wide dither jumps over them. A stop point of a plan
    with a ``stop_grid`` then scores that grid (:func:`halving_grid`) and keeps its best if the
    searches end worse: the crane's stop costs are rugged (a factor 2 between D* 0.002 and 0.004 at
    P* 0), and at 130 deg / 1000 kg the seeker ended where the boom crept 0.18 deg while the grid
    held gains that leave it put. ``incumbent``: the gains
    a schedule already holds at this point (``tuner offline --keep``), scored on the same episode
    and kept if the searches end worse, so that re-tuning a point never writes gains its own cost
    rates below the ones it replaces (a search from zero at the crane's 100 deg / 500 kg stop ended
    on zero gains, 14 points below the shipped ones)."""
    names = [b.name for b in plan.gains]
    try:
        machine = load_machine(resolve_config(plan.machine))
        score = EpisodeScorer(plan, machine, episode, motion)
        if plan.variants:
            score = RobustScorer([score] + [EpisodeScorer(plan, load_machine(v), episode, motion) for v in plan.variants],
                                 plan.robust_quantile)
    except (ValueError, KeyError) as e:
        return PointResult(episode, names, np.zeros(len(names)), math.nan, math.nan, 0, False, error=str(e))
    j_ol = score.open_loop_cost
    linear = [b.linear() for b in plan.gains]
    gains, j, history, is_converged = _search(plan, score, linear, episode.name, progress)
    ran = list(history)                       # every episode either search ran, for safe_candidate
    won = ""
    if any(b.scale is not None for b in plan.gains):
        fine = _search(plan, score, plan.gains, episode.name + FINE_SUFFIX, progress)
        ran += fine[2]
        if fine[1] < j:
            won = f"the fine search (asinh scale) won: J/J_ol {fine[1] / j_ol:.3f} against {j / j_ol:.3f}"
            gains, j, history, is_converged = fine
    if episode.at_rest and plan.stop_grid:
        grid = halving_grid(plan.gains, plan.stop_grid)
        for k, g in enumerate(grid, 1):
            j_g = score(g)
            ran.append(Iteration(k, g, min(j_g / j_ol, 1e3), g))
            if progress:
                progress(episode.name + GRID_SUFFIX, k, len(grid), j_g / j_ol)
        best = min(ran[-len(grid):], key=lambda it: it.cost)
        if best.cost * j_ol < j:
            won = (f"the stop grid's best (of {len(grid)}) scored better than the search's: J/J_ol {best.cost:.3f} "
                   f"against {j / j_ol:.3f}")
            gains, j = best.gains.copy(), best.cost * j_ol
    if incumbent is not None and np.any(incumbent):
        inc = np.array(incumbent, float)
        j_inc = score(inc)
        ran.append(Iteration(0, inc, j_inc / j_ol, inc))
        if j_inc < j:
            won = (f"the kept schedule's gains scored better than the search's: J/J_ol {j_inc / j_ol:.3f} "
                   f"against {j / j_ol:.3f}; kept")
            gains, j = inc, j_inc
    flat = flat_note(history)
    is_converged = is_converged and not flat
    robust = ""
    if isinstance(score, RobustScorer):
        rel = score.relative(gains)
        robust = (f"robust over the description and {len(rel) - 1} draws (quantile {score.quantile:g}): J/J_ol "
                  f"{rel[0]:.3f} on the description, {max(rel[1:]):.3f} on the worst draw")
    note = "; ".join(n for n in (won, flat, robust, *getattr(getattr(score, "cost", None), "notes", ())) if n)
    motion = getattr(score, "motion", None)
    stab = stability_record(plan, machine, episode, gains, motion)
    if stab["flagged"] and plan.on_flagged == "safe":
        gains, j, stab, why = safe_candidate(plan, machine, episode, ran, j_ol, score.zero_cost, motion, score)
        note = (note + "; " if note else "") + why
    position = None
    open_loop = getattr(score, "open_loop_run", None)     # (a scorer without runs: the tests' static costs)
    if open_loop is not None and episode.t_release < episode.profile.duration:   # a stop: where did the boom go?
        position = StopPosition.of(episode, run_episode(plan, machine, episode, gains, motion), open_loop, score.k)
    return PointResult(episode, names, gains, j, j_ol, len(history), is_converged, history, note=note,
                       stability=stab, position=position)


SAFE_CANDIDATES = 12
BACK_OFF = (0.5, 0.25, 0.125)


def halving_grid(bounds: list[GainBounds], halvings: dict[str, int]) -> list[np.ndarray]:
    """Every combination of 0 and each bound halved 0 .. n-1 times, per gain (n = ``halvings``, 1 for
    a gain not named), zero gains left out: a grid fine near zero, where a stop's gains lie a
    decade apart (bench/stop_damping.py's bound uses the same)."""
    axes = []
    for b in bounds:
        n = halvings.get(b.name, 1)
        axes.append(sorted({0.0, *(v / 2 ** i for v in (b.lower, b.upper) if v != 0.0 for i in range(n))}))
    return [np.array(g) for g in itertools.product(*axes) if any(g)]


def safe_candidate(plan: TuningPlan, machine: Machine, episode: Episode, history: list[Iteration], j_ol: float,
                   j_zero: float, motion: dict[str, GainTable] | None = None,
                   score: Callable[[np.ndarray], float] | None = None):
    """The best gains the search ran that the stability check passes (in-process episodes repeat, so
    an iteration's cost is the cost of its gains); if none of the ``SAFE_CANDIDATES`` best does, the
    best gains backed off towards zero (``BACK_OFF``, scored by ``score``: a limit cycle grows with
    the gain, and the searches' best candidates cluster where the cost is lowest); zero gains
    (costing ``j_zero``: the machine without control, or a stop behind its moving tables) if none
    of those passes and beats them."""
    ranked = sorted(history, key=lambda it: it.cost)
    for it in ranked[:SAFE_CANDIDATES]:
        # better than zero gains, not than open loop: behind its moving tables a stop's zero gains can
        # ring more than the machine without control (the crane at 100 deg / 500 kg: 1.34 x)
        if it.cost * j_ol >= j_zero:
            break
        stab = stability_record(plan, machine, episode, it.gains, motion)
        if not stab["flagged"]:
            return it.gains.copy(), it.cost * j_ol, stab, (f"the best gains were flagged by the stability check: "
                                                           f"iteration {it.k}'s, the best that passes, written")
    if score is not None and ranked:
        for f in BACK_OFF:
            g = ranked[0].gains * f
            stab = stability_record(plan, machine, episode, g, motion)
            if not stab["flagged"]:
                j = score(g)
                if j < j_zero:
                    return g, j, stab, (f"the best gains were flagged by the stability check and so were the next "
                                        f"{SAFE_CANDIDATES - 1}: the best backed off to {f:g} x, which passes, written")
    zero = np.zeros(len(plan.gains))
    return zero, j_zero, stability_record(plan, machine, episode, zero, motion), \
        "every good candidate was flagged by the stability check: zero gains written"


def stability_record(plan: TuningPlan, machine: Machine, episode: Episode, gains,
                     motion: dict[str, GainTable] | None = None) -> dict:
    """Seed 6.3's check of the written gains (``stability``): a moving point at the lever its episode
    plays (a ride with the lever at zero: the valve at rest, judged linearly), a stop point at rest
    behind ``motion`` (the moving tables its episodes run), any feedback the plan uses."""
    r = check_point(machine, episode.section, episode.load, episode.profile.initial_angles, episode.direction,
                    gains_tuple([b.name for b in plan.gains], gains), plan.hp_cutoff_hz, plan.feedback,
                    plan.delay_samples, lever=0.0 if episode.at_rest else episode.lever, lp_cutoff_hz=plan.lp_cutoff_hz,
                    motion=motion if episode.at_rest else None)
    return r.record()


@dataclass(frozen=True)
class StopPosition:
    """Where the boom went after a stop, damped against open loop (deg; NaN: the episode has no
    stop): the final angles' difference, the drift once the stop had rung out
    (performance.drift_after_stop) and the final angle from each run's own release angle."""
    final_diff_deg: float = math.nan
    drift_deg: float = math.nan
    drift_open_loop_deg: float = math.nan
    from_release_deg: float = math.nan
    open_loop_from_release_deg: float = math.nan

    @classmethod
    def of(cls, episode: Episode, run: LoopRun, open_loop: LoopRun, k: int) -> "StopPosition":
        if episode.t_release >= episode.profile.duration:
            return cls()
        runs = (run, open_loop)
        drift = [drift_after_stop(r.time, np.degrees(r.angles[:, k]), episode.t_release) for r in runs]
        i = int(np.searchsorted(run.time, episode.t_release))
        rel = [math.degrees(r.angles[-1, k] - r.angles[min(i, len(r.time) - 1), k]) for r in runs]
        return cls(math.degrees(run.angles[-1, k] - open_loop.angles[-1, k]), *drift, *rel)

    @property
    def fails(self) -> str:
        """Why the stop fails on where the boom went ('' if it does not, or there is no stop)."""
        if math.isnan(self.final_diff_deg):
            return ""
        return stop_fails(self.drift_deg, self.drift_open_loop_deg, self.final_diff_deg, self.from_release_deg,
                          self.open_loop_from_release_deg)

    def cells(self) -> str:
        """Table cells: final angle diff, drift (open loop's), verdict."""
        if math.isnan(self.final_diff_deg):
            return "- | - | -"
        return (f"{self.final_diff_deg:+.2f} | {self.drift_deg:+.3f} ({self.drift_open_loop_deg:+.3f}) | "
                + (f"fails: {self.fails}" if self.fails else "ok"))


@dataclass
class Evaluation:
    episode: Episode
    open_loop_cost: float
    cost: float
    final_angle_diff_deg: float      # tuned minus open loop, at the end of the episode
    position: StopPosition = StopPosition()

    @property
    def reduction_pct(self) -> float:
        return 100.0 * (1.0 - self.cost / self.open_loop_cost)


def evaluate_schedule(plan: TuningPlan, schedule, episodes: list[Episode] | None = None) -> list[Evaluation]:
    """Each episode with the schedule as the controller uses it (table lookup at the episode's load
    and the boom's angle as it moves) against open loop, scored by the plan's cost, and for a stop
    where the boom went."""
    machine = load_machine(resolve_config(plan.machine))
    out = []
    for ep in episodes if episodes is not None else plan.episodes:
        score = EpisodeScorer(plan, machine, ep)
        run = run_closed_loop(machine, ep.profile, schedule, ep.load, noise=plan.noise, supervisor=plan.supervisor,
                              delay_samples=plan.delay_samples)
        k = machine.section_names.index(ep.section)
        fd = math.degrees(run.angles[-1, k] - score.open_loop_run.angles[-1, k])
        out.append(Evaluation(ep, score.open_loop_cost, score.score(run), fd,
                              StopPosition.of(ep, run, score.open_loop_run, k)))
    return out
