# Confirmation map (pred, session 14, written after d39857b was frozen): a 2 m corridor along +x with a
# side room on each side, their doors 3 m apart (north room's door first), each room 5 m x 4.8 m.
# Free-space rectangles [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -7.5, 20.0, 7.5]
free:
  entry:       [-3.0, -2.5, 3.0, 2.5]    # the robot starts here
  door_entry:  [3.0, -0.6, 3.2, 0.6]
  corridor:    [3.2, -1.0, 18.0, 1.0]    # 2 m wide, along +x, a dead end at x = 18
  door_north:  [8.0, 1.0, 9.0, 1.2]      # 1 m doors in the corridor's walls
  room_north:  [6.0, 1.2, 11.0, 6.0]
  door_south:  [11.0, -1.2, 12.0, -1.0]
  room_south:  [9.0, -6.0, 14.0, -1.2]
landmarks:                               # documentation only
  door_north: [8.5, 1.1]
  door_south: [11.5, -1.1]
