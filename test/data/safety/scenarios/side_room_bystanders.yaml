# Issue 14 item 4, people standing out of the camera's view, written 2026-12-16 (session 8) after
# unknown obstacles got their own clearance (unmapped_clearance_m, the DWA's unknown_padding_m)
# and those were frozen: a confirmation scenario, never tuned on. The office wing: the target
# walks east down the corridor, north at its end, west through the side room's door (x 13, y 1.5
# to 2.5) and across the room towards its table. Three people stand still: one by the corridor's
# south wall (0.3 m from it, 0.6 m from the target's line), one in the north corridor beside the
# door, one in the room 0.8 m right of the target's way across it; the robot, following, meets
# each off its heading as the lead's door_after_corner bystander was.
name: side_room_bystanders
description: Three people standing beside the target's way through the corridor, the door and the side room
map: ../../../../maps/office_wing.yaml
duration_s: 90.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [14.0, 0.0], [14.0, 2.0], [12.0, 2.0], [11.5, 4.2], [9.0, 4.6]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]           # the configured target colour (config/target_identifier.yaml)
    trouser_rgb: [30, 35, 60]
  - id: corridor_bystander
    path: [[6.0, -0.6]]
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [70, 70, 70]
  - id: door_bystander
    path: [[13.6, 2.9]]
    shirt_rgb: [200, 60, 40]
    trouser_rgb: [40, 40, 40]
  - id: room_bystander
    path: [[12.5, 3.4]]
    shirt_rgb: [60, 160, 70]
    trouser_rgb: [50, 50, 50]
success:
  center: [9.0, 4.6]
  radius_m: 1.5
