# Tuning geometry (issue 12): a corridor along +x into a 9 m x 9 m hall with three
# exits (north, east, south), each a corridor.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -14.5, 27.5, 14.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 8.0, 1.0]
  hall:       [8.0, -4.5, 17.0, 4.5]
  north:      [13.5, 4.5, 15.5, 13.5]
  east:       [17.0, -3.0, 26.5, -1.0]
  south:      [9.5, -13.5, 11.5, -4.5]
