"""The excavator's stop through the whole suite in lockstep: plant, estimator, controller, recorder and
operator as separate processes, the same episode open loop and damped with the shipped schedule,
scored from the bags: the damped stop rings less, and the boom ends where the open loop's does."""
import pytest

from hydrodamp_bringup.demo import CONDITIONS, condition_figures, episode_specs, run_episode
from hydrodamp_common.config_files import config_dir
from hydrodamp_common.operator_profile import load_profiles

pytest.importorskip("rclpy")


def test_the_damped_stop_rings_less_than_the_open_loop(tmp_path):
    c = next(c for c in CONDITIONS if c.name == "excavator_stop_after_lower")
    prof = load_profiles(config_dir() / "cycles.yaml")[c.profile]
    fig = {}
    for mode in ("open_loop", "damping"):
        bag = tmp_path / mode
        log = tmp_path / f"{mode}.log"
        with log.open("w") as out:
            rc = run_episode(episode_specs(c, mode, bag, [45.0], prof.load, lockstep=True), 4 * prof.duration + 90, out)
        assert rc == 0, log.read_text()[-3000:]
        fig[mode] = condition_figures(c, bag)
    ol, dm = fig["open_loop"], fig["damping"]
    # in-process the shipped schedule takes 60-85 % off this stop (bench/stop_damping.py); through
    # the graph in lockstep the same controller runs every sample: at least half must remain off
    assert dm["accel_vibration_m_s"] < 0.5 * ol["accel_vibration_m_s"], fig
    assert abs(dm["final_deg"] - ol["final_deg"]) < 0.3, fig
