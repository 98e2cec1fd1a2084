# Confirmation scenario (pred, session 10, written after 4e4413d was frozen, before any episode ran on
# it): the target makes the U-turn and stops 1 m into the return corridor, 0.35 m from the dividing
# wall, just past its end.
name: fresh10_u_turn_stop_by_wall
description: The target makes the U-turn and stops just past the dividing wall's end, close to it (confirmation)
map: ../maps/u_turn.yaml
duration_s: 70.0
robot:
  start: [-1.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.0, 0.0], [13.5, 0.0], [13.5, 4.95], [11.5, 4.95]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [11.5, 4.95]
  radius_m: 1.2
