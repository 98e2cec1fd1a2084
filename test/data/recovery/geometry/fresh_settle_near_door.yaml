# Confirmation geometry (pred, session 6, written after loss_settle_s was frozen at 9aa885f):
# a corridor along +x turning left (+y), and a doorway in the right-hand wall only 0.6 m
# after the corner, into a room.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 19.5, 13.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 12.0, 1.0]    # along +x
  up:         [10.0, 1.0, 12.0, 12.5]   # the corner turns left, along +y
  doorway:    [12.0, 1.6, 12.2, 2.6]    # 0.6 m past the corner, in the right-hand wall
  room:       [12.2, 1.0, 18.5, 8.0]
