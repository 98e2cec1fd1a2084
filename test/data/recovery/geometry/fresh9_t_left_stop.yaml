# Confirmation geometry (pred, session 9, written after the LOP-look rule and the dead-end stop were
# frozen at 66b1dd1): a corridor along +x meeting the middle of a 2.5 m wide bar running along y.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -10.5, 17.5, 10.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  stem:       [2.2, -0.9, 12.0, 0.9]    # along +x
  bar:        [12.0, -9.5, 14.5, 9.5]   # the T's bar, along y
