# Confirmation geometry (pred, written after the belief's second tuning was frozen): a
# corridor along +x turning left (+y); 1.5 m after the corner a doorway on the right-hand
# wall into a near room, 6 m after it a doorway on the left-hand wall into a far room.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 17.5, 15.0]
free:
  start_room:   [-2.5, -2.5, 2.0, 2.5]
  door_a:       [2.0, -0.8, 2.2, 0.8]
  corridor:     [2.2, -1.0, 11.0, 1.0]
  up:           [9.0, 1.0, 11.0, 14.0]
  doorway_near: [11.0, 2.0, 11.2, 3.0]
  room_near:    [11.2, 1.5, 16.5, 6.0]
  doorway_far:  [8.8, 6.5, 9.0, 7.5]
  room_far:     [3.0, 5.0, 8.8, 11.0]
