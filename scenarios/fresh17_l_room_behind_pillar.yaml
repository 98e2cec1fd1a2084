# Confirmation scenario (pred, session 17, written while the one-visibility change was developed on other
# scenarios; no episode ran on it before that change was frozen): a natural walker goes up the L-shaped
# room's north leg, turns east into its east leg and stops 0.8 m past the pillar's far face, hidden behind it
# from the room's corner; the east leg goes on into an exit corridor.
name: fresh17_l_room_behind_pillar
description: Up an L-shaped room, round its corner, the target stops behind a pillar (confirmation)
map: ../maps/fresh17_l_room_pillar.yaml
duration_s: 60.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [7.5, 0.0], [8.0, 6.0], [12.0, 7.3], [14.0, 7.3], [14.3, 6.0]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [14.3, 6.0]
  radius_m: 1.2
