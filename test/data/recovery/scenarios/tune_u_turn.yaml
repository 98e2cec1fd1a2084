# Tuning scenario (issue 12): the U-turn of scenarios/u_turn.yaml walked naturally.
name: tune_u_turn
description: U-turn into the parallel corridor, natural walker (tuning)
map: ../../../../maps/u_turn.yaml
duration_s: 90.0
robot:
  start: [-1.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.0, 0.0], [13.5, 0.0], [13.5, 5.6], [3.0, 5.6]]
    segment_speeds_mps: [1.0, 0.9, 0.9]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [3.0, 5.6]
  radius_m: 2.0
