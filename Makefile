# The two commands of the README, and their helpers. Each target does its own set-up.
SHELL := /bin/bash
RUN := scripts/rosenv
PYTEST := .venv/bin/python -m pytest

.PHONY: setup demo sim test bench soak clean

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

bench: setup
	@$(RUN) .venv/bin/python bench/bench.py

soak: setup
	@MCTRL_SOAK=1 $(RUN) $(PYTEST) test/test_faults.py test/test_fuzz.py
	@$(RUN) .venv/bin/python test/fuzz_parser.py --runs 1000000
