# Figure 9: a non-target standing in the middle of the lab and another standing in
# the corridor; both in other colours. The robot must follow only the target.
name: paper_distractors
description: Two-corner run with non-targets standing in the lab and in the corridor (Figure 9)
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.6, 0.6]    # a brisk start, faster than the robot's 0.6 m/s limit
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: lab_bystander
    path: [[2.8, 1.6]]              # standing in the lab, left of the target's path
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [60, 60, 60]
  - id: corridor_bystander
    path: [[6.2, 8.0]]              # standing against the corridor's east wall
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [90, 70, 50]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
