"""Robust tuning's parts: the uncertainty file refused where it is wrong, descriptions drawn with the
spread it gives (and only ones the schema accepts), and the cost as the worst of the draws'."""
import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
import yaml

from conftest import CONFIG, REPO
from hydrodamp_common.config_files import read_yaml_extends
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_tuner import calibration as C
from hydrodamp_tuner import robust as R
from hydrodamp_tuner.offline import EpisodeScorer, tune_point
from hydrodamp_tuner.plan import load_plan, select_episodes

BULK = "fluid.bulk_modulus_p0_pa"
START = "sections.boom.valve.supply_to_workport.start"


def write(path, doc):
    path.write_text(yaml.safe_dump(doc))
    return path


def test_a_malformed_uncertainty_file_is_refused_with_its_key(tmp_path):
    data = read_yaml_extends(CONFIG / "excavator.yaml")
    cases = [({"parameters": {BULK: {"kind": "scale", "sigam": 0.1}}}, "sigam: 0.1: unknown key"),
             ({"parameters": {BULK: {"kind": "relative", "sigma": 0.1}}}, "kind"),
             ({"parameters": {BULK: {"kind": "scale", "sigma": -0.1}}}, "non-negative"),
             ({"parameters": {"sections.stick.valve.spool_frequency_hz": {"kind": "scale", "sigma": 0.1}}},
              "no section named 'stick'"),
             ({"parameters": {}}, "must map key paths")]
    for doc, match in cases:
        with pytest.raises(ConfigError, match=match):
            R.load_uncertainty(write(tmp_path / "u.yaml", doc), data)


def test_draws_spread_as_the_sigmas_say_and_each_is_a_description_the_schema_accepts(tmp_path):
    """log(theta / theta_0) of a scale parameter over 40 draws: mean ~0, spread ~sigma (a normal
    clipped at 2 sigma: 0.88 sigma); an offset's likewise in its unit; an overlap drawn past its
    edge's saturation is pulled back into the schema's range."""
    desc = CONFIG / "excavator.yaml"
    base = read_yaml_extends(desc)
    end = C.get_value(base, "sections.boom.valve.supply_to_workport.end")
    sig = {BULK: R.Uncertainty("scale", 0.3), "sensors.pressure.offset_bar": R.Uncertainty("offset", 2.0),
           START: R.Uncertainty("scale", 3.0)}           # an overlap a factor e^3 off: most draws past `end`
    paths = R.draw_descriptions(desc, sig, 40, tmp_path / "draws", seed=1)
    assert len(paths) == 40
    logs, offsets, starts = [], [], []
    for p in paths:
        d = read_yaml_extends(p)
        assert yaml.safe_load(p.read_text())["extends"].endswith("excavator.yaml")
        logs.append(math.log(C.get_value(d, BULK) / C.get_value(base, BULK)))
        offsets.append(C.get_value(d, "sensors.pressure.offset_bar") - C.get_value(base, "sensors.pressure.offset_bar"))
        starts.append(C.get_value(d, START))
        load_machine(p)
    assert abs(np.mean(logs)) < 0.1 and 0.2 < np.std(logs) < 0.32
    assert abs(np.mean(offsets)) < 0.7 and 1.3 < np.std(offsets) < 2.1
    assert max(starts) < end and np.std(np.log(starts)) > 0.3


def test_a_zero_sigma_draws_the_description_itself(tmp_path):
    desc = CONFIG / "excavator.yaml"
    p, = R.draw_descriptions(desc, {BULK: R.Uncertainty("scale", 0.0)}, 1, tmp_path)
    assert C.get_value(read_yaml_extends(p), BULK) == pytest.approx(C.get_value(read_yaml_extends(desc), BULK), rel=1e-6)


class Fixed:
    """A scorer of known J per gains (the robust cost's arithmetic, without episodes)."""

    def __init__(self, j_ol, table):
        self.plan = self.machine = self.episode = self.motion = self.cost = self.open_loop_run = None
        self.k = 0
        self.open_loop_cost, self.zero_cost, self.table = j_ol, j_ol, table

    def __call__(self, g):
        return self.table[tuple(g)]


def test_the_robust_cost_is_the_worst_draws_j_over_its_own_open_loop_on_the_descriptions_scale():
    a = Fixed(2.0, {(1.0,): 1.0, (2.0,): 0.6})          # the description: (2.0,) is better
    b = Fixed(10.0, {(1.0,): 6.0, (2.0,): 9.0})         # a draw on which (2.0,) rings nearly as the open loop
    worst = R.RobustScorer([a, b])
    assert worst([1.0]) == pytest.approx(2.0 * 0.6) and worst([2.0]) == pytest.approx(2.0 * 0.9)
    assert worst.zero_cost == pytest.approx(2.0)
    assert R.RobustScorer([a, b], quantile=0.0)([2.0]) == pytest.approx(0.6)      # the best of them


def test_a_point_tuned_over_identical_draws_is_the_point_tuned_on_the_description(tmp_path):
    """The episodes are deterministic (seeded noise): over the description and a draw equal to it the
    robust cost is the description's own, and the search takes the same path to the same gains."""
    plan = replace(load_plan("tuning_open_centre_boom"), max_iterations=4, min_iterations=4)
    ep = select_episodes(plan, "^stop_after_raise_35_0kg$")[0]
    same, = R.draw_descriptions(CONFIG / "open_centre_boom.yaml", {BULK: R.Uncertainty("scale", 0.0)}, 1, tmp_path)
    alone = tune_point(plan, ep)
    robust = tune_point(replace(plan, variants=(str(same),)), ep)
    assert robust.gains == pytest.approx(alone.gains) and robust.cost == pytest.approx(alone.cost)
    assert "robust over the description and 1 draws" in robust.note


def test_a_stiffer_draw_raises_the_cost_of_the_descriptions_gains():
    """The same gains on the description and on a draw with the oil twice as stiff: the robust cost
    (the worst) is the larger of the two relative costs, so it is at least the description's."""
    plan = load_plan("tuning_open_centre_boom")
    ep = select_episodes(plan, "^stop_after_raise_35_0kg$")[0]
    machine = load_machine(CONFIG / "open_centre_boom.yaml")
    data = read_yaml_extends(CONFIG / "open_centre_boom.yaml")
    C.set_value(data, BULK, 2.0 * C.get_value(data, BULK))
    from hydrodamp_common.description import machine_from_data
    stiff = machine_from_data(data, "stiff")
    scorers = [EpisodeScorer(plan, machine, ep), EpisodeScorer(plan, stiff, ep)]
    g = np.array([-0.05, -0.001])
    rel = [s(g) / s.open_loop_cost for s in scorers]
    assert rel[0] != pytest.approx(rel[1], rel=0.01)          # the draw does change the loop
    assert R.RobustScorer(scorers)(g) == pytest.approx(max(rel) * scorers[0].open_loop_cost)


def test_tuner_offline_with_an_uncertainty_file_draws_the_descriptions_and_says_so(tmp_path):
    unc = write(tmp_path / "uncertainty.yaml", {"description": "open_centre_boom.yaml",
                                                "parameters": {BULK: {"kind": "scale", "sigma": 0.3}}})
    r = subprocess.run([sys.executable, "-m", "hydrodamp_tuner.cli", "offline", "tuning_open_centre_boom",
                        "--points", "^stop_after_raise_35_0kg$", "--max-iterations", "3", "--jobs", "1",
                        "--uncertainty", str(unc), "--draws", "2", "--out", str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=900, cwd=REPO)
    assert r.returncode == 0, r.stderr[-2000:]
    assert sorted(p.name for p in (tmp_path / "out" / "draws").iterdir()) == ["draw_1.yaml", "draw_2.yaml"]
    text = (tmp_path / "out" / "schedule.yaml").read_text()
    assert "# Robust: every point scored over open_centre_boom.yaml and 2 descriptions" in text
    assert "robust over the description and 2 draws" in text
    bad = subprocess.run([sys.executable, "-m", "hydrodamp_tuner.cli", "offline", "tuning_open_centre_boom",
                          "--uncertainty", str(unc), "--draws", "0", "--out", str(tmp_path / "bad")],
                         capture_output=True, text=True, timeout=300, cwd=REPO)
    assert bad.returncode == 2 and "--draws" in bad.stderr and "Traceback" not in bad.stderr
