# sigma_robot: two commands do all set-up on a fresh Debian 12 machine.
#   make demo   install what is missing, build, HOMER delivers one message in the simulator
#   make demo-mapping  the mapping demo (simulated office tour -> σSLAM map, out/)
#   make test   install what is missing, build, run every gtest, rostest and Python test
#               (-Wall -Wextra, warnings are errors: -DSIGMA_WERROR=ON)
#   make test-fast  the same build, only the gtests and rostests (minutes; no Python evaluations)
#   make build  build only (Release) into .ws/ ; then: source .ws/devel/setup.bash
#   make bench  run the benchmarks (JSON lines into out/bench.jsonl)
SHELL := /bin/bash
ROOT := $(abspath .)
WS := $(ROOT)/.ws
JOBS ?= 2
export PATH := /usr/bin:$(PATH)
export ROS_HOME := $(ROOT)/.ros
export ROS_HOSTNAME := localhost
export ROS_LOG_DIR := $(ROOT)/.ros/log
CMAKE_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
              -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON
# ccache, when a developer has it (CI does not need it): worktrees share compiled objects.
CCACHE := $(shell command -v ccache 2>/dev/null)
ifneq ($(CCACHE),)
CMAKE_ARGS += -DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE) -DCMAKE_C_COMPILER_LAUNCHER=$(CCACHE)
export CCACHE_BASEDIR := $(ROOT)
export CCACHE_NOHASHDIR := 1
endif
CATKIN_MAKE = catkin_make -C $(WS) -j$(JOBS) $(CMAKE_ARGS)

.PHONY: deps venv build test test-fast demo demo-mapping bench clean rviz-shot maps eval-waiter eval-nav eval-messenger eval-messenger-real eval-robustness

deps:
	@bash scripts/install_deps.sh

$(WS)/src/sigma_robot:
	@mkdir -p $(WS)/src
	@ln -sfn $(ROOT) $(WS)/src/sigma_robot

# Developer-tool venv (PyPI): evo for trajectory errors. Debian's numpy/cv2 stay visible.
VENV := $(ROOT)/.venv
venv: $(VENV)/.ok
$(VENV)/.ok:
	@/usr/bin/python3 -m venv --system-site-packages $(VENV)
	@$(VENV)/bin/pip install -q 'numpy<2' 'evo==1.38.1'
	@touch $@

build: deps $(WS)/src/sigma_robot
	@$(CATKIN_MAKE)

# Target-specific: the build these targets depend on gets the flag too (no second build). The
# flag stays in .ws's CMake cache; `make build CMAKE_ARGS+=-DSIGMA_WERROR=OFF` undoes it.
test test-fast: CMAKE_ARGS += -DSIGMA_WERROR=ON
test: build venv
	@bash scripts/run_tests.sh $(WS) "$(CMAKE_ARGS)" $(JOBS)

test-fast: build
	@bash scripts/run_tests.sh $(WS) "$(CMAKE_ARGS)" $(JOBS) -E nosetests

demo: build
	@source $(WS)/devel/setup.bash && bash scripts/demo_messenger.sh

demo-mapping: build venv
	@source $(WS)/devel/setup.bash && bash scripts/demo.sh

bench: build venv
	@source $(WS)/devel/setup.bash && bash bench/run_all.sh

# The shipped sigma-SLAM maps maps/office, maps/reception: a seeded tour of each world recorded by
# sim_record, slam_offline anchored at the known start pose (docs/navigation.md); bags in out/maps.
maps: build
	@source $(WS)/devel/setup.bash && nice -n 10 /usr/bin/python3 -m sigma_robot.make_maps --worlds office,reception --seed 1

# José the waiter over 20 seeded runs in the reception (docs/supervisor.md); not in `make test`.
eval-waiter: build
	@source $(WS)/devel/setup.bash && nice -n 10 /usr/bin/python3 bench/eval_waiter.py --runs 20 --out out/eval_waiter --realtime-factor 2
# Closed-loop navigation on the simulator, localized by sigma-MCL in the shipped maps (issue
# #11's setting; NAV_LOC=ground_truth: the true pose): NAV_GOALS seeded goals per follower
# (POMDP and pure pursuit) + the walker scenario + NAV_DOCKS docking approaches in reception
# -> out/nav_eval.md (docs/navigation.md).
NAV_GOALS ?= 20
NAV_DOCKS ?= 10
NAV_LOC ?= mcl
eval-nav: build
	@source $(WS)/devel/setup.bash && nice -n 10 /usr/bin/python3 -m sigma_robot.nav_eval \
	  --goals $(NAV_GOALS) --walker --corridor --dock $(NAV_DOCKS) --localization $(NAV_LOC) --out out/nav_eval.md

# HOMER the messenger: 20 seeded deliveries per policy on the in-process mock (docs/messenger.md).
eval-messenger: build
	@mkdir -p out && source $(WS)/devel/setup.bash && nice -n 10 /usr/bin/python3 bench/messenger_eval.py \
	  --seeds 20 --table out/messenger_eval.md > out/messenger_eval.jsonl && cat out/messenger_eval.md

# ... and seeded deliveries on the real simulator stack, one at a time (resumable run log).
eval-messenger-real: build
	@source $(WS)/devel/setup.bash && nice -n 10 /usr/bin/python3 bench/messenger_eval_real.py \
	  --seeds 1-20 --policies pomdp,msmdp --table out/messenger_eval_real.md

rviz-shot: build
	@source $(WS)/devel/setup.bash && bash scripts/rviz_screenshot.sh

clean:
	rm -rf $(WS) out

# Random-path robustness (issue #10): 5 seeds x {office, office_sparse}, with and without the
# wheel-odometry bridge -> out/robustness.{jsonl,md} and docs/robustness.md (resumable).
.PHONY: eval-robustness
eval-robustness: build venv
	@source $(WS)/devel/setup.bash && nice -n 10 /usr/bin/python3 bench/eval_robustness.py
