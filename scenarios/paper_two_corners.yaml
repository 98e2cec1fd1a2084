# Table 1 of the paper: from the lab (S) out of the door, left at Corner 1 up the
# 2 m corridor, right at Corner 2 to the elevator (E). Target path 24.7 m.
name: paper_two_corners
description: The paper's realistic scenario (Section 4.1, Figure 8, Table 1)
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]          # x m, y m, yaw deg in map
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.6, 0.6]    # a brisk start, faster than the robot's 0.6 m/s limit
    start_delay_s: 3.0              # the robot identifies the target first (INIT)
    wait_for_robot_m: 5.0           # the paper's walker slowed down when the robot fell behind
    shirt_rgb: [245, 245, 245]      # the white t-shirt of Figure 9
    trouser_rgb: [30, 35, 60]
success:
  center: [11.5, 14.2]              # in front of the elevator
  radius_m: 2.0
