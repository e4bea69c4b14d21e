"""A fleet on a Dask cluster (distributed's LocalCluster on loopback): tuning two descriptions' points
through ``tuner fleet --scheduler``, and the calibration's simulations through the cluster's executor."""
import math

import numpy as np
import pytest
import yaml

from conftest import CONFIG

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def cluster():
    # loopback only, no dashboard (it would listen on every interface)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as c:
        yield c


def test_a_fleet_is_tuned_on_the_cluster(cluster, tmp_path):
    from hydrodamp_controller.gain_schedule import load_schedule
    from hydrodamp_tuner.cli import main
    stiff = tmp_path / "excavator_stiff_hoses.yaml"
    stiff.write_text(f"extends: {CONFIG / 'excavator.yaml'}\nfluid: {{bulk_modulus_p0_pa: 1.2e+9}}\n")
    out = tmp_path / "fleet"
    rc = main(["fleet", "tuning_excavator", "--machines", "excavator", str(stiff), "--out", str(out),
               "--scheduler", cluster.scheduler_address, "--points", "^stop_after_lower_45_500kg$",
               "--max-iterations", "6"])
    assert rc == 0
    recs = {}
    for name in ("excavator", "excavator_stiff_hoses"):
        sched = load_schedule(out / name / "schedule.yaml", ["boom"], allow_flagged=True)
        (rec,) = [p for p in sched.tuning["points"] if p["tuned"]]       # the others: not in --points
        assert rec["episode"] == "stop_after_lower_45_500kg" and rec["iterations"] == 6
        recs[name] = rec
    # each point ran on its own machine: the two plants answer the same dither differently
    assert recs["excavator"]["gains"] != recs["excavator_stiff_hoses"]["gains"]
    table = (out / "fleet.md").read_text()
    assert "| excavator | 1 |" in table and "| excavator_stiff_hoses | 1 |" in table


def test_the_calibration_runs_its_simulations_on_the_cluster(cluster, tmp_path):
    from hydrodamp_bringup.simulated_bag import record
    from hydrodamp_common.config_files import read_yaml_extends
    from hydrodamp_common.description import load_machine, machine_from_data
    from hydrodamp_common.operator_profile import load_profiles
    from hydrodamp_tuner import calibration as C
    from hydrodamp_tuner.calibrate_cli import read_recording
    data = read_yaml_extends(CONFIG / "excavator.yaml")
    true = yaml.safe_load(yaml.safe_dump(data))
    C.set_value(true, "load.mass_kg", 300.0)
    prof = load_profiles(CONFIG / "cycles.yaml")["excavator_stop_after_lower"]
    record(machine_from_data(true), prof, tmp_path / "bag", seed=3)
    rec = read_recording(tmp_path / "bag", load_machine(CONFIG / "excavator.yaml"))
    params = [p for p in C.default_parameters(data, [rec]) if p.path == "load.mass_kg"]
    with distributed.Client(cluster.scheduler_address) as client:
        fit = C.calibrate(data, [rec], params, client.get_executor(), max_nfev=25)
    (name,) = fit.values
    assert fit.values[name] == pytest.approx(300.0, abs=15.0) and fit.identifiable[name]
    assert fit.residual_after["p_raise"] < 0.2 * fit.residual_before["p_raise"]
    assert math.isfinite(fit.sigma[name]) and np.all(np.isfinite(fit.x))
