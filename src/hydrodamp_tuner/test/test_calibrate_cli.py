"""``hydrodamp calibrate`` end to end on a bag of a machine whose numbers it is not told: the
excavator with a softer oil and 300 kg in the bucket, recorded in-process with sensor noise."""
import subprocess
import sys

import pytest
import yaml

from conftest import CONFIG, REPO
from hydrodamp_bringup.simulated_bag import record
from hydrodamp_common.config_files import read_yaml_extends
from hydrodamp_common.description import load_machine, machine_from_data
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_tuner import calibration as C
from hydrodamp_tuner.robust import load_uncertainty

CALIBRATE = [sys.executable, "-m", "hydrodamp_tuner.calibrate_cli"]
TRUE_BULK = 0.7e9 * 0.8


def true_machine():
    data = read_yaml_extends(CONFIG / "excavator.yaml")
    C.set_value(data, "fluid.bulk_modulus_p0_pa", TRUE_BULK)
    C.set_value(data, "load.mass_kg", 300.0)
    return machine_from_data(data)


@pytest.fixture(scope="module")
def lowering_bag(tmp_path_factory):
    """A full-lever lowering and its stop."""
    bag = tmp_path_factory.mktemp("bags") / "lowering"
    record(true_machine(), load_profiles(CONFIG / "cycles.yaml")["excavator_stop_after_lower"], bag, seed=5)
    return bag


def calibrate(bag, out, *params):
    return subprocess.run(CALIBRATE + [str(bag), "--machine", "excavator", "--out", str(out), "--params", *params,
                                       "--jobs", "2"], capture_output=True, text=True, timeout=600, cwd=REPO)


def test_the_fitted_description_extends_the_original_with_the_fitted_keys(lowering_bag, tmp_path):
    out = tmp_path / "cal"
    r = calibrate(lowering_bag, out, "bulk_modulus", "load.mass")
    assert r.returncode == 0, r.stderr[-2000:]
    assert "simulation" in r.stderr                       # progress shown
    desc = yaml.safe_load((out / "excavator_calibrated.yaml").read_text())
    assert desc["extends"].endswith("config/excavator.yaml") and set(desc) == {"extends", "fluid"}
    assert desc["fluid"] == {"bulk_modulus_p0_pa": pytest.approx(TRUE_BULK, rel=0.03)}
    fitted = load_machine(out / "excavator_calibrated.yaml")   # the written file loads as a description
    assert fitted.fluid.bulk_modulus_p0 == pytest.approx(TRUE_BULK, rel=0.03)
    report = (out / "calibration.md").read_text()
    load_row = next(x for x in report.splitlines() if x.startswith("| load.mass_kg@lowering"))
    assert abs(float(load_row.split("|")[4]) - 300.0) < 15.0, report
    assert float(next(x for x in report.splitlines() if x.startswith("| p_raise")).split("|")[3]) < 1.5
    assert (out / "lowering.png").stat().st_size > 10_000
    # what robust tuning draws from: the identified modulus by its fitted 1-sigma, not its 40 % prior
    unc = load_uncertainty(out / "uncertainty.yaml", read_yaml_extends(out / "excavator_calibrated.yaml"))
    assert set(unc) == {"fluid.bulk_modulus_p0_pa"} and 0.0 < unc["fluid.bulk_modulus_p0_pa"].sigma < C.IDENTIFIABLE_SIGMA


def test_what_a_recording_cannot_show_is_named_and_not_written(tmp_path):
    """The boom held still: the load shows in the statics, the spool's bandwidth nowhere."""
    import numpy as np

    from hydrodamp_common.operator_profile import OperatorProfile
    bag = tmp_path / "at_rest"
    record(true_machine(), OperatorProfile("at_rest", 2.0, {"boom": np.array([[0.0, 0.0]])}, initial_angles={"boom": 0.6}),
           bag, seed=6)
    out = tmp_path / "cal"
    r = calibrate(bag, out, "spool_frequency", "load.mass")
    assert r.returncode == 0, r.stderr[-2000:]
    report = (out / "calibration.md").read_text()
    line = next(x for x in report.splitlines() if "spool_frequency_hz" in x and x.startswith("|"))
    assert "| no:" in line, report
    assert "spool_frequency_hz" in report.split("Not identified")[1]
    desc = yaml.safe_load((out / "excavator_calibrated.yaml").read_text())
    assert set(desc) == {"extends"}                       # nothing of the machine was identified


def test_bad_input_is_refused_with_the_reason(lowering_bag, tmp_path):
    r = subprocess.run(CALIBRATE + [str(tmp_path / "nope"), "--machine", "excavator", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 2 and "no such bag directory" in r.stderr, r.stderr
    r = subprocess.run(CALIBRATE + [str(lowering_bag), "--machine", "crane", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 2 and "/hydrodamp/main_boom/pressure/raise" in r.stderr, r.stderr
    r = subprocess.run(CALIBRATE + [str(lowering_bag), "--machine", "excavator", "--params", "no_such_key",
                                    "--out", str(tmp_path / "o")], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 2 and "--params" in r.stderr and "matches none" in r.stderr, r.stderr
    r = subprocess.run(CALIBRATE + [str(lowering_bag), "--machine", "wheel_loader", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode != 0 and "crane-type" in r.stderr, r.stderr


@pytest.fixture(scope="module")
def raising_bag(tmp_path_factory):
    """Held back from the fit: another motion (a raise and its stop), the same machine and load."""
    bag = tmp_path_factory.mktemp("bags") / "raising"
    record(true_machine(), load_profiles(CONFIG / "cycles.yaml")["excavator_stop_after_raise"], bag, seed=9)
    return bag


def test_a_fit_that_predicts_the_held_out_bag_better_is_written(lowering_bag, raising_bag, tmp_path):
    out = tmp_path / "cal"
    r = subprocess.run(CALIBRATE + [str(lowering_bag), "--machine", "excavator", "--out", str(out), "--params",
                                    "bulk_modulus", "load.mass", "--jobs", "2", "--check", str(raising_bag)],
                       capture_output=True, text=True, timeout=600, cwd=REPO)
    assert r.returncode == 0, r.stderr[-2000:]
    report = (out / "calibration.md").read_text()
    assert "Held-out check on raising" in report and "predicts them better: written" in report, report
    row = next(x for x in report.split("Held-out check")[1].splitlines() if x.startswith("| all"))
    before, after = (float(v) for v in row.split("|")[2:4])
    assert after < 0.8 * before, row                       # the softer oil shows in the raise's stop too
    # the check bag's load, from its statics on the calibrated description: the true 300 kg
    load = float(report.split("Held-out check on raising (")[1].split("/")[1].split("kg")[0])
    assert abs(load - 300.0) < 40.0, report
    assert (out / "excavator_calibrated.yaml").exists() and (out / "raising.png").exists()


def test_a_fit_that_predicts_the_held_out_bag_worse_is_refused(lowering_bag, tmp_path):
    """The check bag is of an oil stiffer than the description's (0.85 against 0.7 GPa) while the
    fit's bag says softer (0.56): the fitted oil predicts its own bag better and the check bag worse
    than the original, and is not written."""
    data = read_yaml_extends(CONFIG / "excavator.yaml")
    C.set_value(data, "fluid.bulk_modulus_p0_pa", 0.85e9)
    C.set_value(data, "load.mass_kg", 300.0)
    stiff = tmp_path / "stiff_raising"
    record(machine_from_data(data), load_profiles(CONFIG / "cycles.yaml")["excavator_stop_after_raise"], stiff, seed=9)
    out = tmp_path / "cal"
    out.mkdir()
    (out / "excavator_calibrated.yaml").write_text("extends: an earlier run's\n")
    r = subprocess.run(CALIBRATE + [str(lowering_bag), "--machine", "excavator", "--out", str(out), "--params",
                                    "bulk_modulus", "--loads-kg", "300", "--jobs", "2", "--force",
                                    "--check", str(stiff), "--check-loads-kg", "300"],
                       capture_output=True, text=True, timeout=600, cwd=REPO)
    assert r.returncode == 3, r.stderr[-2000:]
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("hydrodamp calibrate: refused: the calibrated description does not predict the check bags "
                           "better"), last
    assert "Traceback" not in r.stderr
    report = (out / "calibration.md").read_text()
    assert "NOT written (exit 3)" in report, report
    row = next(x for x in report.splitlines() if x.startswith("| fluid.bulk_modulus_p0_pa"))
    assert abs(float(row.split("|")[4]) - 0.56e9) < 0.02e9, row             # the fit bag's oil, identified
    fit_row = next(x for x in report.splitlines() if x.startswith("| p_raise"))
    assert float(fit_row.split("|")[3]) < float(fit_row.split("|")[2])     # its own bag: better
    assert not (out / "excavator_calibrated.yaml").exists()                # the earlier run's file gone too
    assert (out / "stiff_raising.png").exists()
    # the engineer tunes on the original then: robust tuning draws its modulus from the data sheet's 40 %
    unc = yaml.safe_load((out / "uncertainty.yaml").read_text())
    assert unc["description"] == str((CONFIG / "excavator.yaml").resolve())
    assert unc["parameters"]["fluid.bulk_modulus_p0_pa"] == {"kind": "scale", "sigma": 0.4}


def test_a_check_bag_that_is_a_fit_bag_is_refused(lowering_bag, tmp_path):
    r = subprocess.run(CALIBRATE + [str(lowering_bag), "--machine", "excavator", "--out", str(tmp_path / "o"),
                                    "--check", str(lowering_bag)], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 2 and "--check" in r.stderr and "hold it back" in r.stderr, r.stderr


def test_a_check_bag_whose_known_load_the_statics_do_not_hold_is_refused(lowering_bag, raising_bag, tmp_path):
    """The check bag carries 300 kg; told 100, the calibrated statics need about 300: refused, though
    the softer oil predicts its pressures better."""
    out = tmp_path / "cal"
    r = subprocess.run(CALIBRATE + [str(lowering_bag), "--machine", "excavator", "--out", str(out), "--params",
                                    "bulk_modulus", "--loads-kg", "300", "--jobs", "2",
                                    "--check", str(raising_bag), "--check-loads-kg", "100"],
                       capture_output=True, text=True, timeout=600, cwd=REPO)
    assert r.returncode == 3, r.stderr[-2000:]
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("hydrodamp calibrate: refused: raising: its known load 100 kg holds the boom where"), last
    report = (out / "calibration.md").read_text()
    assert "raising: known load 100 kg; the calibrated description's statics give" in report, report
    assert not (out / "excavator_calibrated.yaml").exists()


def test_a_valve_test_fixes_the_overlaps_it_measured(tmp_path):
    """The overlaps `hydrodamp valve-test` measured are no fitted parameters, and only a description
    that holds them is calibrated with them."""
    from hydrodamp_tuner.calibrate_cli import valve_test_fixed
    data = read_yaml_extends(CONFIG / "excavator.yaml")
    edges = data["sections"][0]["valve"]
    result = {"section": "boom", "thresholds": {
        "raise": {"motion": {"mean": edges["supply_to_workport"]["start"]}},
        "lower": {"motion": {"mean": edges["workport_to_tank"]["start"]}}}}
    vt = tmp_path / "valve_test.yaml"
    vt.write_text(yaml.safe_dump(result))
    fixed = valve_test_fixed(data, vt)
    assert fixed == ["sections.boom.valve.supply_to_workport.start", "sections.boom.valve.workport_to_tank.start"]
    declared = {p.path for p in C.default_parameters(data, [])}
    assert set(fixed) <= declared                     # they would be fitted otherwise
    # a description that does not hold the measured values is refused, before any bag is read
    result["thresholds"]["lower"]["motion"]["mean"] = 0.33
    vt.write_text(yaml.safe_dump(result))
    r = subprocess.run(CALIBRATE + [str(tmp_path / "no_bag"), "--machine", "excavator", "--out", str(tmp_path / "cal"),
                                    "--valve-test", str(vt)], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 2 and "workport_to_tank start 0.33" in r.stderr and "Traceback" not in r.stderr, r.stderr
    # a test that found no onset fixes nothing: said so
    result["thresholds"]["lower"]["motion"]["mean"] = None
    vt.write_text(yaml.safe_dump(result))
    with pytest.raises(Exception, match="found no onset"):
        valve_test_fixed(data, vt)
