# No one: the robot drives up the empty corridor (perception_ssd_empty.test); the SSD must not
# see a person in the walls, the floor, the door openings or the corridor's end.
name: ssd_empty_corridor
description: The empty corridor, for the SSD's false positives
map: ../../../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [5.7, 0.8, 90.0]
people: []
