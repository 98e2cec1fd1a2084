# Confirmation scenario (issue 12): into a room by a doorway on the left and out by its
# far doorway into the parallel corridor, walking back west.
name: fresh_two_doors
description: Through a room with two doors into the parallel corridor (confirmation)
map: ../maps/fresh_two_doors.yaml
duration_s: 80.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [9.5, 0.0], [9.5, 3.0], [12.5, 5.5], [12.5, 8.2], [4.0, 8.2]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [4.0, 8.2]
  radius_m: 2.0
