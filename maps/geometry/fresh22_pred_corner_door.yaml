# Confirmation map (pred, session 22, written after the change "a viewpoint the look reaches, within 1 m of the
# robot, is looked from here, not sent to move_base" (14cc4c6) was frozen, before any episode ran on it): a 2 m
# corridor east, a right turn into a 2 m corridor south, 7 m long, and a 1.4 m door in its east wall into a room.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -10.0, 17.0, 2.0]
free:
  corridor:    [-3.0, -1.0, 10.0, 1.0]   # the robot starts here
  south:       [8.0, -8.0, 10.0, -1.0]
  door:        [10.0, -6.2, 10.4, -4.8]  # through the corridor's east wall
  room:        [10.4, -9.0, 16.0, -3.0]
landmarks:                               # documentation only
  first_turn: [8.0, -1.0]                # inner corner of the right turn
  door_centre: [10.2, -5.5]
