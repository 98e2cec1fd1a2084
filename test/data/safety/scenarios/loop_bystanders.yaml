# Issue 14 item 4, people standing beside a fast walker's way, written 2026-12-16 (session 9) after
# the safety layer's steer round unknown obstacles and standing people (SafetyLayer.steer:
# steer_max_radps 0.6, steer_lookahead_s 1.0, view_half_angle_rad 0.45, the target never steered
# round) was frozen on side_room_bystanders and door_after_corner: a confirmation scenario, never
# tuned on. The service loop (maps/service_loop, 2 m corridors): the target walks east along the
# south corridor, north up the east one, west along the north one and south; three people stand
# still beside its line, 0.55-0.6 m off it: in the south corridor by its south wall, in the east
# corridor on its east side, and further up on its west side (0.35 m from the wall).
name: loop_bystanders
description: Three people standing beside the target's way round the service loop
map: ../../../../maps/service_loop.yaml
duration_s: 120.0
robot:
  start: [11.0, 3.0, 0.0]
target: target
people:
  - id: target
    path: [[12.5, 3.0], [19.0, 3.0], [19.0, 19.0], [7.0, 19.0], [7.0, 10.0]]
    speed_mps: 1.2
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]           # the configured target colour (config/target_identifier.yaml)
    trouser_rgb: [30, 35, 60]
  - id: south_bystander
    path: [[15.0, 2.45]]
    shirt_rgb: [200, 60, 40]
    trouser_rgb: [40, 40, 40]
  - id: east_bystander
    path: [[19.6, 9.0]]
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [70, 70, 70]
  - id: west_bystander
    path: [[18.45, 15.0]]
    shirt_rgb: [60, 160, 70]
    trouser_rgb: [50, 50, 50]
success:
  center: [7.0, 10.0]
  radius_m: 2.0
