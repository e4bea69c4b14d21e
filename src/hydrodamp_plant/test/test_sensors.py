"""sensors.py: what the transducers of seed Table 5 add after the sensing element - offset, white
noise, quantisation and the range limits - checked against each setting on its own."""
import dataclasses

import numpy as np
import pytest

from hydrodamp_common.machine import Accelerometer, PressureSensor, Sensors
from hydrodamp_plant.sensors import SensorModel


def sensors(noise=0.0, offset=0.0, resolution=0.0, lo=0.0, hi=500.0, acc_noise=0.0, acc_res=0.0, acc_range=20.0):
    p = PressureSensor(range_min=lo * 1e5, range_max=hi * 1e5, noise=noise * 1e5, offset=offset * 1e5,
                       resolution=resolution * 1e5, time_constant=0.002)
    a = Accelerometer(name="tip", link="outer_boom", position=[4.3, 0.0], range=acc_range, noise=acc_noise,
                      resolution=acc_res)
    return Sensors(pressure=p, accelerometers=[a])


def test_the_offset_shifts_every_reading():
    m = SensorModel(sensors(offset=2.5))
    assert np.allclose(m.pressure(np.array([100e5, 0.5e5])), [102.5e5, 3.0e5])


def test_the_noise_has_the_configured_standard_deviation_and_no_mean():
    m = SensorModel(sensors(noise=0.3), seed=4)
    r = m.pressure(np.full(20000, 100e5))
    # 20000 samples: the sample std is within 2 % and the mean within 4 standard errors
    assert abs(r.std() / 0.3e5 - 1.0) < 0.02
    assert abs(r.mean() - 100e5) < 4 * 0.3e5 / np.sqrt(20000)


def test_quantisation_rounds_to_the_resolution():
    m = SensorModel(sensors(resolution=0.12))
    r = m.pressure(np.array([100.05e5, 100.07e5, 0.13e5]))
    # 100.05 / 0.12 = 833.75 -> 834 steps; 100.07 -> 833.9 -> 834; 0.13 -> 1 step
    assert np.allclose(r, np.array([834, 834, 1]) * 0.12e5)


def test_a_transducer_saturates_at_its_range_never_beyond():
    m = SensorModel(sensors(noise=5.0, lo=0.0, hi=500.0), seed=1)
    r = m.pressure(np.array([-30e5, 620e5] * 100))
    assert r.min() == 0.0 and r.max() == 500e5


def test_no_noise_when_disabled_but_the_range_still_holds():
    m = SensorModel(sensors(noise=5.0, offset=3.0, resolution=0.5), enabled=False)
    assert np.array_equal(m.pressure(np.array([123.456e5, 600e5])), [123.456e5, 500e5])


def test_accelerometer_noise_quantisation_and_range_act_on_the_two_forces_only():
    m = SensorModel(sensors(acc_noise=0.0, acc_res=0.01, acc_range=20.0))
    acc = np.array([[9.8149, 25.0, 0.37]])
    out = m.acceleration(acc)
    assert out[0, 0] == pytest.approx(9.81)      # quantised to 0.01 m/s^2
    assert out[0, 1] == 20.0                     # clipped at the range
    assert out[0, 2] == 0.37                     # the angular rate passes untouched
    noisy = SensorModel(sensors(acc_noise=0.05), seed=2).acceleration(np.zeros((1, 3)))
    assert noisy[0, 2] == 0.0 and np.any(noisy[0, :2] != 0.0)


def test_reset_repeats_the_noise_sequence():
    m = SensorModel(sensors(noise=0.3), seed=7)
    a = m.pressure(np.full(5, 50e5))
    m.reset()
    assert np.array_equal(m.pressure(np.full(5, 50e5)), a)
    other = SensorModel(dataclasses.replace(sensors(noise=0.3)), seed=8).pressure(np.full(5, 50e5))
    assert not np.array_equal(other, a)
