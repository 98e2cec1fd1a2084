# Confirmation geometry (pred, session 4, written after the belief's doorway lookback was
# frozen): a corridor along +x turning left (+y); 4 m after the corner a doorway in the
# left-hand wall into a room; the corridor then opens into a 10 m x 8 m hall with a pillar.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 20.0, 20.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 11.2, 1.0]
  up:         [9.0, 1.0, 11.2, 11.0]
  doorway:    [8.8, 4.0, 9.0, 5.2]
  room:       [3.0, 2.5, 8.8, 8.5]
  hall:       [5.0, 11.0, 19.0, 19.5]
occupied:
  pillar:     [12.5, 14.0, 13.5, 15.0]
