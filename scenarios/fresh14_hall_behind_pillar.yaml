# Confirmation scenario (pred, session 14, written after d39857b was frozen, before any episode ran on it):
# a natural walker comes out of the corridor into the hall, goes round the north side of the pillar in
# line with the corridor and stops just behind it (0.7 m east of its far face), hidden from the corridor
# and the hall's entrance; the hall has exits north and east.
name: fresh14_hall_behind_pillar
description: Into the hall, round the pillar in line with the corridor, the target stops just behind it (confirmation)
map: ../maps/fresh14_pillar_hall.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [12.3, 0.0], [13.6, 1.6], [15.9, 1.6], [16.3, 0.3]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [16.3, 0.3]
  radius_m: 1.2
