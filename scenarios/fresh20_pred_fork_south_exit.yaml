# Confirmation scenario (pred, session 20, written after the look-in-place change (belief strategy) was frozen,
# before any episode ran on it): through the fork hall's south lane, the target turns the corner into the south
# exit corridor and walks down it.
name: fresh20_pred_fork_south_exit
description: Along the fork hall's south lane, the target turns the corner into the south exit (confirmation)
map: ../maps/fresh16_fork_hall.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [8.0, 0.0], [10.0, -1.9], [20.6, -1.9], [20.9, -7.0]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [20.9, -7.0]
  radius_m: 1.2
