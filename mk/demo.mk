# make demo [SCENARIO=name-or-path.yaml] [STRATEGY=paper] [MODEL=lr] [DETECTOR=ssd] [SPEED=1.0] [LOCALIZER=false]
#           [ODOM_NOISE=0.0]  (LOCALIZER=true ODOM_NOISE=0.05: as on a robot, particle filter and noisy odometry)
# Runs one scenario headless through the whole ROS stack on the simulator and writes
# results/demo/{metrics.json, report.md, trajectory.png}; exit status 0 only on success.
SCENARIO ?= paper_two_corners
STRATEGY ?= paper
MODEL ?= lr
demo: DETECTOR ?= ssd
SPEED ?= 1.0
LOCALIZER ?= false
ODOM_NOISE ?= 0.0
DEMO_PORT ?= 11377
SCENARIO_FILE = $(if $(wildcard $(SCENARIO)),$(abspath $(SCENARIO)),$(CURDIR)/scenarios/$(SCENARIO:.yaml=).yaml)

.PHONY: demo
demo: setup
	@test -f "$(SCENARIO_FILE)" || { echo "no scenario $(SCENARIO) ($(SCENARIO_FILE))"; exit 2; }
	@mkdir -p results/demo && rm -f results/demo/metrics.json results/demo/run.bag
	@$(ROS_ENV) && eval "$$($(PY) tools/scenario_launch_args.py $(SCENARIO_FILE))" && \
	  ROS_MASTER_URI=http://localhost:$(DEMO_PORT) roslaunch -p $(DEMO_PORT) person_follower demo.launch \
	    scenario:=$(SCENARIO_FILE) map:=$$MAP start_x:=$$START_X start_y:=$$START_Y start_yaw:=$$START_YAW \
	    strategy:=$(STRATEGY) model:=$(MODEL) detector:=$(DETECTOR) speed:=$(SPEED) localizer:=$(LOCALIZER) odom_noise:=$(ODOM_NOISE) \
	    output_dir:=$(CURDIR)/results/demo 2>&1 | grep --line-buffered -vE '^\s*$$|logging to|Checking log|roslaunch server|ros_comm version|^\s*\*|^SUMMARY|^=+$$|PARAMETERS|NODES|^\s+/|auto-starting|process\[|setting /run_id|started core|shutting down|done$$' ; true
	@$(PY) -c "import json,sys; m=json.load(open('results/demo/metrics.json')); \
	  print('success' if m['success'] else 'FAILED', '- report: results/demo/report.md'); sys.exit(0 if m['success'] else 1)"

# make demo-repeat RUNS=10 [any make demo variable, e.g. LOCALIZER=true ODOM_NOISE=0.05]
# Runs make demo RUNS times; results/demo/repeat/{run_NN/, repeat.json} (successes with
# their interval, tracking rates, tf extrapolation warnings). Exit 0 only if every run succeeded.
RUNS ?= 10
.PHONY: demo-repeat
demo-repeat: setup
	@$(PY) tools/repeat_demo.py --runs $(RUNS) --out results/demo/repeat -- \
	  SCENARIO=$(SCENARIO) STRATEGY=$(STRATEGY) MODEL=$(MODEL) DETECTOR=$(or $(DETECTOR),ssd) SPEED=$(SPEED) \
	  LOCALIZER=$(LOCALIZER) ODOM_NOISE=$(ODOM_NOISE) DEMO_PORT=$(DEMO_PORT)
