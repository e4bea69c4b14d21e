"""The in-process backend on the simulated crane: the cost falls from the open loop's."""
from dataclasses import replace

import numpy as np

from hydrodamp_plant.machine import config_dir
from hydrodamp_tuner.offline import tune_plan
from hydrodamp_tuner.plan import load_plan


def test_extremum_seeking_damps_the_raise_from_zero_gains():
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    plan = replace(plan, max_iterations=20, min_iterations=20)
    ep = next(e for e in plan.episodes if e.name == "raise_100_100pct_500kg")
    seen = []
    (r,) = tune_plan(plan, episodes=[ep], progress=lambda *a: seen.append(a))
    assert not r.error
    assert r.history[0].gains[0] > 0.0 or r.history[0].gains[1] > 0.0   # dithered away from zero at once
    assert r.cost < 0.8 * r.open_loop_cost              # tip vibration down by a fifth in 20 episodes
    assert r.gains[0] < 0.0                             # less flow while the raise pressure rises
    assert len(seen) == 21 and seen[-1][1] == 20        # iteration 0 (open loop) and 1..20
    assert np.all([b.lower <= g <= b.upper for it in r.history for g, b in zip(it.gains, plan.gains)])
