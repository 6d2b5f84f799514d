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
# RUNTIME: live = one process per node (run_scenario); batch = one process, exact sim time (nodes/batch)
RUNTIME ?= live
# FAULTS: a fault file (config/faults/*.yaml, format in src/swarm_main/world/faults.py), empty = none;
# RECOVERY=true: owner liveness releases a lost robot's tasks, default false (thesis)
FAULTS ?=
RECOVERY ?= false
SCENARIO_ARGS = duration:=0 agents:=$(AGENTS) seed:=$(SEED) speed:=$(SPEED) mission:=$(MISSION) time_limit:=$(TIME_LIMIT) \
  $(if $(FAULTS),faults:=$(abspath $(FAULTS))) recovery:=$(RECOVERY)

# The variables above are checked before anything is set up or run (swarm_runtime.launch_args, by
# path: its --make checks need no workspace): a bad one stops make with one line naming it (make's
# $(error), status 2). What needs the workspace (a fault file's entries against the roster) is
# checked by scripts/experiment, after the workspace is sourced, before anything runs.
ifneq ($(filter all run reproduce,$(or $(MAKECMDGOALS),all)),)
VARIABLE_ERROR := $(shell /usr/bin/python3 src/swarm_runtime/launch_args.py --make 'TEST=$(TEST)' 'AGENTS=$(AGENTS)' \
  'SEED=$(SEED)' 'SPEED=$(SPEED)' 'MISSION=$(MISSION)' 'TIME_LIMIT=$(TIME_LIMIT)' 'RUNTIME=$(RUNTIME)' \
  'FAULTS=$(FAULTS)' 'RECOVERY=$(RECOVERY)')
ifneq ($(VARIABLE_ERROR),)
$(error $(VARIABLE_ERROR))
endif
endif

.PHONY: all setup run reproduce sensitivity improved cbba test test-fast lint bench clean view replay faults wire
all: run

setup:
	@bash scripts/setup.sh

## The main job: thesis Test 2 (or TEST=...) until the mission is verified or TIME_LIMIT sim
## seconds pass; the bag, figures and report.md land in $(OUT)/. Status 0 only for MISSION
## VERIFIED, 1 not verified (scripts/experiment --help has the others).
run: setup
	@source build/setup.bash && RUNTIME=$(RUNTIME) scripts/experiment $(TEST) $(OUT) $(SCENARIO_ARGS)

## Tests 1-4 over SEEDS seeds each (default 20) on the batch runtime, JOBS worker processes
## (default: every core), then results/summary.md, summary.json and summary_*.png: medians and
## 95 % bootstrap intervals next to the thesis's numbers, and every claim with a verdict
## (analysis/multiseed.py). Seed N of test T lands in results/T/seeds/seedN/ (bag, metrics.json,
## report.md, figures). LIVE=1: the four tests once each as live ROS runs, as before.
SEEDS ?= 20
JOBS ?= $(shell nproc 2>/dev/null || echo 1)
SENS_SEEDS ?= 5
LIVE ?= 0
BATCH_ARGS = agents:=$(AGENTS) mission:=$(MISSION) time_limit:=$(TIME_LIMIT) duration:=0 jobs:=$(JOBS)
CHECK_COUNTS = for v in 'SEEDS=$(SEEDS)' 'JOBS=$(JOBS)' 'SENS_SEEDS=$(SENS_SEEDS)'; do \
	  [[ "$${v\#*=}" =~ ^[1-9][0-9]*$$ ]] || { echo "$$v: valid: a whole number >= 1" >&2; exit 2; }; done
reproduce: setup
ifeq ($(LIVE),1)
	@source build/setup.bash && for t in test1 test2 test3 test4; do \
	  scripts/experiment $$t results/$$t $(SCENARIO_ARGS) || echo "reproduce: $$t ended with status $$?"; \
	done && rosrun adaptive_autonomy analyse_bag --summary results results/summary.md
	@echo "reproduce: summary at results/summary.md"
else
	@$(CHECK_COUNTS)
	@source build/setup.bash && start=$$(date +%s) && for t in test1 test2 test3 test4; do \
	  rm -rf results/$$t/seeds; \
	  rosrun adaptive_autonomy batch channel:=$$t seeds:=0-$$(($(SEEDS) - 1)) out:=results/$$t/seeds $(BATCH_ARGS) \
	    || echo "reproduce: $$t ended with status $$? (see results/$$t/seeds/seeds.json)"; \
	done && rosrun adaptive_autonomy summarise_seeds results \
	  && echo "reproduce: $(SEEDS) seeds x 4 tests in $$(( $$(date +%s) - start )) s wall; summary at results/summary.md"
endif

## One parameter at a time on Tests 2 and 4 with SENS_SEEDS seeds (default 5) -> results/sensitivity.md.
## Each point is results/sensitivity/<name>=<value>/<test>/seed<N>/; the names are those of
## analysis/multiseed.py SWEEP_DEFAULTS, the parameters the batch runner's set:= overrides.
SWEEP = reward_k=0.6:/*/statemessagemanagement/reward_k=0.6 reward_k=0.9:/*/statemessagemanagement/reward_k=0.9 \
  relay_threshold=1.0:/*/statemessagemanagement/relay_threshold=1.0 relay_threshold=5.0:/*/statemessagemanagement/relay_threshold=5.0 \
  max_queue=5:/globalsync/max_queue=5 max_queue=80:/globalsync/max_queue=80 \
  max_loss=0.2:/globalsync/max_loss=0.2 max_loss=0.8:/globalsync/max_loss=0.8 \
  bid_period=5.0:/biddingstate/bid_period=5.0 bid_period=30.0:/biddingstate/bid_period=30.0 \
  state_rate=0.5:/*/localstatemessage/state_rate=0.5,/*/statemessagemanagement/send_rate=0.5 \
  state_rate=2.0:/*/localstatemessage/state_rate=2.0,/*/statemessagemanagement/send_rate=2.0
sensitivity: setup
	@$(CHECK_COUNTS)
	@source build/setup.bash && set -f && start=$$(date +%s) && rm -rf results/sensitivity && \
	for t in test2 test4; do \
	  rosrun adaptive_autonomy batch channel:=$$t seeds:=0-$$(($(SENS_SEEDS) - 1)) \
	    out:=results/sensitivity/default/$$t $(BATCH_ARGS) || echo "sensitivity: default $$t: status $$?"; \
	  for point in $(SWEEP); do \
	    rosrun adaptive_autonomy batch channel:=$$t seeds:=0-$$(($(SENS_SEEDS) - 1)) set:=$${point#*:} \
	      out:=results/sensitivity/$${point%%:*}/$$t $(BATCH_ARGS) || echo "sensitivity: $${point%%:*} $$t: status $$?"; \
	  done; \
	done && rosrun adaptive_autonomy summarise_seeds --sensitivity results/sensitivity results/sensitivity.md \
	  && echo "sensitivity: $$(( $$(date +%s) - start )) s wall; table at results/sensitivity.md"

## Improved mode: the faithful mode, each option alone and `mode:=improved`, Tests 1-4 (batch, IMPROVED_SEEDS
## seeds each, JOBS workers) -> results/improved/table.md, and into results/summary.md when `make
## reproduce` has run. Long (about an hour of CPU at 20 seeds); not in `make test`.
IMPROVED_SEEDS ?= 0-19
improved: setup
	@source build/setup.bash && SEEDS=$(IMPROVED_SEEDS) OUT=results/improved EXTRA=1 JOBS=$(JOBS) scripts/improved_table
	@if [ -d results/test1/seeds ]; then source build/setup.bash && rosrun adaptive_autonomy summarise_seeds -q results \
	  && echo "improved: table added to results/summary.md"; fi

## CBBA side by side (docs/cbba.md): faithful, improved, cbba and cbba_rounds on Tests 1-4, CBBA_SEEDS seeds
## each -> results/cbba/table.md (the improved-mode table's rows, analysis.improved_table --peer).
CBBA_SEEDS ?= 0-19
cbba: setup
	@source build/setup.bash && SEEDS=$(CBBA_SEEDS) OUT=results/cbba JOBS=$(JOBS) CONFIGS="faithful improved cbba cbba_rounds" \
	  scripts/improved_table && python3 -m analysis.improved_table --peer results/cbba > results/cbba/table.md \
	  && echo "cbba: table at results/cbba/table.md"

## The fault table (owner liveness): Tests 1 and 4, no fault and the four fault files of config/faults/, faithful
## vs RECOVERY, FAULT_SEEDS seeds each (default 20), batch runtime -> results/faults/faults.md.
FAULT_SEEDS ?= 20
faults: setup
	@source build/setup.bash && scripts/faults_table seeds:=0-$$(($(FAULT_SEEDS) - 1)) jobs:=$(JOBS) time_limit:=1500 out:=results/faults

## The wire-format tables: packet sizes of both codecs (also into summary.md), Test 2 ros vs
## compact+auth, rounding, intruder and selfish agents over WIRE_SEEDS seeds (default 10), batch
## runtime, one run at a time -> results/wire/tables.md, packets.json (bags kept: a re-run reuses them).
WIRE_SEEDS ?= 10
wire: setup
	@source build/setup.bash && /usr/bin/python3 bench/bench_wire.py --out results/wire --seeds 0-$$(($(WIRE_SEEDS) - 1))

## Every unit, integration and rostest test; non-zero if any fails. Each tier's time is printed.
test: setup
	@bash scripts/run_tests.sh

## The edit loop: lint and unit tests only (no ROS master), and the node table's generated files.
test-fast: setup
	@bash scripts/run_tests.sh --fast

## RViz on the live view: next to a scenario started with view:=true (export the
## ROS_MASTER_URI that run_scenario prints first); `make replay BAG=run.bag` replays a bag into it.
view: setup
	@source build/setup.bash && roslaunch adaptive_autonomy view.launch
replay: setup
	@[ -n "$(BAG)" ] || { echo "replay: BAG=path/to/run.bag is missing" >&2; exit 2; }
	@source build/setup.bash && roslaunch adaptive_autonomy replay.launch bag:=$(abspath $(BAG))

lint: setup
	catkin_lint -W2 --offline --strict build/.ws/src/adaptive_autonomy

## 10 simulated minutes of 3-AUV Test 2 at speed factors 1, 5 and 10.
bench: setup
	source build/setup.bash && /usr/bin/python3 bench/bench_clock.py

clean:
	rm -rf build
