"""A schedule between its points: the plan's episodes moved to loads and angles it was not tuned at.

A user's load is never on the grid, nor the boom's angle: a schedule tuned point by point is only as
good as it is between them. Each group of the plan's points that share a table, a lever and a kind
(moving or stop) is taken to every combination of its loads and start angles and the midpoints
between neighbouring ones that is not a tuned point itself, and to ``n_random`` conditions drawn
uniformly over the group's load and angle range; each such episode is the tuned episode nearest to
it (in loads and angles scaled by their ranges) started there with that load
(:func:`episode.with_start`), its cost the plan's. The schedule is scored on them as on its own points
(:func:`offline.evaluate_schedule`: the plan's cost against the open loop, and for a stop where the
boom went), and a condition counts as failing where it is worse than the open loop or its boom does
not stay put.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, replace

import numpy as np

from .episode import Episode, with_start
from .offline import Evaluation, evaluate_schedule
from .plan import TuningPlan


def midpoints(values: list[float]) -> list[float]:
    """The values and the midpoints between neighbours, sorted."""
    v = sorted(set(values))
    return sorted(set(v) | {(a + b) / 2.0 for a, b in zip(v, v[1:])})


def _groups(plan: TuningPlan) -> dict[tuple, list[Episode]]:
    out: dict[tuple, list[Episode]] = {}
    for e in plan.episodes:
        out.setdefault((e.direction, e.current, e.at_rest), []).append(e)
    return out


def _nearest(eps: list[Episode], load: float, angle: float) -> Episode:
    loads = [e.load for e in eps]
    angles = [e.angle_deg for e in eps]
    sl = max(np.ptp(loads), 1.0)
    sa = max(np.ptp(angles), 1.0)
    return min(eps, key=lambda e: ((e.load - load) / sl) ** 2 + ((e.angle_deg - angle) / sa) ** 2)


def _moved(e: Episode, load: float, angle: float, tag: str) -> Episode:
    return replace(e, name=f"{e.direction}_{angle:g}deg_{load:g}kg_{e.current * 100:g}pct_{tag}", load=load,
                   angle_deg=angle, profile=with_start(e.profile, e.section, angle, load))


def between_episodes(plan: TuningPlan, n_random: int = 0, seed: int = 0) -> list[Episode]:
    """The plan's episodes moved between its points, and ``n_random`` drawn within its range per group."""
    rng = np.random.default_rng(seed)
    out = []
    for eps in _groups(plan).values():
        tuned = {(e.load, e.angle_deg) for e in eps}
        loads, angles = [e.load for e in eps], [e.angle_deg for e in eps]
        for load, angle in itertools.product(midpoints(loads), midpoints(angles)):
            if (load, angle) not in tuned:
                out.append(_moved(_nearest(eps, load, angle), load, angle, "between"))
        for _ in range(n_random):
            load = float(rng.uniform(min(loads), max(loads)))
            angle = float(rng.uniform(min(angles), max(angles)))
            out.append(_moved(_nearest(eps, load, angle), round(load, 1), round(angle, 2), "random"))
    return out


@dataclass(frozen=True)
class BetweenCheck:
    evaluations: list[Evaluation]

    def counted(self, ev: Evaluation) -> float:
        """The condition's reduction, none where its boom does not stay put."""
        return 0.0 if ev.position.fails else ev.reduction_pct

    @property
    def worst(self) -> Evaluation | None:
        return min(self.evaluations, key=self.counted, default=None)

    @property
    def failing(self) -> list[Evaluation]:
        """Worse than the open loop, or a stop whose boom does not stay put."""
        return [ev for ev in self.evaluations if ev.cost > ev.open_loop_cost or ev.position.fails]


def check_between(plan: TuningPlan, schedule, n_random: int = 0, seed: int = 0) -> BetweenCheck:
    return BetweenCheck(evaluate_schedule(plan, schedule, between_episodes(plan, n_random, seed)))
