# Session 21 confirmation of the SSD's second look round tracked people the whole-frame pass missed
# (ssd_crop_passes_max; helper sim), written after its window was chosen on the benchmark's placements
# (seed 1) and ssd_walkers.yaml, and before its first episode: a standing robot in the lab, six people
# (library people p00-p06 by id order) in white, saturated and black clothes, which the SSD scores lowest,
# walking across at 2.6 and 4.4 m, diagonally, away and back, and one standing 3.5 m ahead. Measured in
# lockstep at a fixed detector latency (docs/simulation.md, "Session 21"); not a follow scenario (no
# target), so kept beside ssd_walkers, not in scenarios/.
name: fresh21_sim_walkers
description: Walkers in white, saturated and black clothes at 1.5-6 m in front of a standing robot, for the SSD's second look
map: ../../../maps/lab_corridor.yaml
duration_s: 50.0
robot:
  start: [-2.2, 0.6, 0.0]
people:
  - id: a_across_near
    path: [[0.4, 2.0], [0.4, -1.7], [0.4, 2.0], [0.4, -1.7]]
    speed_mps: 0.8
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: b_diagonal
    path: [[3.2, -1.9], [-0.2, 1.9], [3.2, -1.9], [-0.2, 1.9]]
    speed_mps: 0.9
    start_delay_s: 2.0
    shirt_rgb: [40, 160, 60]
    trouser_rgb: [200, 190, 160]
  - id: c_across_far
    path: [[2.2, -2.1], [2.2, 2.1], [2.2, -2.1], [2.2, 2.1]]
    speed_mps: 1.0
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [60, 60, 60]
  - id: d_standing
    path: [[1.3, -0.9]]
    shirt_rgb: [20, 20, 20]
    trouser_rgb: [40, 40, 40]
  - id: e_receding
    path: [[-0.9, -0.2], [3.6, -0.2], [-0.9, -0.2], [3.6, -0.2]]
    speed_mps: 0.6
    start_delay_s: 4.0
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [120, 100, 70]
  - id: f_late_across
    path: [[1.6, 2.0], [1.6, -1.8], [1.6, 2.0]]
    speed_mps: 1.1
    start_delay_s: 12.0
    shirt_rgb: [128, 128, 128]
    trouser_rgb: [90, 70, 50]
