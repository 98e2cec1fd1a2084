# The target, standing 1.2 m in front of the robot (which closes in to about 0.8 m,
# eq. 9's equilibrium), dashes sideways out of view: the
# last observed distance is under 1 m, so the controller must go LOP -> SEARCHING at once.
name: close_loss
map: ../../../maps/lab_corridor.yaml
duration_s: 25.0    # 40.0 until session 20: her walk ends at 9.6 s; at load 15-21 the 40 s run and its report passed the rostest's 60 s limit
robot:
  start: [0.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.2, 0.0], [1.2, 1.9], [-2.0, 1.9]]
    speed_mps: 2.0
    start_delay_s: 7.0    # 5.0 until session 20: under load (INIT at 2.8 s, a people-stale stop) the robot had closed in only 0.28 m and lost her at over 1 m
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
