# A corridor along +x ending in a T: the target may turn left (+y) or right (-y).
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -12.5, 14.5, 12.5]
free:
  room:     [-2.5, -2.5, 3.0, 2.5]
  door:     [3.0, -0.5, 3.2, 0.5]
  stem:     [3.2, -1.0, 10.0, 1.0]      # 2 m wide corridor along +x
  bar:      [10.0, -11.5, 12.0, 11.5]   # the T's bar, along y
landmarks:
  junction: [11.0, 0.0]
  left_end: [11.0, 11.0]
  right_end: [11.0, -11.0]
