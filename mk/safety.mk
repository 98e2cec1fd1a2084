# Faults and safety (issue 14): stop latency benchmark (bench/bench_safety.py).
BENCH_TARGETS += bench-safety

.PHONY: bench-safety
bench-safety:
	@mkdir -p results/bench
	@$(ROS_ENV) && $(PY) bench/bench_safety.py --out results/bench/safety.json
