# Confirmation scenario (pred, session 17, written while the one-visibility change was developed on other
# scenarios; no episode ran on it before that change was frozen): a natural walker passes the first of two
# doors on the corridor's north side, enters the second and stops inside the room 1.7 m east of the door,
# out of the line of sight through the door from the corridor's middle.
name: fresh17_second_door_inside
description: Past one north door, in by the second, the target stops inside beside it (confirmation)
map: ../maps/fresh17_two_doors_north.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [12.6, 0.0], [12.6, 2.0], [14.3, 2.5]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [14.3, 2.5]
  radius_m: 1.2
