# The README's commands (demo, test, lint, view and their ROS 2 twins), the CI legs, the
# bench and the soak. Each target does its own set-up.
SHELL := /bin/bash
RUN := bash dev/rosenv
PYTEST := .venv/bin/python -m pytest
# The suite waits on real-time drives more than it computes: two at a time by default.
TEST_JOBS ?= 2

.PHONY: setup lint demo sim view report-figures test test-debian12 test-debian13 test-py38 test-build-tools bench soak clean \
  setup-ros2 demo-ros2 sim-ros2 test-ros2 test-ros2-fresh

setup:
	@bash dev/setup.sh

# ruff and mypy over mctrl_node/, bench/ and test/ (CI's first leg; no ROS needed).
lint:
	@bash dev/lint.sh

demo: setup
	@$(RUN) python3 -m mctrl_node.ros_io.demo

sim: setup
	@$(RUN) python3 -m mctrl_node.ros_io.demo --hold

# The emulated chassis driving in RViz (needs a display): view.launch on a private roscore.
view: setup
	@$(RUN) python3 -m mctrl_node.sim.view

test: setup
	@$(RUN) $(PYTEST) test -n $(TEST_JOBS)

# docs/commissioning.md's report, made from an emulated chassis (about five minutes).
report-figures: setup
	@$(RUN) .venv/bin/python dev/report_figures.py docs/report

# The CI legs: a fresh Debian 13 root, the suite on Noetic's Python 3.8, every build tool
# (and a fresh Debian 12 root, as CI's own machine is, for trying by hand).
test-debian12:
	@bash dev/legs/debian12.sh

test-debian13:
	@bash dev/legs/debian13.sh

test-py38:
	@bash dev/legs/py38.sh

test-build-tools: setup
	@bash dev/legs/build_tools.sh

clean:
	rm -rf build .venv .pytest_cache .hypothesis

bench: setup setup-ros2
	@bash dev/bench_setup.sh
	@$(RUN) .venv/bin/python bench/ros1_bench.py
	@$(RUN2) python3 bench/ros2_bench.py --ros1 bench-results/latest.json

soak: setup setup-ros2
	@MCTRL_SOAK=1 $(RUN) $(PYTEST) test/ros/test_faults.py test/core/test_fuzz.py \
	  test/tools/test_calibrate.py test/ros/test_motion_state.py test/ros/test_stamps.py
	@MCTRL_SOAK=1 $(RUN2) python3 -m pytest test/ros2/test_ros2_stamps.py
	@$(RUN) .venv/bin/python test/core/fuzz_parser.py --runs 1000000

# ROS 2 (Jazzy by default; MCTRL_ROS2_DISTRO=kilted): the wheels' venv, colcon, the node.
RUN2 := bash dev/ros2env

setup-ros2:
	@bash dev/ros2_setup.sh

demo-ros2: setup-ros2
	@$(RUN2) python3 -m mctrl_node.ros2_io.demo

sim-ros2: setup-ros2
	@$(RUN2) python3 -m mctrl_node.ros2_io.demo --hold

test-ros2: setup-ros2
	@$(RUN2) python3 -m pytest test -n $(TEST_JOBS)

# The README's ROS 2 commands in a fresh Debian 12 root, nothing of ROS 1 before them.
test-ros2-fresh:
	@bash dev/legs/ros2_fresh.sh
