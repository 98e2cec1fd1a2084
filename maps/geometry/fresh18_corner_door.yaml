# Confirmation map (pred, session 18, written after the LOP-look change was frozen, before any episode ran on
# it): a 2 m corridor east, a corner north into a 2 m corridor, and 4.5 m past the corner a 1.2 m door in
# that corridor's west wall into a 4.6 m x 5 m room.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -2.0, 12.0, 11.0]
free:
  corridor:    [-3.0, -1.0, 10.0, 1.0]   # the robot starts here
  north:       [8.0, 1.0, 10.0, 10.0]
  door:        [7.8, 4.0, 8.0, 5.2]
  room:        [3.2, 2.5, 7.8, 7.5]
landmarks:                               # documentation only
  corner: [9.0, 0.0]
  door: [7.9, 4.6]
