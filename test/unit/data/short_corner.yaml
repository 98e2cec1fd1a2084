# A short corner for fast evaluation tests: out of the room, left into the stem... of the T-junction map.
name: short_corner
map: ../../../maps/t_junction.yaml
duration_s: 14.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [5.0, 0.0]]
    speed_mps: 0.6
    start_delay_s: 1.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [4.0, 0.0]
  radius_m: 1.5
