# Confirmation map (pred, session 17, written while the one-visibility change was developed on other
# scenarios; no episode ran on it before that change was frozen): a 2 m corridor with two 1.2 m doors in its
# north wall, 6 m apart, each into a 5 m x 4.8 m room; the corridor goes on east past both.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -2.0, 21.0, 7.0]
free:
  corridor:    [-3.0, -1.0, 20.0, 1.0]   # the robot starts here
  door_west:   [6.0, 1.0, 7.2, 1.2]
  room_west:   [4.0, 1.2, 9.0, 6.0]
  door_east:   [12.0, 1.0, 13.2, 1.2]
  room_east:   [10.0, 1.2, 15.0, 6.0]
landmarks:                               # documentation only
  door_west: [6.6, 1.1]
  door_east: [12.6, 1.1]
