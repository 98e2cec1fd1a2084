# Confirmation scenario (pred, session 21, written after the change "no depth is no view through the map's
# walls" (belief predictor) was frozen, before any episode ran on it): the target turns left close round the
# inner corner into a narrow corridor north, then right into a narrow corridor east, and walks to its end.
name: fresh21_pred_zigzag
description: Left close round an inner corner into a narrow corridor, then right into another (confirmation)
map: ../maps/fresh21_pred_zigzag.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, -0.2], [8.5, -0.2], [9.5, 0.9], [9.5, 6.9], [11.2, 7.3], [17.5, 7.3]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [17.5, 7.3]
  radius_m: 1.2
