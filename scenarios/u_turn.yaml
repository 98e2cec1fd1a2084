# Past the paper: its own stated limit. The target walks the outbound corridor, turns
# through the connector and comes back along the parallel corridor, out of sight
# behind the dividing wall: the robot must not extrapolate the U-turn into the wall.
name: u_turn
description: The target makes a U-turn into a parallel corridor
map: ../maps/u_turn.yaml
duration_s: 120.0
robot:
  start: [-1.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.0, 0.0], [13.5, 0.0], [13.5, 5.6], [3.0, 5.6]]
    segment_speeds_mps: [0.8, 0.6, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [3.0, 5.6]
  radius_m: 2.0
