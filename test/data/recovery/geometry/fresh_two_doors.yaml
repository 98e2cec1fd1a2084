# Confirmation geometry (issue 12): a corridor with a doorway into a room on the left; the
# room's second doorway, on its far side, leads into a parallel corridor.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 21.5, 14.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 20.5, 1.0]
  doorway_1:  [9.0, 1.0, 10.0, 1.2]
  room:       [6.0, 1.2, 14.0, 7.0]
  doorway_2:  [12.0, 7.0, 13.0, 7.2]
  corridor_2: [2.0, 7.2, 20.5, 9.2]
