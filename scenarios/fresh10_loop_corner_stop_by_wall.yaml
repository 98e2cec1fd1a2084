# Confirmation scenario (pred, session 10, written after 4e4413d was frozen, before any episode ran on
# it): on the service loop the target turns the first loop corner north and stops 2 m past it, 0.4 m
# from the corridor's outer wall.
name: fresh10_loop_corner_stop_by_wall
description: The target turns a loop corner and stops just past it close to the outer wall (confirmation)
map: ../maps/service_loop.yaml
duration_s: 60.0
robot:
  start: [11.0, 3.0, 0.0]
target: target
people:
  - id: target
    path: [[12.5, 3.0], [19.0, 3.0], [19.6, 4.2], [19.6, 5.0]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [19.6, 5.0]
  radius_m: 1.2
