# Table 2 of the paper: out of the lab, turn right, to the end of the corridor
# (one corner; the comparison of recovery times with the LOP + random-search method).
name: paper_single_corner
description: One corner, turning right (Section 4.3, Table 2)
map: ../maps/lab_corridor.yaml
duration_s: 90.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, -11.0]]
    segment_speeds_mps: [1.0, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [5.7, -11.0]
  radius_m: 2.0
