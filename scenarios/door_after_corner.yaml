# A door just after a corner: the target turns left round corner 1 and, 1.9 m on,
# enters a side room. A prediction from the walk before the corner points up the
# empty corridor; the target is in the room.
name: door_after_corner
description: The target turns a corner and enters a side room within 2 m of it
map: ../maps/office_wing.yaml
duration_s: 80.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [14.0, 0.0], [14.0, 1.9], [11.5, 1.9], [10.0, 4.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [10.0, 4.0]
  radius_m: 1.5
