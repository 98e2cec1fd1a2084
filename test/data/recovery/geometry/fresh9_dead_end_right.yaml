# Confirmation geometry (pred, session 9, written after the LOP-look rule and the dead-end stop were
# frozen at 66b1dd1): a corridor along +x turning right (-y) into a 6 m corridor closed at its end.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -9.5, 16.5, 3.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 14.0, 1.0]    # along +x
  down:       [12.0, -7.0, 14.0, -1.0]  # the corner turns right, along -y, closed at y = -7
