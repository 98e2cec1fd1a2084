# Session 22 confirmation of the box flow's weak steps (flow/weak_fraction, flow/max_weak_steps; helper sim),
# written after they were chosen on fresh22_sim_walkers.yaml, fresh21_sim_walkers.yaml and ssd_walkers.yaml,
# and before its first episode: a standing robot in the lab, five people, three of them walking across at
# 2.4-3.6 m (where a walker's image moves 8-12 px a frame and the flow's weak steps were seen), one across at
# 5.5 m behind them, one walking towards the robot and back. Measured in lockstep at a fixed detector latency
# with bench/bench_published_recall.py (docs/simulation.md, "Session 22"); not a follow scenario (no target),
# so kept beside ssd_walkers, not in scenarios/.
name: fresh22_sim_crossing
description: Walkers across at 2.4-5.5 m and one approaching, before a standing robot, for the box flow's weak steps
map: ../../../maps/lab_corridor.yaml
duration_s: 50.0
robot:
  start: [-2.2, 0.0, 0.0]
people:
  - id: m_across_2m4
    path: [[0.2, -2.0], [0.2, 2.0], [0.2, -2.0], [0.2, 2.0]]
    speed_mps: 0.9
    shirt_rgb: [90, 110, 160]
    trouser_rgb: [40, 40, 40]
  - id: n_across_3m
    path: [[0.8, 2.1], [0.8, -2.1], [0.8, 2.1], [0.8, -2.1]]
    speed_mps: 1.0
    start_delay_s: 4.0
    shirt_rgb: [220, 120, 40]
    trouser_rgb: [30, 35, 60]
  - id: o_across_3m6
    path: [[1.4, -2.0], [1.4, 2.1], [1.4, -2.0]]
    speed_mps: 0.8
    start_delay_s: 9.0
    shirt_rgb: [128, 128, 128]
    trouser_rgb: [90, 70, 50]
  - id: p_across_5m5
    path: [[3.3, 2.0], [3.3, -2.2], [3.3, 2.0], [3.3, -2.2]]
    speed_mps: 0.6
    start_delay_s: 1.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [60, 80, 130]
  - id: q_towards
    path: [[3.8, 0.4], [-0.5, 0.4], [3.8, 0.4]]
    speed_mps: 0.7
    start_delay_s: 2.0
    shirt_rgb: [40, 160, 60]
    trouser_rgb: [120, 100, 70]
