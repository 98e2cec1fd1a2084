# Confirmation scenario (safety, session 19, written after the scan movers' coasting (crossing.ScanMovers
# coast_s) was frozen, before any episode ran on it): a natural walker goes down the corridor, into the south
# room through its door and to the room's far corner, waits there 12 s out of view of the corridor, then comes
# back out of the door diagonally and walks on east. Someone stands in the corridor just east of the door: the
# target walking out passes 0.52 m from their centre (their scan returns 0.08 m apart: one blob for the scan).
name: fresh19_safety_room_exit_bystander
description: Into the side room, waits in its far corner, out again past someone standing by the door (confirmation)
map: ../maps/fresh14_side_rooms.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.5, 0.0], [11.5, -1.7], [13.2, -4.8], [11.3, -1.6], [12.5, 0.3], [17.0, 0.3]]
    dwell_s: [0.0, 0.0, 0.0, 12.0, 0.0, 0.0, 0.0]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: bystander
    path: [[12.45, -0.75]]
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [70, 70, 70]
success:
  center: [17.0, 0.3]
  radius_m: 1.2
