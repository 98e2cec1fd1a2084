# Issue 14's crossing case in another hall, written 2026-12-16 (session 5) after the navigation
# pause's fix (judged at the speed navigation would take, held while a walker is at arm's length)
# was measured on same_colour_crossing: a confirmation scenario, never tuned on. The office wing's
# 6 m x 5 m entry room: the target walks east through the door into the corridor, round corner 1
# and right at the T-junction; one person crosses the room diagonally towards the robot's path
# (about 50 degrees off the robot's heading, coming at it) at 1.0 m/s, timed to cross its line
# just ahead of it, and another crosses steeply from the north at 1.3 m/s in front of the door.
name: office_diagonal_crossing
description: Two people cross the entry room diagonally in front of the following robot
map: ../../../../maps/office_wing.yaml
duration_s: 80.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [14.0, 0.0], [14.0, 6.0], [20.0, 6.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]           # the configured target colour (config/target_identifier.yaml)
    trouser_rgb: [30, 35, 60]
  - id: diagonal_crosser
    path: [[2.4, -2.2], [-1.2, 2.2]]
    speed_mps: 1.0
    start_delay_s: 2.5
    shirt_rgb: [40, 80, 200]
    trouser_rgb: [60, 60, 60]
  - id: steep_crosser
    path: [[1.8, 2.3], [2.6, -2.3]]
    speed_mps: 1.3
    start_delay_s: 4.8
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [120, 100, 70]
success:
  center: [20.0, 6.0]
  radius_m: 1.5
