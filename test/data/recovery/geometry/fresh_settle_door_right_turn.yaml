# Confirmation geometry (pred, session 6, written after loss_settle_s was frozen at 9aa885f):
# a corridor along +x turning right (-y), and 2.3 m after the corner a doorway in the
# left-hand wall into a room (tune_door_after_corner mirrored).
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -13.5, 19.5, 3.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 12.0, 1.0]    # along +x
  down:       [10.0, -12.5, 12.0, -1.0] # the corner turns right, along -y
  doorway:    [12.0, -3.8, 12.2, -2.8]  # 2.3 m past the corner, in the left-hand wall
  room:       [12.2, -8.0, 18.5, -1.0]
