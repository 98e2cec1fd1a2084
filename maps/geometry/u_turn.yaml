# Two parallel corridors joined at their east end: the target walks +x, turns
# through the connector and comes back along -x, out of sight behind the dividing wall.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -3.5, 15.5, 8.5]
free:
  room:        [-2.5, -2.5, 2.0, 2.5]
  door:        [2.0, -0.8, 2.2, 0.8]
  corridor_a:  [2.2, -1.0, 14.5, 1.0]   # outbound, along +x
  connector:   [12.5, 1.0, 14.5, 4.6]
  corridor_b:  [2.2, 4.6, 14.5, 6.6]    # return, along -x; dividing wall y in [1.0, 4.6]
landmarks:
  turn: [13.5, 2.8]
  return_end: [3.0, 5.6]
