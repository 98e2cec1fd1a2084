# The SSD on the simulator (perception_ssd_sim.test): the robot stands at the lab's west end
# looking east; people walk towards it and away (6.2 m down to about 1.2 m), across the lab at
# about 4 and 6 m, and past the door in the corridor 8 m away, in the shipped scenarios' clothes.
name: ssd_walkers
description: Walkers at 1-8 m in front of a standing robot, for the SSD's recall
map: ../../../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-2.2, 0.0, 0.0]
people:
  - id: approaching
    path: [[4.0, -0.7], [-1.1, -0.7], [4.0, -0.7], [-1.1, -0.7]]
    speed_mps: 0.8
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: crossing_near
    path: [[1.8, -2.0], [1.8, 2.7], [1.8, -2.0], [1.8, 2.7]]
    speed_mps: 0.7
    start_delay_s: 2.0
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [60, 60, 60]
  - id: crossing_far
    path: [[3.8, 2.7], [3.8, -2.7], [3.8, 2.7], [3.8, -2.7]]
    speed_mps: 0.5
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [90, 70, 50]
  - id: corridor
    path: [[5.7, -2.5], [5.7, 2.5], [5.7, -2.5]]
    speed_mps: 0.5
    shirt_rgb: [40, 160, 60]
    trouser_rgb: [120, 100, 70]
