# Parameters of diagnostic_aggregator's aggregator_node (Debian's libdiagnostic-aggregator-tools),
# started by launch/diagnostics.launch: /diagnostics of every node grouped on /diagnostics_agg,
# shown by `rosrun person_follower rosdiagnostic` or `rostopic echo /diagnostics_agg`.
# Status names are '<node>: <task>' (diagnostic_updater's); each group takes its nodes' statuses,
# and one not updated for timeout s turns STALE (its node died or hangs).
pub_rate: 1.0                           # Hz, > 0: /diagnostics_agg publishing rate
base_path: ''                           # -, any: prefix of every aggregated status name
analyzers:
  perception:
    type: diagnostic_aggregator/GenericAnalyzer   # -, plugin: the analyzer class
    path: Perception                    # -, any: group name under base_path
    startswith: [person_detector, target_identifier]   # -, node names: statuses taken into the group
    timeout: 5.0                        # s, > 0: a status older than this is STALE
  prediction:
    type: diagnostic_aggregator/GenericAnalyzer   # -, plugin: the analyzer class
    path: Prediction                    # -, any: group name under base_path
    startswith: [trajectory_predictor]  # -, node names: statuses taken into the group
    timeout: 5.0                        # s, > 0: a status older than this is STALE
  navigation:
    type: diagnostic_aggregator/GenericAnalyzer   # -, plugin: the analyzer class
    path: Navigation                    # -, any: group name under base_path
    startswith: [map_server, localizer, move_base, cmd_vel_mux]   # -, node names: statuses taken into the group
    timeout: 5.0                        # s, > 0: a status older than this is STALE
  control:
    type: diagnostic_aggregator/GenericAnalyzer   # -, plugin: the analyzer class
    path: Control                       # -, any: group name under base_path
    startswith: [follower_controller]   # -, node names: statuses taken into the group
    timeout: 5.0                        # s, > 0: a status older than this is STALE
