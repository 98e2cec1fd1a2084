# Confirmation map (pred, session 19, written after the look on a navigation leg to the LOP was frozen, before
# any episode ran on it): an 8 m x 6 m room whose 1.2 m door in the north wall is 1.5 m east of the room's
# middle, into a 2 m corridor running west past the door.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-12.0, -4.0, 7.0, 7.0]
free:
  room:        [-3.0, -3.0, 6.0, 3.0]   # the robot starts here
  door:        [3.4, 3.0, 4.6, 3.2]
  corridor:    [-11.0, 3.2, 6.0, 5.2]
landmarks:                               # documentation only
  door: [4.0, 3.1]
