# Confirmation map (pred, session 16, written while the scan change was tuned on other scenarios, before any
# episode ran on it): a 2 m corridor into a 6 m wide hall that forks round a 1.6 m x 12 m block into two 2.2 m
# lanes (north and south), each turning away at its far end (north lane north, south lane south).
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -9.0, 28.0, 9.0]
free:
  corridor:    [-3.0, -1.0, 4.0, 1.0]    # the robot starts here
  hall:        [4.0, -3.0, 22.0, 3.0]
  north_exit:  [20.0, 3.0, 22.0, 8.0]
  south_exit:  [20.0, -8.0, 22.0, -3.0]
occupied:
  block:       [10.0, -0.8, 20.0, 0.8]
landmarks:                               # documentation only
  fork: [10.0, 0.0]
