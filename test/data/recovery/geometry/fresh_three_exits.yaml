# Confirmation geometry (pred, written after the belief's second tuning was frozen): a
# corridor along +x into a junction with three exits (left, straight on, right); the left
# exit bends left again 4 m on, into a corridor parallel to the one walked in.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -11.0, 21.0, 8.0]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 9.0, 1.0]
  junction:   [9.0, -1.5, 12.0, 1.5]
  north:      [9.75, 1.5, 11.25, 6.5]
  back_west:  [3.0, 5.0, 9.75, 6.5]
  east:       [12.0, -0.75, 20.0, 0.75]
  south:      [9.75, -10.0, 11.25, -1.5]
