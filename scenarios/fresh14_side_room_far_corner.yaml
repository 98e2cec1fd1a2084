# Confirmation scenario (pred, session 14, written after d39857b was frozen, before any episode ran on it):
# a natural walker goes down the corridor past the north room's door, turns through the south room's door
# and walks on diagonally to the room's far (south-west) side, where it stops; from the corridor it is seen
# only along the door's axis.
name: fresh14_side_room_far_corner
description: Past one side room's door, into the other side room and across it to its far corner (confirmation)
map: ../maps/fresh14_side_rooms.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.5, 0.0], [11.5, -1.7], [10.0, -4.8]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [10.0, -4.8]
  radius_m: 1.2
