# Confirmation scenario (pred, session 13, written after 7051d0a was frozen, before any episode ran on
# it): a natural walker leaves the west corridor into the atrium, turns right at once and stops 1.5 m
# round the corridor's corner, 0.35 m from the atrium's west wall: behind the corner the robot comes round.
name: fresh13_atrium_stop_behind_corner
description: Out of the corridor into the atrium, the target turns right and stops against the near wall behind the corner (confirmation)
map: ../maps/atrium.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [13.6, 0.0], [14.4, -0.9], [14.4, -2.5]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [14.4, -2.5]
  radius_m: 1.2
