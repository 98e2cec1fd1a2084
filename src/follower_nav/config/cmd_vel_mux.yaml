# Parameters of nodes/cmd_vel_mux: one owner of the base's velocity command at a time
# (in the spirit of twist_mux). The highest-priority input with a command younger than
# its timeout drives; an engaged lock stops the base and keeps lower priorities off it.
# Order (README "Who drives the base"): safety stop > teleoperation > follower > navigation.
output_topic: /cmd_vel            # -, non-empty: geometry_msgs/Twist to the base
rate_hz: 20.0                     # Hz, (0, 100]: rate of lock stops, owner time-outs and ~active checks
inputs:
  teleop:
    topic: /cmd_vel_mux/teleop    # -, non-empty: a person's override (teleop_twist_keyboard, a joystick)
    priority: 100                 # -, [0, 255]: higher drives first
    timeout_s: 0.5                # s, > 0: the input holds the base this long after its last command
  follower:
    topic: /cmd_vel_mux/follower  # -, non-empty: follower_controller (TRACKING, LOP, SEARCHING; silent when idle)
    priority: 50                  # -, [0, 255]: higher drives first
    timeout_s: 0.25               # s, > 0: the input holds the base this long after its last command (5 cycles)
  navigation:
    topic: /cmd_vel_mux/navigation  # -, non-empty: move_base (the follower's LPP goals and rviz's 2D Nav Goal)
    priority: 10                  # -, [0, 255]: higher drives first
    timeout_s: 0.5                # s, > 0: the input holds the base this long after its last command
locks:
  safety_stop:
    topic: /cmd_vel_mux/stop      # -, non-empty: std_msgs/Bool; true stops the base and holds it at zero
    priority: 255                 # -, [0, 255]: inputs of lower or equal priority are kept off the base
    timeout_s: 0.0                # s, >= 0: an engaged lock not refreshed this long is released (0: held until false)
