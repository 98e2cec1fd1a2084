# Confirmation scenario (pred, session 16, written while the scan change was tuned on other scenarios, before
# any episode ran on it): a natural walker comes out of the corridor into a wide hall that forks round a long
# block, takes the north lane and stops in it 5.5 m past the fork, hidden from the hall's middle by the block.
name: fresh16_fork_north_lane
description: Into a wide hall forking round a block, the target takes the north lane and stops in it (confirmation)
map: ../maps/fresh16_fork_hall.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [8.0, 0.0], [10.5, 1.9], [15.5, 1.9]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [15.5, 1.9]
  radius_m: 1.2
