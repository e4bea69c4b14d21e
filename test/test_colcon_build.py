"""ros2_ws builds with colcon from the project's venv, and the built node scripts start and publish."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, spin_until

rclpy = pytest.importorskip("rclpy")
from sensor_msgs.msg import FluidPressure, Joy  # noqa: E402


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
    for pkg in ("hydrodamp_plant", "hydrodamp_estimator", "hydrodamp_controller", "hydrodamp_tuner",
                "hydrodamp_can_bridge"):
        assert (install / pkg / "share" / "ament_index" / "resource_index" / "packages" / pkg).exists()
        assert (install / pkg / "share" / pkg / "package.xml").exists()
    assert (install / "hydrodamp_plant" / "share" / "hydrodamp_plant" / "config" / "crane.yaml").exists()


def test_built_node_scripts_start(install, processes, ros_node):
    def run(script, name, *params):
        args = " ".join(f"-p {p}" for p in params)
        return processes.start(["bash", "-c", f"source {install}/setup.bash && exec "
                                f"{install}/hydrodamp_plant/lib/hydrodamp_plant/{script} --ros-args {args}"], name)
    got_p, got_j = [], []
    ros_node.create_subscription(FluidPressure, "/hydrodamp/outer_boom/pressure/raise", got_p.append, 10)
    ros_node.create_subscription(Joy, "/hydrodamp/operator/joy", got_j.append, 10)
    plant = run("plant_node", "colcon_plant")
    op = run("operator", "colcon_operator", "profile:=seed_7_3_raise_step")
    assert spin_until(ros_node, lambda: got_p and got_j, 40.0), processes.log(plant) + processes.log(op)
    assert processes.stop(plant) == 0
    processes.stop(op)
