# Confirmation geometry (issue 12, written after the tuning was frozen): a corridor along +x
# turning right (-y); 2.5 m after the corner a doorway in the left-hand wall into a room.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -14.5, 19.5, 3.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 11.0, 1.0]
  down:       [9.0, -13.5, 11.0, -1.0]
  doorway:    [11.0, -4.6, 11.2, -3.6]
  room:       [11.2, -8.5, 18.5, -1.5]
