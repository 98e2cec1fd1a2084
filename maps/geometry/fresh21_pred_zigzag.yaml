# Confirmation map (pred, session 21, written after the change "no depth is no view through the map's walls"
# was frozen, before any episode ran on it): a 2 m corridor east, a left turn into a 1.6 m corridor north, a
# right turn into a 1.6 m corridor east again. The narrow corridors put the camera close to the inner corners.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -3.0, 20.0, 10.0]
free:
  corridor:    [-3.0, -1.0, 10.6, 1.0]   # the robot starts here
  north:       [9.0, 1.0, 10.6, 8.0]
  east:        [10.6, 6.4, 19.0, 8.0]
landmarks:                               # documentation only
  first_turn: [9.0, 1.0]                 # inner corner of the left turn
  second_turn: [10.6, 6.4]               # inner corner of the right turn
