# Confirmation scenario (pred, session 10, written after 4e4413d was frozen, before any episode ran on
# it; added at 23:42 after fresh10_t_right_stop_by_wall showed no loss in 3 episodes): the target walks
# through the service building's S-bend and stops 1.2 m past its second corner, 0.4 m from the north wall.
name: fresh10_s_bend_stop_by_wall
description: Through the S-bend, the target stops just past its second corner close to the wall (confirmation)
map: ../maps/service_loop.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [9.0, 0.0], [9.0, 3.0], [10.2, 3.6]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [10.2, 3.6]
  radius_m: 1.2
