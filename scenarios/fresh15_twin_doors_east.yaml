# Confirmation scenario (pred, session 15, written after 1d74279 was frozen, before any episode ran on it):
# a natural walker goes down the corridor, past the west one of two doors side by side, turns through the
# east door and walks on diagonally to the east room's far (north-east) corner, where it stops; from the
# corridor that corner is seen only through the east door, from a band west of it.
name: fresh15_twin_doors_east
description: Into the second of two doors side by side, to the room's far corner (confirmation)
map: ../maps/fresh15_twin_doors.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.1, 0.0], [11.1, 2.0], [13.4, 4.5]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [13.4, 4.5]
  radius_m: 1.2
