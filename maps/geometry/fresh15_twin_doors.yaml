# Confirmation map (pred, session 15, written after 1d74279 was frozen): a 2 m corridor along +x with two
# 1 m doors side by side in its north wall, 0.6 m apart, each into its own 3.8 m x 4 m room (a 0.2 m wall
# between the rooms); the corridor goes on 8 m past them to a dead end.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -2.5, 22.0, 6.5]
free:
  corridor:    [-3.0, -1.0, 20.0, 1.0]   # the robot starts here
  door_west:   [9.0, 1.0, 10.0, 1.2]
  room_west:   [6.4, 1.2, 10.2, 5.2]
  door_east:   [10.6, 1.0, 11.6, 1.2]
  room_east:   [10.4, 1.2, 14.2, 5.2]
landmarks:                               # documentation only
  door_west: [9.5, 1.1]
  door_east: [11.1, 1.1]
