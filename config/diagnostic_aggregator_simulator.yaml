# The simulator's group for launch/diagnostics.launch (simulator:=true, as sim.launch sets it);
# keys as in config/diagnostic_aggregator.yaml, loaded under its analyzers.
simulator:
  type: diagnostic_aggregator/GenericAnalyzer   # -, plugin: the analyzer class
  path: Simulator                     # -, any: group name under base_path
  startswith: [simulator]             # -, node names: statuses taken into the group
  timeout: 5.0                        # s, > 0: a status older than this is STALE
