# Confirmation geometry (pred, session 6, written after loss_settle_s was frozen at 9aa885f):
# a corridor along +x turning left (+y), and 2.8 m after the corner a 1.6 m wide side
# corridor in the right-hand wall, leading east.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 20.5, 13.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 12.0, 1.0]    # along +x
  up:         [10.0, 1.0, 12.0, 12.5]   # the corner turns left, along +y
  branch:     [12.0, 3.0, 19.5, 4.6]    # the side corridor east
