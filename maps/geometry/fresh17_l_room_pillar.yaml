# Confirmation map (pred, session 17, written while the one-visibility change was developed on other
# scenarios; no episode ran on it before that change was frozen): a 2 m corridor into an L-shaped room: a
# 4 m wide leg going north, then a 4 m wide leg going east from its top, with a 1 m square pillar in the east
# leg and an exit corridor at the east leg's end.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -3.5, 25.5, 9.5]
free:
  corridor:    [-3.0, -1.0, 6.0, 1.0]    # the robot starts here
  leg_north:   [6.0, -2.0, 10.0, 8.0]
  leg_east:    [10.0, 4.0, 18.0, 8.0]
  exit_east:   [18.0, 5.0, 24.0, 7.0]
occupied:
  pillar:      [12.5, 5.5, 13.5, 6.5]
landmarks:                               # documentation only
  corner: [8.0, 6.0]
  pillar: [13.0, 6.0]
