# A service building: a corridor with an S-bend (two corners 3 m apart through a
# narrow 1.2 m passage) leading to a long corridor loop with three more corners. Free-space rectangles [x_min, y_min,
# x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -3.5, 22.0, 22.0]
free:
  entry:     [-3.0, -2.5, 3.0, 2.5]
  door:      [3.0, -0.6, 3.2, 0.6]
  leg_a:     [3.2, -1.0, 10.0, 1.0]     # east
  leg_b:     [8.4, 1.0, 9.6, 2.0]       # north, 1.2 m wide: S-bend corners at (9, 0) and (9, 3)
  leg_c:     [8.4, 2.0, 20.0, 4.0]      # east again
  leg_d:     [18.0, 4.0, 20.0, 20.0]    # north: corner at (19, 3)
  leg_e:     [6.0, 18.0, 18.0, 20.0]    # west: corner at (19, 19)
  leg_f:     [6.0, 8.0, 8.0, 18.0]      # south: corner at (7, 19)
landmarks:
  s_corner_1: [9.0, 0.0]
  s_corner_2: [9.0, 3.0]
  loop_corner_1: [19.0, 3.0]
  loop_corner_2: [19.0, 19.0]
  loop_corner_3: [7.0, 19.0]
