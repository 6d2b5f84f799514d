# adaptive_autonomy: `make run` (the main job) and `make test` (every test). Both set up what is
# missing first (scripts/setup.sh: Debian packages, then the catkin workspace in build/).
SHELL := /bin/bash
export PATH := /usr/bin:$(PATH)

TEST ?= test2
SEED ?= 0
AGENTS ?= 3
SPEED ?= 5
DURATION ?= 600
OUT ?= results/$(TEST)

.PHONY: all setup run test lint bench clean
all: run

setup:
	@bash scripts/setup.sh

## Run a thesis test scenario and record it to $(OUT)/run.bag.
run: setup
	@mkdir -p $(OUT)
	@rm -f $(OUT)/run.bag $(OUT)/run.bag.active
	source build/setup.bash && rosrun adaptive_autonomy run_scenario agents:=$(AGENTS) channel:=$(TEST) \
	  seed:=$(SEED) speed:=$(SPEED) duration:=$(DURATION) bag:=$(abspath $(OUT))/run.bag
	source build/setup.bash && rosbag info $(OUT)/run.bag

## Every unit, integration and rostest test; non-zero if any fails.
test: setup
	@bash scripts/run_tests.sh

lint: setup
	catkin_lint -W2 --offline --strict build/.ws/src/adaptive_autonomy

bench: setup
	source build/setup.bash && /usr/bin/python3 bench/bench_clock.py

clean:
	rm -rf build
