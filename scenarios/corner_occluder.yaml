# A corner where a second person comes out of the branch: just after the target has
# turned corner 1, a man in a dark red shirt steps out of the branch east at the
# T-junction and walks down the north corridor towards the robot, between the robot
# and the target, then along the east corridor, keeping to its side (0.75 m off the
# corridors' axes: simulated people do not step aside for the robot).
name: corner_occluder
description: Past a corner, a person coming out of a branch walks between the robot and the target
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
  - id: branch_walker
    path: [[20.0, 6.0], [14.75, 6.0], [14.75, 0.72], [4.0, 0.72]]
    speed_mps: 1.1
    start_delay_s: 14.0
    shirt_rgb: [150, 30, 40]
    trouser_rgb: [70, 70, 70]
success:
  center: [22.0, 12.0]
  radius_m: 2.0
