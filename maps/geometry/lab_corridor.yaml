# The paper's test environment (Algabri & Choi 2021, Section 4.1, Figures 8 and 10),
# as free-space rectangles [x_min, y_min, x_max, y_max] in metres. Walls of
# wall_thickness_m are drawn around all free space; the rest of the grid is unknown.
# tools/generate_lab_map.py turns this into lab_corridor.pgm + lab_corridor.yaml.
resolution: 0.05
wall_thickness_m: 0.2
bounds: [-3.5, -13.0, 14.5, 16.2]     # map extent; origin is its lower-left corner
free:
  lab:        [-2.5, -3.0, 4.5, 3.0]    # Helper Lab: the target starts at S = (1.0, 0.0)
  door:       [4.5, -0.6, 4.7, 0.6]     # 1.2 m door in the lab's east wall (Corner 1 is just past it)
  corridor:   [4.7, -12.0, 6.7, 15.2]   # 2 m wide corridor along +y
  corridor_2: [4.7, 13.2, 13.5, 15.2]   # along +x; its far wall is parallel to x at y = 15.2
occupied:
  desk_south: [0.0, -3.0, 3.0, -2.2]
  desk_north: [-1.5, 2.3, 1.5, 3.0]
  cabinet:    [-2.5, -3.0, -1.8, -1.5]
landmarks:                              # documentation only
  start_S: [1.0, 0.0]
  corner_1: [5.7, 0.0]
  corner_2: [5.7, 14.2]
  elevator_E: [11.5, 14.2]
