# Tuning geometry (issue 12): a corridor along +x turning left (+y), and 2 m after the
# corner a doorway in the right-hand wall into a room.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 19.5, 13.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 12.0, 1.0]    # along +x
  up:         [10.0, 1.0, 12.0, 12.5]   # the corner turns left, along +y
  doorway:    [12.0, 2.6, 12.2, 3.6]    # 2 m past the corner, in the right-hand wall
  room:       [12.2, 1.0, 18.5, 8.0]
