# Past the paper: the target walks at a normal 1.2 m/s, twice the robot's 0.6 m/s limit,
# and waits whenever the robot falls more than 6 m behind.
name: fast_target
description: The paper's two-corner path walked at 1.2 m/s
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    speed_mps: 1.2
    start_delay_s: 3.0
    wait_for_robot_m: 6.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
