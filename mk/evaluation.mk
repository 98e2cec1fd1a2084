# make evaluate [EPISODES=30] [SEED=1] [SCENARIOS=all|a,b,path.yaml] [METHODS=s/m,...] [PATIENCE=natural|waits|natural,waits]
#               [PROFILE=auto|default|natural] [PLOTS=none|grid|all] [JOBS=n] [ROS=1]
#               [LOCALIZER=pf] [ODOM_NOISE=0.05]   (each method also with the particle filter, side by side)
#               [DETECTOR=ground_truth|ssd] [DETECTOR_RATE_HZ=10 for ssd, 0 for ground_truth]   (ssd: the real
#               detector on the sprites, 1 / DETECTOR_RATE_HZ s a detection, the flow in between; 0: every frame)
# Many randomised episodes on the lockstep runner, judged by evaluation/judge.py (tools/evaluate.py);
# results/eval/{summary.json, episodes.json, report.md, km_*.png, grid_*.png}.
# The full evaluation of docs/evaluation.md: make evaluate PATIENCE=natural,waits
EPISODES ?= 30
SEED ?= 1
SCENARIOS ?= all
METHODS ?= paper/lr,lop_search/lr,predictive/lr,paper/constant_velocity,map_aware/map_aware,belief/belief
PATIENCE ?= natural
PROFILE ?= auto
PLOTS ?= grid
JOBS ?= $(shell nproc)
EVAL_OUT ?= results/eval
ODOM_NOISE ?= 0.0
# DETECTOR is shared with make demo (default ssd there); here the default is ground_truth.
evaluate: DETECTOR ?= ground_truth
DETECTOR_RATE_HZ ?= $(if $(filter ssd,$(DETECTOR)),10,0)
# LOCALIZER is shared with make demo (true/false there): pf or true selects the particle filter here.
EVAL_LOCALIZER = $(if $(filter pf true,$(LOCALIZER)),pf,exact)
EVAL_ROS = $(if $(ROS),--ros,)
BENCH_TARGETS += bench-evaluation

.PHONY: evaluate bench-evaluation
evaluate: setup
	@$(ROS_ENV) && $(PY) tools/evaluate.py --episodes $(EPISODES) --seed $(SEED) --scenarios $(SCENARIOS) \
	  --methods $(METHODS) --patience $(PATIENCE) --profile $(PROFILE) --plots $(PLOTS) --jobs $(JOBS) \
	  --localizer $(EVAL_LOCALIZER) --odom-noise $(ODOM_NOISE) --detector $(DETECTOR) \
	  --detector-rate-hz $(DETECTOR_RATE_HZ) --out $(EVAL_OUT) $(EVAL_ROS)

# 100 ground_truth episodes of the paper scenario (goal: <= 10 minutes on this 2-core machine), profiled.
bench-evaluation:
	@$(ROS_ENV) && $(PY) bench/bench_evaluation.py
