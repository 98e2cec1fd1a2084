# A T-junction where the target walks on: round corner 1, past the branch east at
# y = 6 and on to the top of the north corridor, round corner 2. The branch is the
# tempting wrong way.
name: t_junction_walk_on
description: The target turns a corner, walks on past a branch (T-junction) and turns again
map: ../maps/office_wing.yaml
duration_s: 100.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [14.0, 0.0], [14.0, 12.0], [22.0, 12.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [22.0, 12.0]
  radius_m: 2.0
