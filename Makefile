# The two commands of the README, and their helpers. Each target does its own set-up.
SHELL := /bin/bash
RUN := scripts/rosenv
PYTEST := .venv/bin/python -m pytest

.PHONY: setup demo sim test clean

setup:
	@bash scripts/setup.sh

demo: setup
	@$(RUN) python3 -m mctrl_node.ros_demo

sim: setup
	@$(RUN) python3 -m mctrl_node.ros_demo --hold

test: setup
	@$(RUN) $(PYTEST) test

clean:
	rm -rf build .venv .pytest_cache .hypothesis
