# Confirmation geometry (pred, session 4, written after the belief's doorway lookback was
# frozen): a corridor along +x turning RIGHT (-y) into a 2.2 m wide corridor; 1.4 m after the
# corner a doorway in its right-hand (west) wall, on the corner's inner side, into a room; the
# corridor runs on 12 m to a branch east.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -15.5, 19.0, 3.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 11.2, 1.0]
  down:       [9.0, -14.5, 11.2, -1.0]
  doorway:    [8.8, -2.6, 9.0, -1.4]
  room:       [3.0, -8.5, 8.8, -1.2]
  branch:     [11.2, -12.0, 18.0, -10.0]
