# adaptive_autonomy: `make run` (the main job) and `make test` (every test). Both set up what is
# missing first (scripts/setup.sh: Debian packages, then the catkin workspace in build/.ws).
SHELL := /bin/bash
export PATH := /usr/bin:$(PATH)

# Overridable: make run TEST=test4 SEED=3 AGENTS=3 SPEED=5 OUT=results/mine
TEST ?= test2
SEED ?= 0
AGENTS ?= 3
SPEED ?= 5
OUT ?= results/$(TEST)
MISSION ?= $(CURDIR)/config/missions/default.yaml
TIME_LIMIT ?= 3000
SCENARIO_ARGS = duration:=0 agents:=$(AGENTS) seed:=$(SEED) speed:=$(SPEED) mission:=$(MISSION) time_limit:=$(TIME_LIMIT)

.PHONY: all setup run reproduce test lint bench clean
all: run

setup:
	@bash scripts/setup.sh

## The main job: thesis Test 2 (or TEST=...) until the mission is verified or TIME_LIMIT sim
## seconds pass; the bag, figures and report.md land in $(OUT)/.
run: setup
	@bash scripts/experiment $(TEST) $(OUT) $(SCENARIO_ARGS)

## Tests 1-4 the same way, then results/summary.md next to the thesis's numbers.
reproduce: setup
	@for t in test1 test2 test3 test4; do \
	  bash scripts/experiment $$t results/$$t $(SCENARIO_ARGS) || echo "reproduce: $$t ended with status $$?"; \
	done
	@/usr/bin/python3 analysis/analyse_bag --summary results results/summary.md
	@echo "reproduce: summary at results/summary.md"

## Every unit, integration and rostest test; non-zero if any fails.
test: setup
	@bash scripts/run_tests.sh

lint: setup
	catkin_lint -W2 --offline --strict build/.ws/src/adaptive_autonomy

## 10 simulated minutes of 3-AUV Test 2 at speed factors 1, 5 and 10.
bench: setup
	source build/setup.bash && /usr/bin/python3 bench/bench_clock.py

clean:
	rm -rf build
