# A crowd of five in the 2 m corridor, walking both ways: two ahead of the target going
# its way, three coming towards the robot along the corridor's other side (0.72 m off
# its axis: simulated people do not step aside, so they keep clear of a robot that
# follows the target on the south side). The target crosses the hall and leaves by the
# east exit.
name: crowd_two_way
description: Five people walking both ways in a 2 m corridor round the target
map: ../maps/atrium.yaml
duration_s: 90.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, -0.3], [14.0, -0.3], [26.0, 0.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: ahead_grey
    path: [[2.5, 0.4], [14.0, 0.4], [22.0, 4.0]]
    speed_mps: 0.9
    start_delay_s: 2.0
    shirt_rgb: [110, 110, 115]
    trouser_rgb: [60, 60, 60]
  - id: ahead_green
    path: [[5.0, -0.5], [14.0, -0.5], [22.0, -1.5]]
    speed_mps: 1.1
    start_delay_s: 2.5
    shirt_rgb: [40, 150, 70]
    trouser_rgb: [50, 50, 80]
  - id: oncoming_red
    path: [[13.0, 0.72], [-2.5, 0.72]]
    speed_mps: 1.1
    start_delay_s: 4.0
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [60, 60, 60]
  - id: oncoming_blue
    path: [[16.0, 2.0], [14.0, 0.72], [-2.5, 0.72]]
    speed_mps: 1.2
    start_delay_s: 9.0
    shirt_rgb: [40, 80, 200]
    trouser_rgb: [90, 70, 50]
  - id: oncoming_yellow
    path: [[20.0, 1.0], [14.0, 0.72], [-2.5, 0.72]]
    speed_mps: 1.0
    start_delay_s: 14.0
    shirt_rgb: [220, 180, 40]
    trouser_rgb: [40, 40, 40]
success:
  center: [25.5, 0.0]
  radius_m: 1.5
