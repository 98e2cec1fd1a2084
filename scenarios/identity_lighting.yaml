# Issue 13: lighting that changes along the corridor (a dark stretch, a bright one, a dim
# second corridor). A light-grey shirt stands in the bright stretch (grey x 1.35 looks
# white) and a person in the issue's off-white shirt (235, 230, 215) walks towards the
# robot through the dark stretch, passing the target.
name: identity_lighting
description: Brighter and darker corridor segments, a grey shirt in the bright one and an off-white walker
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
lighting:
  - region: [4.7, 2.5, 6.7, 7.0]
    gain: 0.55
  - region: [4.7, 7.0, 6.7, 11.5]
    gain: 1.35
  - region: [6.7, 13.2, 13.5, 15.2]
    gain: 0.7
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.6, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: grey_in_bright_light
    path: [[6.25, 9.5]]
    shirt_rgb: [185, 185, 185]
    trouser_rgb: [40, 40, 50]
  - id: off_white_oncoming
    path: [[5.3, 12.5], [5.3, -0.4], [2.0, -0.4]]
    speed_mps: 0.9
    start_delay_s: 9.0
    shirt_rgb: [235, 230, 215]
    trouser_rgb: [35, 35, 55]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
