# Confirmation scenario (pred, session 18, written after the LOP-look change (belief strategy) was frozen,
# before any episode ran on it): the target turns the corner north and, 4.6 m past it, goes through the door
# in the west wall into the room and stops in it, out of the line of sight through the door from the corridor.
name: fresh18_corner_door
description: Round a corner north, then in by a west door 4.6 m past it, stopping inside (confirmation)
map: ../maps/fresh18_corner_door.yaml
duration_s: 70.0
robot:
  start: [-1.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.0, 0.0], [9.0, 0.0], [9.0, 4.6], [6.5, 4.6], [5.0, 6.5]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [5.0, 6.5]
  radius_m: 1.2
