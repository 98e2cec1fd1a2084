# An office wing unlike the paper's lab: an entry room, a corridor east, a corner north
# with a side room's door just past it, a branch east off the north corridor (a
# T-junction) and the corridor turning east again at its top. Free-space rectangles
# [x_min, y_min, x_max, y_max] in metres; tools/generate_lab_map.py draws the walls.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-4.0, -3.5, 25.0, 16.0]
free:
  entry:      [-3.0, -2.5, 3.0, 2.5]    # the robot starts here
  door_entry: [3.0, -0.6, 3.2, 0.6]
  corr_east:  [3.2, -1.0, 13.0, 1.0]    # 2 m wide, along +x
  corr_north: [13.0, -1.0, 15.0, 13.0]  # 2 m wide, along +y; corner 1 at (14, 0)
  door_a:     [12.8, 1.4, 13.0, 2.4]    # 1 m door on its west wall, 1.9 m past corner 1
  room_a:     [8.0, 1.3, 12.8, 6.5]     # the side room
  branch_e:   [15.0, 5.0, 22.0, 7.0]    # a branch east: T-junction at (14, 6)
  corr_top:   [15.0, 11.0, 24.0, 13.0]  # the north corridor turns east at its top: corner 2 at (14, 12)
occupied:
  desk_a:     [8.5, 5.2, 11.0, 6.0]
landmarks:                              # documentation only
  corner_1: [14.0, 0.0]
  door_a: [12.9, 1.9]
  junction: [14.0, 6.0]
  corner_2: [14.0, 12.0]
