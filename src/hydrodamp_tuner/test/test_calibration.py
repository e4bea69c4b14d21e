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


def ar1(rng, phi: float, m: int) -> np.ndarray:
    """An AR(1) series of unit variance: e_k = phi e_k-1 + sqrt(1 - phi^2) w_k."""
    w = rng.normal(0.0, math.sqrt(1.0 - phi * phi), m)
    e = np.empty(m)
    e[0] = rng.normal()
    for k in range(1, m):
        e[k] = phi * e[k - 1] + w[k]
    return e


def test_the_autocorrelation_time_of_white_and_of_ar1_residuals():
    rng = np.random.default_rng(3)
    assert C.autocorrelation_time(rng.normal(size=20000)) == pytest.approx(1.0, abs=0.1)
    # AR(1): tau = (1 + phi) / (1 - phi) = 19 for phi = 0.9
    assert C.autocorrelation_time(ar1(rng, 0.9, 40000)) == pytest.approx(19.0, rel=0.15)
    # the error model over two series: the one with most of the squared residual sets tau
    r = np.concatenate([3.0 * ar1(rng, 0.9, 20000), rng.normal(size=20000)])
    s, tau = C.error_model(r, np.repeat([0, 1], 20000))
    assert s == pytest.approx(math.sqrt(5.0), rel=0.05) and tau == pytest.approx(0.9 * 19 + 0.1, rel=0.2)


def test_the_block_bootstrap_sees_what_correlated_residuals_hide_from_the_jacobian():
    """The mean of a strongly correlated series (phi = 0.99, tau 199): its real spread over
    realisations is sqrt(tau) times what white residuals would give; the Jacobian's sigma shows the
    white one, the bootstrap over blocks the real one (within its own sampling spread)."""
    rng = np.random.default_rng(5)
    m, phi = 20000, 0.99
    J = np.ones((m, 1))
    blocks = np.arange(m) // 500                       # 40 blocks, each a few tau long
    none = np.zeros((0, 1))
    means, boots, jacs = [], [], []
    for _ in range(40):
        e = ar1(rng, phi, m)
        f = e - e.mean()                               # the residual at the fitted mean
        means.append(e.mean())
        boots.append(C.bootstrap_sigmas(J, f, blocks, none, np.zeros(0), draws=200)[0])
        jacs.append(C.parameter_sigmas(J, f)[0])
    real = np.std(means)
    assert real == pytest.approx(math.sqrt((1 + phi) / (1 - phi) / m), rel=0.35)
    assert np.mean(jacs) < 0.15 * real
    assert 0.6 * real < np.mean(boots) < 1.4 * real


def test_a_prior_bounds_the_bootstrap_spread_of_what_the_data_cannot_see():
    """Two parameters, one seen by every row, one by no row: the second keeps its prior's spread
    (no infinite sigma: the prior is information), the first the data's."""
    rng = np.random.default_rng(7)
    m = 4000
    J = np.column_stack([np.ones(m), np.zeros(m)])
    f = rng.normal(size=m)
    prior = np.diag([0.0, 1.0 / 0.3])[1:]              # a prior on the second only, 1-sigma 0.3
    s = C.bootstrap_sigmas(J, f, np.arange(m) // 100, prior, np.zeros(1), draws=300)
    assert s[0] == pytest.approx(1.0 / math.sqrt(m), rel=0.3)
    assert s[1] == pytest.approx(0.0, abs=1e-12)       # no data moves it: it stays where the prior holds it
    post = C.parameter_sigmas(np.vstack([J, prior]), np.zeros(m + 1), s2=1.0)
    assert post[1] == pytest.approx(0.3, rel=1e-9) and post[0] == pytest.approx(1.0 / math.sqrt(m), rel=1e-9)
