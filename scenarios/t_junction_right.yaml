# Past the paper: a T-junction where the target may go either way (here: right, -y;
# t_junction_left is the mirror). A predictor that ignores the map aims at the wall.
name: t_junction_right
description: The target turns right at a T-junction
map: ../maps/t_junction.yaml
duration_s: 100.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.0, 0.0], [11.0, -10.0]]
    segment_speeds_mps: [0.8, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [11.0, -10.0]
  radius_m: 2.0
