# Confirmation scenario (pred, session 9, written after 66b1dd1 was frozen); a natural walker
# turns left at a T-junction and stops 3.5 m along the bar.
name: fresh9_t_left_stop
description: Left at a T-junction, the target stops 3.5 m along the bar (confirmation)
map: ../maps/fresh9_t_left_stop.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [13.2, 0.0], [13.2, 3.5]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [13.2, 3.5]
  radius_m: 1.5
