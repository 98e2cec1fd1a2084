# The target turns corner 1 and stops 2.5 m past it, out of view of the corridor it
# came from (as someone waiting at a door would). Driving on to a predicted position
# takes the robot away; the target is next to the last observed position.
name: stop_past_corner
description: The target turns a corner and stops just past it, out of view
map: ../maps/office_wing.yaml
duration_s: 60.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [14.0, 0.0], [14.0, 2.5]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [14.0, 2.5]
  radius_m: 1.2
