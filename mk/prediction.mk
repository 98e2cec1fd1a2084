# Trajectory prediction (issue 4): Figure 5 of the paper, measured (see bench/bench_prediction.py).
BENCH_TARGETS += bench-prediction

.PHONY: bench-prediction
bench-prediction:
	@mkdir -p results/bench
	@$(PY) bench/bench_prediction.py --out results/bench/prediction.json
