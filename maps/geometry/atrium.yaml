# An atrium: a long 2 m corridor opening into a 10 m x 12 m hall with three exits:
# north, east (straight ahead of the corridor) and south (just beside the entrance). Free-space rectangles [x_min, y_min, x_max, y_max] in metres;
# tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -12.0, 30.0, 14.0]
free:
  corridor:   [-3.0, -1.0, 14.0, 1.0]   # 2 m wide, 17 m long, along +x
  hall:       [14.0, -6.0, 24.0, 6.0]
  exit_north: [18.0, 6.0, 19.6, 13.0]   # 1.6 m exits, each a short corridor
  exit_east:  [24.0, -0.8, 29.0, 0.8]
  exit_south: [14.6, -11.0, 16.2, -6.0]
occupied:
  pillar_1:   [17.5, 2.5, 18.1, 3.1]
  pillar_2:   [17.5, -3.1, 18.1, -2.5]
landmarks:
  hall_entrance: [14.0, 0.0]
  north_exit: [18.8, 6.0]
  east_exit: [24.0, 0.0]
  south_exit: [15.4, -6.0]
