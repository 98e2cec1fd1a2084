# Confirmation scenario (pred, session 10, written after 4e4413d was frozen, before any episode ran on
# it): a natural walker turns right at a T-junction and stops 1.8 m past the corner, 0.3 m from the
# bar's far wall, out of view of the stem it came from.
name: fresh10_t_right_stop_by_wall
description: Right at a T-junction, the target stops just past the corner close to the far wall (confirmation)
map: ../maps/t_junction.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.0, 0.0], [11.7, -0.8], [11.7, -1.8]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [11.7, -1.8]
  radius_m: 1.2
