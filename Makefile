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
# MODE: faithful, improved or an options yaml; VIEW=true: RViz markers (live); LAYOUT: node or agent
# processes (live); CODEC ros/compact, AUTH true/false (empty: config/channel.yaml's); SET: the batch
# runner's set:= overrides (KEY=VALUE,...; RUNTIME=batch only: run_scenario has no set:=)
MODE ?= faithful
VIEW ?= false
LAYOUT ?= node
CODEC ?=
AUTH ?=
SET ?=
# AUV_SPEED: the robots' top speed in m/s (bids follow it); empty = config/simulator.yaml's (0.5)
AUV_SPEED ?=
AUV_ARGS = $(if $(AUV_SPEED),auv_speed:=$(AUV_SPEED))
WIRE_ARGS = $(if $(CODEC),codec:=$(CODEC)) $(if $(AUTH),auth:=$(AUTH)) $(if $(SET),set:=$(SET))
SCENARIO_ARGS = duration:=0 agents:=$(AGENTS) seed:=$(SEED) speed:=$(SPEED) mission:=$(MISSION) time_limit:=$(TIME_LIMIT) \
  $(if $(FAULTS),faults:=$(abspath $(FAULTS))) recovery:=$(RECOVERY) mode:=$(MODE) view:=$(VIEW) layout:=$(LAYOUT) $(WIRE_ARGS) $(AUV_ARGS)

# The variables above are checked before anything is set up or run (swarm_runtime.launch_args, by
# path: its --make checks need no workspace): a bad one stops make with one line naming it (make's
# $(error), status 2). What needs the workspace (a fault file's entries against the roster) is
# checked by scripts/experiment, after the workspace is sourced, before anything runs.
# A variable given on the command line that this Makefile does not use (`make run AGENT=5`) is an
# error too, with a "did you mean" (make's own variables are not flagged).
ifneq ($(filter all run reproduce,$(or $(MAKECMDGOALS),all)),)
CHECK_RUNTIME = $(if $(filter reproduce,$(MAKECMDGOALS)),$(if $(filter 1,$(LIVE)),live,batch),$(RUNTIME))
COMMAND_LINE_VARIABLES := $(foreach v,$(.VARIABLES),$(if $(filter command line,$(origin $(v))),'$(v)=$($(v))'))
VARIABLE_ERROR := $(shell /usr/bin/python3 src/swarm_runtime/launch_args.py --make 'TEST=$(TEST)' 'AGENTS=$(AGENTS)' \
  'SEED=$(SEED)' 'SPEED=$(SPEED)' 'MISSION=$(MISSION)' 'TIME_LIMIT=$(TIME_LIMIT)' 'RUNTIME=$(CHECK_RUNTIME)' \
  'FAULTS=$(FAULTS)' 'RECOVERY=$(RECOVERY)' 'MODE=$(MODE)' 'VIEW=$(VIEW)' 'LAYOUT=$(LAYOUT)' 'CODEC=$(CODEC)' \
  'AUTH=$(AUTH)' 'SET=$(SET)' 'AUV_SPEED=$(AUV_SPEED)' --makefile $(firstword $(MAKEFILE_LIST)) $(COMMAND_LINE_VARIABLES))
ifneq ($(VARIABLE_ERROR),)
$(error $(VARIABLE_ERROR))
endif
endif

.PHONY: all setup run reproduce sensitivity improved cbba field-scale test test-fast lint bench clean view replay faults wire fidelity
all: run

setup:
	@bash scripts/setup.sh

## The main job: thesis Test 2 (or TEST=...) until the mission is verified or TIME_LIMIT sim
## seconds pass; the bag, figures and report.md land in $(OUT)/. Status 0 only for MISSION
## VERIFIED, 1 not verified (scripts/experiment --help has the others).
run: setup
	@source build/setup.bash && RUNTIME=$(RUNTIME) scripts/experiment $(TEST) $(OUT) $(SCENARIO_ARGS)

## Tests 1-4 over SEEDS seeds each (default 20) on the batch runtime (sweep config/sweeps/reproduce.yaml;
## a rerun skips the seeds already done), JOBS worker processes (default: every core), then results/summary.md, summary.json and summary_*.png: medians and
## 95 % bootstrap intervals next to the thesis's numbers, and every claim with a verdict
## (analysis/multiseed.py). Seed N of test T lands in results/T/seeds/seedN/ (metrics.json,
## report.md, run.log; figures for seed 0; SWEEP_OPTS='keep_bags:=true figures:=true' for every
## seed's bag and figures). LIVE=1: the four tests once each as live ROS runs, as before.
SEEDS ?= 20
JOBS ?= $(shell nproc 2>/dev/null || echo 1)
SENS_SEEDS ?= 5
LIVE ?= 0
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
	@source build/setup.bash && start=$$(date +%s) && status=0 && \
	  rosrun adaptive_autonomy sweep config/sweeps/reproduce.yaml out:=results seeds:=0-$$(($(SEEDS) - 1)) $(SWEEP_ARGS) \
	    recovery:=$(RECOVERY) mode:=$(MODE) $(if $(FAULTS),faults:=$(abspath $(FAULTS))) $(WIRE_ARGS) $(AUV_ARGS) || status=$$?; \
	  echo "reproduce: $(SEEDS) seeds x 4 tests in $$(( $$(date +%s) - start )) s wall (sweep status $$status); summary at results/summary.md"
endif

## One parameter at a time on Tests 2 and 4 with SENS_SEEDS seeds (default 5) -> results/sensitivity.md.
## Each point is results/sensitivity/<name>=<value>/<test>/seed<N>/; the points are those of
## config/sweeps/sensitivity.yaml (names as analysis/multiseed.py SWEEP_DEFAULTS), the parameters
## the batch runner's set:= overrides. A rerun skips the seeds already done (SWEEP_OPTS=fresh:=true: all).
# The scenario arguments and JOBS of every sweep target (ENGINE=dask SCHEDULER=tcp://HOST:8786 to
# run on a Dask cluster, docs/many-machines.md).
ENGINE ?= local
SCHEDULER ?=
SWEEP_OPTS ?=
SWEEP_ENGINE = jobs:=$(JOBS) engine:=$(ENGINE) $(if $(SCHEDULER),scheduler:=$(SCHEDULER)) $(SWEEP_OPTS)
SWEEP_ARGS = agents:=$(AGENTS) mission:=$(MISSION) time_limit:=$(TIME_LIMIT) $(SWEEP_ENGINE)
sensitivity: setup
	@$(CHECK_COUNTS)
	@source build/setup.bash && start=$$(date +%s) && \
	rosrun adaptive_autonomy sweep config/sweeps/sensitivity.yaml out:=results/sensitivity \
	  seeds:=0-$$(($(SENS_SEEDS) - 1)) $(SWEEP_ARGS) || echo "sensitivity: sweep status $$?"; \
	echo "sensitivity: $$(( $$(date +%s) - start )) s wall; table at results/sensitivity.md"

## Improved mode: the faithful mode, each option alone and `mode:=improved`, Tests 1-4 (sweep
## config/sweeps/improved.yaml, IMPROVED_SEEDS seeds each, JOBS workers) -> results/improved/table.md, and into results/summary.md when `make
## reproduce` has run. Long (about an hour of CPU at 20 seeds); not in `make test`.
IMPROVED_SEEDS ?= 0-19
improved: setup
	@source build/setup.bash && rosrun adaptive_autonomy sweep config/sweeps/improved.yaml out:=results/improved \
	  seeds:=$(IMPROVED_SEEDS) $(SWEEP_ENGINE) \
	  || echo "improved: sweep status $$?"; cat results/improved/table.md
	@if [ -d results/test1/seeds ]; then source build/setup.bash && rosrun adaptive_autonomy summarise_seeds -q results \
	  && echo "improved: table added to results/summary.md"; fi

## Queue disciplines: Tests 1-4 under drop_newest (default), drop_oldest, unbounded (max_queue 0)
## and per_topic (sweep config/sweeps/fidelity.yaml), FIDELITY_SEEDS seeds each (default 0-19), JOBS
## workers, nice 10 -> results/fidelity/<discipline>/summary.md (every claim's verdict) and
## results/fidelity/table.md. A rerun skips the seeds already done. Long (about 4 x make reproduce).
FIDELITY_SEEDS ?= 0-19
fidelity: setup
	@source build/setup.bash && nice -n 10 rosrun adaptive_autonomy sweep config/sweeps/fidelity.yaml out:=results/fidelity \
	  seeds:=$(FIDELITY_SEEDS) $(SWEEP_ENGINE) || echo "fidelity: sweep status $$?"; cat results/fidelity/table.md

## CBBA side by side (docs/cbba.md): faithful, improved, cbba and cbba_rounds on Tests 1-4, CBBA_SEEDS seeds
## each (config/sweeps/cbba.yaml) -> results/cbba/table.md (the improved-mode table's rows, analysis.improved_table --peer).
CBBA_SEEDS ?= 0-19
cbba: setup
	@source build/setup.bash && rosrun adaptive_autonomy sweep config/sweeps/cbba.yaml out:=results/cbba \
	  seeds:=$(CBBA_SEEDS) $(SWEEP_ENGINE) || echo "cbba: sweep status $$?"; \
	  /usr/bin/python3 -m analysis.improved_table --peer results/cbba > results/cbba/table.md \
	  && echo "cbba: table at results/cbba/table.md"

## Field scale (docs/field-scale.md): the default mission x1/x10/x50 at 0.5 and 1.5 m/s on Test 2's and the
## modem channel, faithful, improved and improved + field timing, and the 1 km survey, FIELD_SEEDS seeds
## each (config/sweeps/field_scale.yaml; long: hours of sim time per seed at x50; a rerun skips the seeds
## done; FIELD_POINTS=a,b runs some points) -> results/field_scale/table.md and table.png.
FIELD_SEEDS ?= 0-4
FIELD_POINTS ?=
field-scale: setup
	@source build/setup.bash && nice -n 10 rosrun adaptive_autonomy sweep config/sweeps/field_scale.yaml out:=results/field_scale \
	  seeds:=$(FIELD_SEEDS) $(if $(FIELD_POINTS),points:=$(FIELD_POINTS)) $(SWEEP_ENGINE) || echo "field-scale: sweep status $$?"; \
	  cat results/field_scale/table.md

## The fault table (owner liveness): Tests 1 and 4, no fault and the four fault files of config/faults/, faithful
## vs RECOVERY, FAULT_SEEDS seeds each (default 20), sweep config/sweeps/faults.yaml -> results/faults/faults.md.
FAULT_SEEDS ?= 20
faults: setup
	@source build/setup.bash && rosrun adaptive_autonomy sweep config/sweeps/faults.yaml out:=results/faults \
	  seeds:=0-$$(($(FAULT_SEEDS) - 1)) $(SWEEP_ENGINE) \
	  || echo "faults: sweep status $$?"; cat results/faults/faults.md

## The wire-format tables: packet sizes of both codecs (also into summary.md), Test 2 ros vs
## compact+auth, rounding, intruder and selfish agents (sweep config/sweeps/wire.yaml, seeds 0-9;
## WIRE_SEEDS=N runs seeds 0..N-1 of every point, JOBS workers) -> results/wire/tables.md and
## packets.json (bags kept: the tables read them; a rerun skips the seeds done).
WIRE_SEEDS ?=
wire: setup
	@source build/setup.bash && rosrun adaptive_autonomy sweep config/sweeps/wire.yaml out:=results/wire \
	  $(if $(WIRE_SEEDS),seeds:=0-$$(($(WIRE_SEEDS) - 1))) $(SWEEP_ENGINE) \
	  || echo "wire: sweep status $$?"; cat results/wire/tables.md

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
