# Confirmation scenario (pred, session 13, written after 7051d0a was frozen, before any episode ran on
# it): a natural walker goes up the office wing's side corridor, turns through the room's door and
# stops just inside, 0.35 m from the room's east wall beside the door's jamb, out of view of the corridor.
name: fresh13_office_stop_inside_door
description: Into the room through its side door, the target stops just inside beside the jamb, against the wall (confirmation)
map: ../maps/office_wing.yaml
duration_s: 60.0
robot:
  start: [4.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[5.5, 0.0], [14.0, 0.0], [14.0, 1.85], [12.6, 1.85], [12.5, 2.7]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [12.5, 2.7]
  radius_m: 1.2
