# Confirmation scenario (pred, session 16, written while the scan change was tuned on other scenarios, before
# any episode ran on it): a natural walker crosses a room with two more exits (north door, east door), leaves
# by the north door and stops just round its east jamb, 1.2 m along the corridor north of the room, hidden
# from the room by its north wall.
name: fresh16_room_north_door
description: Across a room with two exits, out by the north door, the target stops just round its jamb (confirmation)
map: ../maps/fresh16_two_exit_room.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [7.5, 0.0], [9.2, 2.4], [9.2, 3.9], [11.0, 4.3]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [11.0, 4.3]
  radius_m: 1.2
