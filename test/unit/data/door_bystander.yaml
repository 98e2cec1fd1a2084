# door_after_corner with the bystander the lead's 30-episode run drew in its episode 1: standing
# in the side room at (12.09, 3.15), about 60 degrees off the robot's heading as it follows the
# target in (outside the camera's view, so seen only by the scan). Before unknown obstacles got
# their own clearance the robot passed them at 0.09-0.10 m (test_control_unknown_obstacles).
name: door_bystander
description: door_after_corner with a person standing in the side room beside the robot's way in
map: ../../../maps/office_wing.yaml
duration_s: 80.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [14.0, 0.0], [14.0, 1.9], [11.5, 1.9], [10.0, 4.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: bystander
    path: [[12.09, 3.15]]
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [70, 70, 70]
success:
  center: [10.0, 4.0]
  radius_m: 1.5
