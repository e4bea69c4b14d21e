"""``tuner live --method gp``'s procedure on a machine of another structure than its description:
tune_point_live driven in-process on the second plant (its episodes' noise seeded afresh each time,
as a machine's differ), the controller on the data-sheet description. In twenty episodes from the
machine without control it finds at least half of what a grid over the gains on the plant itself
finds, and confirms it by re-runs before it is written."""
import itertools
from dataclasses import replace

import numpy as np

from conftest import CONFIG
from hydrodamp_common.description import load_machine
from hydrodamp_second_plant.open_centre_boom import loop_plant
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.episode import signals
from hydrodamp_tuner.live import tune_point_live
from hydrodamp_tuner.live_node import LiveSettings
from hydrodamp_tuner.offline import EpisodeScorer, point_schedule
from hydrodamp_tuner.plan import load_plan, select_episodes

POINT = "raise_35_400kg"


class InProcessMachine:
    """What tune_point_live asks of the live node, answered by the second plant in-process."""

    def __init__(self, plan, machine, settings):
        self.plan, self.machine, self.cfg = plan, machine, settings
        self.plant = loop_plant()
        self.gains = np.zeros(len(plan.gains))
        self.episodes = 0
        self.limit, self.peak, self.limit_target, self.tables = None, 1.0, "accelerometer", None

    def set_gains(self, g):
        self.gains = np.asarray(g, float)

    def set_authority(self, a):
        pass

    def wait_ready(self):
        pass

    def run_episode(self, ep):
        self.episodes += 1
        sched = point_schedule(self.plan, self.machine.section_names, ep.section, self.gains, ep.at_rest)
        run = run_closed_loop(self.machine, ep.profile, sched, ep.load, noise=True, seed=1000 + self.episodes,
                              supervisor=self.plan.supervisor, delay_samples=self.plan.delay_samples, plant=self.plant)
        return run.time, signals(run, self.machine.section_names.index(ep.section)), False


def test_twenty_episodes_from_no_control_find_gains_that_damp_the_plant_and_are_confirmed():
    plan = replace(load_plan("tuning_open_centre_boom"), machine=str(CONFIG / "open_centre_boom.yaml"))
    ep = select_episodes(plan, f"^{POINT}$")[0]
    machine = load_machine(CONFIG / "open_centre_boom.yaml")
    node = InProcessMachine(plan, machine, LiveSettings(iterations=15, confirm=2, method="gp"))
    r = tune_point_live(node, ep)
    assert node.episodes == 1 + 15 + 2 * 2
    truth = EpisodeScorer(plan, machine, ep, plant=loop_plant())
    j_written = truth(r.gains) / truth.open_loop_cost
    assert "written" in r.note and "kept" not in r.note, r.note
    # the baseline: the best of a 5 x 5 grid over the plan's bounds, on the plant itself
    j_grid = min(truth(np.array(g)) / truth.open_loop_cost
                 for g in itertools.product(*(np.linspace(b.lower, b.upper, 5) for b in plan.gains)))
    assert j_grid < 0.97                                   # there is something to find (no control costs 1)
    assert 1.0 - j_written >= 0.5 * (1.0 - j_grid), (r.gains, j_written, j_grid, r.note)


def test_start_gains_that_ring_more_than_none_start_the_search_from_zero(tmp_path):
    """The commissioning path's case: the valve-tested first guess (its overlaps the plant's, all
    else 20-50 % off) tuned the stop after lowering empty to P* = +0.03, which on the plant rings
    eight times the open loop; that description, as the prior mean, rings every other gain worse
    still. From those gains with that prior, the search starts from zero gains and writes gains
    that damp the plant below zero gains' cost - never the start's."""
    from hydrodamp_tuner.offline import PointResult
    from hydrodamp_tuner.results import schedule_from_results
    tested = tmp_path / "boom_tested.yaml"
    tested.write_text(f"extends: {CONFIG / 'open_centre_boom_first_guess.yaml'}\nname: boom_tested\n"
                      "sections:\n- name: boom\n  valve:\n    supply_to_workport: {start: 0.3046}\n"
                      "    workport_to_tank: {start: 0.322}\n")
    plan = replace(load_plan("tuning_open_centre_boom"), machine=str(tested))
    ep = select_episodes(plan, "^stop_after_lower_35_0kg$")[0]
    machine = load_machine(tested)
    bad = np.array([0.03, -0.0004])
    sched = schedule_from_results(plan, machine.section_names, machine.name,
                                  [PointResult(ep, ["P", "D"], bad, 0.31, 1.0, 40, False)])
    node = InProcessMachine(plan, machine, LiveSettings(iterations=20, confirm=2, method="gp",
                                                        prior_machine=str(tested)))
    truth = EpisodeScorer(plan, machine, ep, plant=loop_plant())
    j_start = truth(bad) / truth.open_loop_cost
    assert j_start > 3.0                                   # the case: the start rings far more than none
    r = tune_point_live(node, ep, schedule=sched)
    assert node.episodes == 1 + 20 + 2 * 2
    j_written = truth(r.gains) / truth.open_loop_cost
    assert j_written < 0.8, (r.gains, j_written, r.note)
