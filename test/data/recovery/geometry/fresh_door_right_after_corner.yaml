# Confirmation geometry (pred, session 4, written after the belief's doorway lookback was
# frozen): a corridor along +x turning left (+y) into a 2.2 m wide corridor; 1.4 m after the
# corner a doorway in its RIGHT-hand wall (the other side from scenarios/door_after_corner)
# into a room, and the corridor runs on 9 m to a branch and a second room.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 19.0, 15.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 11.2, 1.0]
  up:         [9.0, 1.0, 11.2, 14.5]
  doorway:    [11.2, 1.4, 11.4, 2.6]
  room:       [11.4, 1.2, 16.5, 7.0]
  branch:     [11.2, 10.0, 18.0, 12.0]
  room_west:  [3.0, 8.0, 8.8, 14.0]
  doorway_w:  [8.8, 11.0, 9.0, 12.2]
