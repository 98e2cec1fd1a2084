# Tuning geometry (issue 12): a corridor along +x with a side branch (+y) half way,
# walked past; at its end the corridor turns right (-y).
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -12.5, 17.5, 12.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 16.0, 1.0]
  branch:     [7.0, 1.0, 9.0, 11.5]     # the side branch, walked past
  down:       [14.0, -11.5, 16.0, -1.0] # the corner at the end turns right
