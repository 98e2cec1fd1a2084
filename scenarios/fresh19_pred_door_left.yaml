# Confirmation scenario (pred, session 19, written after the look on a navigation leg to the LOP (belief
# strategy) was frozen, before any episode ran on it): the target crosses the room diagonally to its north
# door, goes through and turns west (left) along the corridor; the door's frame hides the corridor from the
# robot following behind, and the straight line to where the target was last seen runs round that frame.
name: fresh19_pred_door_left
description: Diagonally to a north door, through it, left along the corridor (confirmation)
map: ../maps/fresh19_pred_door_left.yaml
duration_s: 80.0
robot:
  start: [-0.5, -2.5, 45.0]
target: target
people:
  - id: target
    path: [[1.0, -1.5], [4.0, 2.2], [4.0, 4.2], [-9.0, 4.2]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [-9.0, 4.2]
  radius_m: 1.5
