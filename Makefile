# person_follower: one-command set-up, tests, demo and benchmarks.
# Every rule runs Debian's /usr/bin/python3 (the one with ROS), whatever PATH holds.
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
PY := /usr/bin/python3
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
# The catkin workspace lives NEXT TO the clone (<clone>.ws), not inside it: rosrun searches the
# whole package directory (find -L), and a workspace inside it would show rosrun its devel
# relays, build copies and sources a second time (an interactive menu instead of the node).
# .ws/devel/setup.bash in the clone is a small file that sources the real one.
WS ?= $(CURDIR).ws
SHIM := $(CURDIR)/.ws
ROS_ENV := source $(WS)/devel/setup.bash

# Debian bookworm packages: ROS Noetic as Debian ships it, and the libraries.
APT_PACKAGES := \
  ros-core-dev librostest-dev catkin python3-catkin-pkg \
  python3-rospy python3-rostest python3-roslaunch python3-rosunit python3-rostopic \
  python3-rosnode python3-rosbag python3-rosservice python3-rosgraph-msgs \
  python3-tf2-ros python3-tf2-geometry-msgs libtf2-ros-dev python3-tf2-msgs \
  ros-message-generation ros-message-runtime python3-genpy \
  ros-std-msgs python3-std-msgs ros-geometry-msgs python3-geometry-msgs \
  ros-sensor-msgs python3-sensor-msgs ros-nav-msgs python3-nav-msgs \
  ros-visualization-msgs python3-visualization-msgs \
  python3-actionlib python3-actionlib-msgs ros-actionlib-msgs \
  ros-move-base-msgs python3-move-base-msgs python3-cv-bridge \
  python3-opencv opencv-doc python3-numpy python3-scipy python3-sklearn \
  python3-skimage python3-pcl python3-yaml python3-matplotlib python3-pytest python3-pytest-xdist \
  libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libactionlib-msgs-dev \
  libsensor-msgs-dev libvisualization-msgs-dev libmove-base-msgs-dev \
  python3-pip rosbash rviz xvfb xauth imagemagick flake8 python3-std-srvs \
  ros-robot-state-publisher python3-dynamic-reconfigure libdynamic-reconfigure-config-init-mutex-dev \
  topic-tools libtopic-tools-dev \
  python3-diagnostic-updater python3-diagnostic-msgs libdiagnostic-aggregator-tools libdiagnostic-aggregator-dev \
  rosdiagnostic python3-dateutil python3-topic-tools

.PHONY: rostest-repeat setup apt ws test unit rostest lint bench clean map help

# Each area adds its own rules in mk/<area>.mk: SETUP_TARGETS (run by make setup
# after the workspace is built) and BENCH_TARGETS (run by make bench).
SETUP_TARGETS :=
BENCH_TARGETS :=
include $(sort $(wildcard mk/*.mk))

help:
	@echo "make setup   install Debian packages and build the catkin workspace ($(WS): person_follower and follower_nav, sourced by .ws/devel/setup.bash)"
	@echo "make test    setup, then pytest units and rostests; ends with 'N passed, N failed'"
	@echo "make lint    flake8 on the Python sources"
	@echo "make map     regenerate maps/*.pgm from tools/generate_lab_map.py"

setup: apt ws
	@$(foreach t,$(SETUP_TARGETS),$(MAKE) --no-print-directory $(t) &&) true

# Idempotent: apt is only asked when a package is missing.
apt:
	@missing=$$(dpkg-query -W -f='$${Package} $${Status}\n' $(APT_PACKAGES) 2>/dev/null \
	    | awk '$$NF=="installed"{print $$1}' | sort | comm -13 - <(tr ' ' '\n' <<<"$(APT_PACKAGES)" | grep . | sort)); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  $(SUDO) apt-get update && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends $(APT_PACKAGES); \
	else echo "apt: all $(words $(APT_PACKAGES)) packages present"; fi

# Two catkin packages: person_follower (the clone) and follower_nav (src/follower_nav, which catkin
# and rospack would not find nested inside another package: it gets its own link in $(WS)/src).
# A workspace of the old layout (catkin_make's own files in .ws/ inside the clone) is removed
# first; CATKIN_IGNORE keeps catkin and rospack out of $(WS) when the clone itself sits in
# another workspace's src/ (the workspace's own src/ is still crawled).
ws:
	@case "$$(realpath -m $(WS))/" in "$$(realpath $(CURDIR))/"*) \
	  echo "WS=$(WS) is inside the package: rosrun would find every node several times"; exit 2;; esac
	@if [ -e $(SHIM)/.catkin_workspace ]; then echo "removing the old in-package workspace $(SHIM)"; rm -rf $(SHIM); fi
	@mkdir -p $(WS)/src && touch $(WS)/CATKIN_IGNORE
	@ln -sfn $(CURDIR) $(WS)/src/person_follower
	@ln -sfn $(CURDIR)/src/follower_nav $(WS)/src/follower_nav
	@cd $(WS) && catkin_make -DPYTHON_EXECUTABLE=$(PY) -DCATKIN_ENABLE_TESTING=ON \
	    -DCMAKE_BUILD_TYPE=Release > $(WS)/build.log 2>&1 \
	  || { tail -40 $(WS)/build.log; echo "catkin_make failed: see $(WS)/build.log"; exit 1; }
	@# A devel relay whose node moved (to follower_nav) or went is removed: rosrun would run it and fail.
	@for relay in $(WS)/devel/lib/*/*; do \
	  target=$$(sed -n "s/^python_script = '\(.*\)'$$/\1/p" "$$relay" 2>/dev/null | head -1); \
	  if [ -n "$$target" ] && [ ! -e "$$target" ]; then echo "removing stale relay $$relay"; rm -f "$$relay"; fi; \
	done
	@mkdir -p $(SHIM)/devel
	@for f in setup.bash setup.sh setup.zsh; do \
	  printf '# Written by make setup: this clone'"'"'s catkin workspace is %s (see the Makefile).\n. "%s/devel/%s" "$$@"\n' \
	    "$(WS)" "$(WS)" "$$f" > $(SHIM)/devel/$$f; done
	@printf '#!/bin/sh\n# Written by make setup (roslaunch machine env-loader): runs a command in %s.\nexec "%s/devel/env.sh" "$$@"\n' \
	    "$(WS)" "$(WS)" > $(SHIM)/devel/env.sh && chmod 755 $(SHIM)/devel/env.sh
	@echo "workspace ready in $(WS): source .ws/devel/setup.bash"

test: setup
	@$(ROS_ENV) && $(PY) tools/run_tests.py

unit: setup
	@$(ROS_ENV) && $(PY) tools/run_tests.py --units-only

rostest: setup
	@$(ROS_ENV) && $(PY) tools/run_tests.py --rostests-only

# make rostest-repeat [TIMES=5] [BUSY=2] [TESTS="test/ros/a.test ..."]: each rostest TIMES times in a
# row beside BUSY processes spinning on the CPU; results/tests/repeat/repeat.json (passes, streaks,
# failures with their logs). Exit 0 only if every run passed. Not part of make test (long).
TIMES ?= 5
BUSY ?= 2
TESTS ?=
rostest-repeat: setup
	@$(ROS_ENV) && $(PY) tools/repeat_rostests.py --times $(TIMES) --busy $(BUSY) $(TESTS)

# Benchmarks report figures as JSON under results/bench/ (tests assert behaviour, not speed).
bench: setup
	@mkdir -p results/bench
	@$(foreach t,$(BENCH_TARGETS),$(MAKE) --no-print-directory $(t) &&) true
	@ls -1 results/bench/*.json

lint:
	flake8 src test tools bench $(wildcard nodes/*) $(wildcard src/follower_nav/nodes/*)

map:
	$(PY) tools/generate_lab_map.py --out maps

clean:
	rm -rf $(WS) $(SHIM) results
