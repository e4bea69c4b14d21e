"""ros2_ws builds with colcon from the project's venv, and the built node scripts start and publish."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, spin_until

rclpy = pytest.importorskip("rclpy")
from sensor_msgs.msg import FluidPressure, Joy
from std_msgs.msg import Float64MultiArray


@pytest.fixture(scope="module")
def install(tmp_path_factory):
    if shutil.which("colcon", path=str(Path(sys.executable).parent)) is None:
        pytest.fail("colcon is not installed in the venv (make venv installs colcon-common-extensions)")
    base = tmp_path_factory.mktemp("colcon")
    cmd = [sys.executable, "-m", "colcon", "--log-base", str(base / "log"), "build", "--symlink-install",
           "--build-base", str(base / "build"), "--install-base", str(base / "install")]
    r = subprocess.run(cmd, cwd=REPO / "ros2_ws", capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return base / "install"


def test_every_package_is_built(install):
    for pkg in ("hydrodamp_common", "hydrodamp_bags", "hydrodamp_plant", "hydrodamp_second_plant", "hydrodamp_estimator",
                "hydrodamp_controller", "hydrodamp_tuner", "hydrodamp_can_bridge", "hydrodamp_bringup"):
        assert (install / pkg / "share" / "ament_index" / "resource_index" / "packages" / pkg).exists()
        assert (install / pkg / "share" / pkg / "package.xml").exists()
    for f in ("crane.yaml", "gain_schedule_crane.yaml", "can_mapping_crane.yaml", "crane.dbc"):
        assert (install / "hydrodamp_common" / "share" / "hydrodamp_common" / "config" / f).exists(), f
    for pkg, script in (("hydrodamp_plant", "plant_node"), ("hydrodamp_plant", "operator"),
                        ("hydrodamp_estimator", "estimator_node"), ("hydrodamp_controller", "controller_node"),
                        ("hydrodamp_can_bridge", "can_bridge_node"), ("hydrodamp_bags", "recorder"), ("hydrodamp_bags", "player"),
                        ("hydrodamp_bags", "bag_recover"), ("hydrodamp_bringup", "hydrodamp")):
        assert (install / pkg / "lib" / pkg / script).exists(), script


def test_built_node_scripts_start(install, processes, ros_node):
    def run(script, name, *params, pkg="hydrodamp_plant"):
        args = " ".join(f"-p {p}" for p in params)
        return processes.start(["bash", "-c", f"source {install}/setup.bash && exec "
                                f"{install}/{pkg}/lib/{pkg}/{script} --ros-args {args}"], name)
    got_p, got_j, got_c = [], [], []
    ros_node.create_subscription(FluidPressure, "/hydrodamp/outer_boom/pressure/raise", got_p.append, 10)
    ros_node.create_subscription(Joy, "/hydrodamp/operator/joy", got_j.append, 10)
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", got_c.append, 10)
    plant = run("plant_node", "colcon_plant")
    op = run("operator", "colcon_operator", "profile:=seed_7_3_raise_step")
    ctl = run("controller_node", "colcon_controller", pkg="hydrodamp_controller")
    assert spin_until(ros_node, lambda: got_p and got_j and got_c, 40.0), \
        processes.log(plant) + processes.log(op) + processes.log(ctl)
    assert processes.stop(ctl) == 0
    assert processes.stop(plant) == 0
    processes.stop(op)
