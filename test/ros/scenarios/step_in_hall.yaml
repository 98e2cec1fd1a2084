# rostest follow_step_in: the target walks down the atrium's corridor into the hall and across it
# to the east exit; as the robot follows into the hall, a bystander standing north of its way steps
# across its path 1.2 m ahead of it, and another, south of it, walks across its path later.
name: step_in_hall
description: Two walkers step into the following robot's path (test/ros/follow_step_in.test)
map: ../../../maps/atrium.yaml
duration_s: 80.0
robot:
  start: [2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[3.5, 0.0], [14.0, 0.0], [23.5, 0.0], [26.0, 0.0]]
    speed_mps: 0.7
    start_delay_s: 2.0
    wait_for_robot_m: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: first_crosser
    path: [[16.5, 3.0]]
    speed_mps: 1.0
    step_in_m: 3.0
    step_in_ahead_m: 1.2
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [60, 40, 30]
  - id: second_crosser
    path: [[20.5, -4.0]]
    speed_mps: 1.2
    step_in_m: 4.5
    step_in_ahead_m: 1.5
    shirt_rgb: [200, 60, 40]
    trouser_rgb: [40, 40, 40]
success:
  center: [24.5, 0.0]
  radius_m: 2.0
