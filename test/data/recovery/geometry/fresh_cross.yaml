# Confirmation geometry (issue 12): a four-way crossing half way along a corridor, walked
# straight through; the corridor then turns left (+y).
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -10.5, 19.5, 12.5]
free:
  start_room: [-2.5, -2.5, 2.0, 2.5]
  door_a:     [2.0, -0.8, 2.2, 0.8]
  corridor:   [2.2, -1.0, 16.0, 1.0]
  cross_up:   [7.0, 1.0, 9.0, 9.0]
  cross_down: [7.0, -9.5, 9.0, -1.0]
  up:         [14.0, 1.0, 16.0, 11.5]
