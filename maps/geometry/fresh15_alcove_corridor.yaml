# Confirmation map (pred, session 15, written after 1d74279 was frozen): a 31 m straight corridor, 2 m wide,
# with one 1.6 m x 1.4 m alcove in its south wall 12-13.6 m along.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -3.5, 29.0, 2.5]
free:
  corridor:    [-3.0, -1.0, 28.0, 1.0]   # the robot starts here
  alcove:      [12.0, -2.4, 13.6, -1.0]
landmarks:                               # documentation only
  alcove: [12.8, -1.7]
