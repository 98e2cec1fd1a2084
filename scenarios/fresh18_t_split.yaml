# Confirmation scenario (pred, session 18, written after the LOP-look change (belief strategy) was frozen,
# before any episode ran on it): the target and a second person (other clothes) walk east side by side; at
# the T-junction the second person turns south, the target north.
name: fresh18_t_split
description: Two walk side by side to a T-junction; the other turns south, the target north (confirmation)
map: ../maps/fresh18_t_split.yaml
duration_s: 80.0
robot:
  start: [-1.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.0, 0.4], [11.7, 0.4], [11.7, 8.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: other
    path: [[0.2, -0.4], [12.3, -0.4], [12.3, -8.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.5
    shirt_rgb: [40, 70, 160]
    trouser_rgb: [120, 120, 120]
success:
  center: [11.7, 8.0]
  radius_m: 1.5
