# follower_nav rostest: the robot drives up the corridor while a person steps out of
# the lab door into its way and stands there, 0.4 m west of the corridor's axis.
name: nav_person_steps_in
description: A person steps into the corridor in front of the robot (test/ros/nav_avoid.test)
map: ../../../maps/lab_corridor.yaml
duration_s: 600.0
robot:
  start: [5.7, -6.0, 90.0]
people:
  - id: stepper
    path: [[3.6, 0.0], [5.3, 0.0]]
    speed_mps: 0.7
    wait_for_robot_m: 4.5      # starts walking once the robot is this close
