# Written 2026-12-16 after the navigation-pause fix (a confirmation scenario, never tuned on):
# in the lab, the target turns north at the corridor's corner and is lost there; while the robot
# recovers (LOP, navigation), one walker crosses its way just before the corner, from the north,
# and a second, later and faster, 1.1 m further back.
# Judged for collisions while moving and the robot's closest approach to anyone while it moves.
name: lab_corner_crossing
description: Walkers cross the robot's way at the lab corridor's corner while it recovers the target
map: ../../../../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.6, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]           # the configured target colour (config/target_identifier.yaml)
    trouser_rgb: [30, 35, 60]
  - id: corner_crosser
    path: [[4.9, 2.6], [4.9, -2.6]]
    speed_mps: 1.0
    start_delay_s: 8.5
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [60, 60, 60]
  - id: late_crosser
    path: [[3.8, 2.7], [3.8, -2.7]]
    speed_mps: 1.2
    start_delay_s: 10.5
    shirt_rgb: [40, 160, 60]
    trouser_rgb: [120, 100, 70]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
