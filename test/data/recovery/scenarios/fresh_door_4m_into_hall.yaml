# Confirmation scenario (pred, session 4, written after the belief's doorway lookback was
# frozen at 892b521): round a left-hand corner, 4.6 m up the corridor through a doorway on the
# left into a room; the corridor runs on into a hall.
name: fresh_door_4m_into_hall
description: Left turn, a door on the left 4.6 m after the corner, a hall beyond (confirmation)
map: ../maps/fresh_door_4m_into_hall.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [10.1, 0.0], [10.1, 4.6], [7.5, 4.6], [5.5, 7.0]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [5.5, 7.0]
  radius_m: 1.5
