# Confirmation map (pred, session 16, written while the scan change was tuned on other scenarios, before any
# episode ran on it): a 2 m corridor into a 6 m x 6 m room with two more exits: a 1.2 m door in its north wall
# near the east side, into an east-west corridor north of the room, and a 1.2 m door in its east wall, into a
# corridor going on east.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -5.0, 20.0, 7.5]
free:
  corridor:    [-3.0, -1.0, 5.0, 1.0]    # the robot starts here
  room:        [5.0, -3.0, 11.0, 3.0]
  north_door:  [8.6, 3.0, 9.8, 3.2]
  north_hall:  [3.0, 3.2, 16.0, 5.4]
  east_door:   [11.0, -0.6, 11.2, 0.6]
  east_hall:   [11.2, -1.0, 18.0, 1.0]
landmarks:                               # documentation only
  north_door: [9.2, 3.1]
  east_door: [11.1, 0.0]
