# Confirmation map (pred, session 14, written after d39857b was frozen): a 2 m corridor opening into a
# 10 m x 10 m hall with a 1.6 m square pillar 2 m inside it, in line with the corridor; exits north (1.6 m,
# beyond the pillar) and east (straight ahead). Free-space rectangles [x_min, y_min, x_max, y_max] in metres;
# tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -6.5, 27.0, 12.0]
free:
  corridor:    [-3.0, -1.0, 12.0, 1.0]   # the robot starts here
  hall:        [12.0, -5.0, 22.0, 5.0]
  exit_north:  [17.0, 5.0, 18.6, 11.0]
  exit_east:   [22.0, -0.8, 26.0, 0.8]
occupied:
  pillar:      [14.0, -0.8, 15.6, 0.8]
landmarks:                               # documentation only
  hall_entrance: [12.0, 0.0]
  pillar: [14.8, 0.0]
