# hydrodamp: the two set-up commands are `make demo` (main job) and `make test` (tests).
# Both create .venv/ and install the pinned dependencies and the packages on a fresh machine.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PACKAGES := hydrodamp_common hydrodamp_bags hydrodamp_plant hydrodamp_second_plant hydrodamp_estimator hydrodamp_controller hydrodamp_tuner hydrodamp_can_bridge hydrodamp_bringup
STAMP := $(VENV)/.installed

# DDS stays on loopback: this workplace allows no multicast (see README, "Loopback rule").
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export PYTHONDONTWRITEBYTECODE :=

.PHONY: venv test demo bench colcon clean

venv: $(STAMP)

$(STAMP): requirements.txt $(foreach p,$(PACKAGES),src/$(p)/setup.py)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements.txt
	$(PY) -m pip install -q --no-deps $(foreach p,$(PACKAGES),-e src/$(p))
	touch $(STAMP)

# pytest-xdist workers: the real-time tests one after another on one, the CPU-bound ones beside
# them at a low priority (conftest.py); TEST_JOBS=0 runs everything in this process
TEST_JOBS ?= auto

test: $(STAMP)
	$(PY) -m pytest -n $(TEST_JOBS) $(PYTEST_ARGS)

demo: $(STAMP)
	$(PY) -m hydrodamp_bringup.demo --out out/demo --force
	mkdir -p docs/images && cp out/demo/conditions.png docs/images/demo.png

bench: $(STAMP)
	$(PY) bench/report.py

colcon: $(STAMP)
	cd ros2_ws && ../$(PY) -m colcon build --symlink-install

# numba's cache does not follow calls into another module: after editing a compiled function, the
# cached callers in other files keep calling the old code (seen as 'NRT_adapt_ndarray_to_python')
clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log out
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
