# Parameters of nodes/episode_recorder (make demo: records a simulated run, writes its report).
scenario: ''                      # -, path: the scenario being run (success region, name, duration)
output_dir: results/demo          # -, path: metrics.json, report.md and trajectory.png go here
strategy: paper                   # -, any: recovery strategy in use (labels the report)
model: lr                         # -, any: predictor model in use (labels the report)
detector: ssd                     # -, any: person detector backend in use (recorded in metrics.json)
timeout_s: 0.0                    # s, >= 0: end of the run in sim time; 0 = the scenario's duration_s
sample_rate_hz: 10.0              # Hz, (0, 100]: rate of the checks for the end of the run (truth is recorded at its own rate)
patience: ''                      # -, any: walkers' patience in the run (labels the report; sim.launch sets the simulator's)
