# Navigation (issue 5, follower_nav): planning and localization benchmarks.
BENCH_TARGETS += bench-nav

.PHONY: bench-nav
bench-nav:
	@mkdir -p results/bench
	@$(ROS_ENV) && $(PY) bench/bench_planning.py --out results/bench/planning.json
	@$(ROS_ENV) && $(PY) bench/bench_localization.py --out results/bench/localization.json
