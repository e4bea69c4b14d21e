"""H9's tip-accelerometer estimate (block 4, 6.4.4; 7.5.3) against the simulator's true reading.

On a boom without counterbalance valves (the excavator) the workport sensors see the chambers, and
the estimate follows the true across-boom reading through a raise and the ringing stop after it; on
the crane the counterbalance valves hide the chambers after each stop (see estimator_accuracy), so
over the seed's 7.1 cycle it follows less well. Band 0.5-20 Hz, the acceleration's vibration part."""
import math

import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import OperatorProfile, load_profiles
from hydrodamp_estimator.h9 import H9Estimator
from hydrodamp_plant.simulator import Simulator

DT = 0.002


def estimate_and_truth(machine_name: str, profile: OperatorProfile, load: float):
    m = load_machine(config_dir() / f"{machine_name}.yaml").with_load(load)
    sim = Simulator(m, initial_angles=profile.initial_angles or None)
    h9 = H9Estimator(m, DT, initial_angles=profile.initial_angles or None)
    true, est = [], []
    for k in range(int(profile.duration / DT)):
        c = profile.command(k * DT, m.section_names)
        sim.step(c, DT)
        rd = sim.read_sensors()
        true.append(sim.truth().accelerometers[0, 1])
        est.append(h9.step(rd.p_wr, rd.p_wl, c).accelerometers[0, 1])
    sos = butter(2, [0.5, 20.0], "bandpass", fs=1 / DT, output="sos")
    t = np.arange(len(true)) * DT
    keep = t > 0.5                      # the filters' start
    return sosfiltfilt(sos, np.array(true))[keep], sosfiltfilt(sos, np.array(est))[keep]


@pytest.mark.parametrize("machine, profile, load, min_corr", [
    # a raise and the ringing stop: measured r = 0.63, rms ratio 0.91 (workport sensors on the chambers)
    ("excavator", OperatorProfile("stop", 5.0, {"boom": np.array([[0, 0], [0.5, 1.0], [1.5, 0.0]])}, 250.0,
                                  {"boom": math.radians(30)}), 250.0, 0.5),
    # the seed's 7.1 cycle: measured r = 0.43, rms ratio 0.72 (counterbalance valves after the stops)
    ("crane", load_profiles(config_dir() / "cycles.yaml")["seed_7_1"], 0.0, 0.3),
])
def test_the_estimated_tip_acceleration_follows_the_true_one(machine, profile, load, min_corr):
    true, est = estimate_and_truth(machine, profile, load)
    r = np.corrcoef(true, est)[0, 1]
    assert r > min_corr
    # the estimate's vibration has the truth's size (not a damped or amplified copy): within 0.5-1.5
    assert 0.5 < np.std(est) / np.std(true) < 1.5
