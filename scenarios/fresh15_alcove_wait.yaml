# Confirmation scenario (pred, session 15, written after 1d74279 was frozen, before any episode ran on it):
# a natural walker goes down a long straight corridor, steps into a side alcove in its south wall, waits
# there 20 s in the alcove's far corner (hidden from the corridor behind it by the alcove's west wall), then
# walks on east to the corridor's end.
name: fresh15_alcove_wait
description: Down a long corridor, into a side alcove, waits 20 s there, then on to the end (confirmation)
map: ../maps/fresh15_alcove_corridor.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [12.0, 0.0], [12.3, -1.9], [13.0, 0.0], [26.0, 0.0]]
    dwell_s: [0.0, 0.0, 20.0, 0.0, 0.0]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [26.0, 0.0]
  radius_m: 1.2
