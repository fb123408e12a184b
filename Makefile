# The two commands of the README: `make demo` (the main job) and `make test` (every test).
# Each sets itself up first (scripts/setup.sh: .venv, pinned wheels, mend, colcon build);
# the set-up is skipped within seconds when nothing changed.
SHELL := /bin/bash
ENV := source scripts/env.sh

.PHONY: setup demo test bench clean

setup:
	@scripts/setup.sh

demo: setup
	@$(ENV) && python -m jump_sim_pkg.cli.demo

test: setup
	@$(ENV) && python -m pytest -p no:cacheprovider jump_design_pkg/test jump_sim_pkg/test tests

bench: setup
	@$(ENV) && cd bench && python bench_design_service.py && python bench_design_library.py \
	  && python bench_sim.py && python bench_goals.py && python sim_accuracy.py \
	  && python landing_loads.py

clean:
	rm -rf build install log .venv
