# Confirmation scenario (pred, session 13, written after 7051d0a was frozen, before any episode ran on
# it): a natural walker comes down the lab's long corridor, turns right into the lab's door and stops in
# the doorway itself, half a step in, between the jambs.
name: fresh13_lab_stop_in_doorway
description: Down the long corridor, the target turns into the lab's door and stops in the doorway (confirmation)
map: ../maps/lab_corridor.yaml
duration_s: 60.0
robot:
  start: [5.75, 11.5, -90.0]
target: target
people:
  - id: target
    path: [[5.75, 10.0], [5.75, 0.7], [5.0, -0.05], [4.45, -0.05]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [4.45, -0.05]
  radius_m: 1.2
