# Session 22 confirmation of where perception_ssd_sim's published misses come from (helper sim; written after
# the misses were classified on ssd_walkers.yaml and fresh21_sim_walkers.yaml at 0.30 and 0.45 s latency, and
# before its first episode): a standing robot in the lab, people passing in front of one another at 1.5-6 m
# (two crossing in opposite directions at 3.1 and 5.2 m, a walker passing in front of a standing person, one
# walking away and back behind them, one entering late from the side). Measured in lockstep at a fixed detector
# latency with bench/bench_published_recall.py (docs/simulation.md, "Session 22"); not a follow scenario (no
# target), so kept beside ssd_walkers, not in scenarios/.
name: fresh22_sim_walkers
description: People passing in front of one another at 1.5-6 m before a standing robot, for the published boxes' misses
map: ../../../maps/lab_corridor.yaml
duration_s: 50.0
robot:
  start: [-2.2, 0.0, 0.0]
people:
  - id: g_near_south
    path: [[0.9, 2.2], [0.9, -2.2], [0.9, 2.2], [0.9, -2.2]]
    speed_mps: 0.8
    shirt_rgb: [60, 80, 130]
    trouser_rgb: [40, 40, 40]
  - id: h_far_north
    path: [[3.0, -2.3], [3.0, 2.3], [3.0, -2.3], [3.0, 2.3]]
    speed_mps: 0.7
    start_delay_s: 1.0
    shirt_rgb: [200, 190, 160]
    trouser_rgb: [30, 35, 60]
  - id: i_standing
    path: [[2.2, 0.6]]
    shirt_rgb: [160, 60, 120]
    trouser_rgb: [60, 60, 60]
  - id: j_passing_front
    path: [[0.2, -1.8], [0.2, 2.0], [0.2, -1.8]]
    speed_mps: 1.0
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [90, 70, 50]
  - id: k_away_back
    path: [[-0.6, -0.8], [3.8, -0.3], [-0.6, -0.8], [3.8, -0.3]]
    speed_mps: 0.6
    start_delay_s: 2.0
    shirt_rgb: [40, 160, 60]
    trouser_rgb: [120, 100, 70]
  - id: l_late_side
    path: [[1.5, -2.1], [1.5, 2.2]]
    speed_mps: 0.9
    start_delay_s: 20.0
    shirt_rgb: [230, 200, 40]
    trouser_rgb: [60, 80, 130]
