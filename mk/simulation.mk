# Simulator: benchmark (see bench/bench_simulator.py).
BENCH_TARGETS += bench-simulator

.PHONY: bench-simulator
bench-simulator:
	@$(ROS_ENV) && $(PY) bench/bench_simulator.py
