# Confirmation map (pred, session 18, written after the LOP-look change was frozen, before any episode ran on
# it): a 2.4 m corridor east, ending in a T-junction with a 2 m corridor north and south.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -10.0, 15.0, 10.0]
free:
  corridor:    [-3.0, -1.2, 11.0, 1.2]   # the robot starts here
  cross:       [11.0, -9.0, 13.0, 9.0]
landmarks:                               # documentation only
  junction: [12.0, 0.0]
