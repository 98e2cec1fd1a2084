# make evaluate [EPISODES=10] [SEED=1] [SCENARIOS=a,b] [STRATEGIES=x,y] [MODELS=m,n] [METHODS=s/m,...] [ROS=1]
#               [LOCALIZER=pf] [ODOM_NOISE=0.05]   (each method also with the particle filter, side by side)
# Many randomised episodes on the lockstep runner (tools/evaluate.py); results/eval/.
EPISODES ?= 10
SEED ?= 1
SCENARIOS ?= paper_two_corners,paper_single_corner
STRATEGIES ?= paper,lop_search,predictive
MODELS ?= lr
METHODS ?=
ODOM_NOISE ?= 0.0
# LOCALIZER is shared with make demo (true/false there): pf or true selects the particle filter here.
EVAL_LOCALIZER = $(if $(filter pf true,$(LOCALIZER)),pf,exact)
EVAL_ROS = $(if $(ROS),--ros,)
EVAL_METHODS = $(if $(METHODS),--methods $(METHODS),)
BENCH_TARGETS += bench-evaluation

.PHONY: evaluate bench-evaluation
evaluate: setup
	@$(ROS_ENV) && $(PY) tools/evaluate.py --episodes $(EPISODES) --seed $(SEED) --scenarios $(SCENARIOS) \
	  --strategies $(STRATEGIES) --models $(MODELS) $(EVAL_METHODS) $(EVAL_ROS) \
	  --localizer $(EVAL_LOCALIZER) --odom-noise $(ODOM_NOISE)

# 100 episodes of the paper scenario (goal: <= 10 minutes on this 2-core machine).
bench-evaluation:
	@$(ROS_ENV) && $(PY) bench/bench_evaluation.py
