"""The calibration's core without bags or DDS: parameter paths, the sigmas, the written description."""
import math

import numpy as np
import pytest
import yaml

from hydrodamp_common.config_files import config_dir, read_yaml_extends
from hydrodamp_common.errors import CalibrationError, ConfigError
from hydrodamp_tuner import calibration as C


def test_values_are_read_and_set_by_key_path_with_sections_by_name():
    data = read_yaml_extends(config_dir() / "crane.yaml")
    assert C.get_value(data, "sections.outer_boom.valve.spool_frequency_hz") == data["sections"][1]["valve"]["spool_frequency_hz"]
    C.set_value(data, "sections.outer_boom.line_raise.volume_l", 1.25)
    assert data["sections"][1]["line_raise"]["volume_l"] == 1.25
    with pytest.raises(ConfigError, match="no section named 'stick'"):
        C.get_value(data, "sections.stick.valve.spool_frequency_hz")
    with pytest.raises(ConfigError, match="not in the description"):
        C.get_value(data, "fluid.no_such_key")


def test_the_sigma_of_a_linear_fit_is_the_textbook_one_and_an_unseen_parameter_has_none():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 1, 200)
    J = np.column_stack([np.ones_like(t), t])
    f = rng.normal(0.0, 1.0, t.size)
    s2 = f @ f / (t.size - 2)
    expected = np.sqrt(s2 * np.diag(np.linalg.inv(J.T @ J)))
    assert C.parameter_sigmas(J, f) == pytest.approx(expected, rel=1e-9)
    # a column the residuals never change with, and two columns that only act together
    assert math.isinf(C.parameter_sigmas(np.column_stack([J, np.zeros_like(t)]), f)[2])
    twins = C.parameter_sigmas(np.column_stack([J[:, 1], J[:, 1], J[:, 0]]), f)
    assert math.isinf(twins[0]) and math.isinf(twins[1]) and math.isfinite(twins[2])


def test_the_written_description_holds_only_the_identified_machine_parameters():
    params = [C.Parameter("fluid.bulk_modulus_p0_pa"), C.Parameter("sections.boom.valve.spool_frequency_hz"),
              C.Parameter("load.mass_kg", kind="offset", step=50.0, recording="bag_a")]
    names = [p.name for p in params]
    fit = C.Fit(params, np.zeros(3), dict.fromkeys(names, 1.0), {names[0]: 8.0e8, names[1]: 20.0, names[2]: 300.0},
                dict.fromkeys(names, 0.0), {names[0]: True, names[1]: False, names[2]: True}, {}, {}, 10)
    d = yaml.safe_load(C.calibrated_description("excavator.yaml", fit, "# header\n"))
    assert d == {"extends": "excavator.yaml", "fluid": {"bulk_modulus_p0_pa": 8.0e8}}


def test_a_wheel_loader_or_no_recording_is_refused():
    loader = read_yaml_extends(config_dir() / "wheel_loader.yaml")
    with pytest.raises(CalibrationError, match="crane-type"):
        C.default_parameters(loader, [])
    with pytest.raises(CalibrationError, match="no recordings"):
        C.calibrate(read_yaml_extends(config_dir() / "excavator.yaml"), [])
