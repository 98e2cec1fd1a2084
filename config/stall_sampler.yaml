# The stall sampler (src/person_follower/diagnostics/stall_sampler.py; issue 14 item 3): a thread that
# records each of its wake-ups much later than due, with the cause (CPU, GIL or GC) and every thread's
# stack. Off unless a launch file loads this file into a node's namespace (nodes/person_detector has
# the hook) and sets stall_sampler/enabled true, as test/ros/fault_stack.launch's stall_sampler:=... does.
stall_sampler:
  enabled: false          # -, {true, false}: start the sampler thread
  period_s: 0.01          # s, [0.001, 0.1]: how long it sleeps between checks
  late_s: 0.1             # s, [0.005, 5]: a wake-up this much later than due is a stall (must exceed period_s)
  timeline_period_s: 0.1  # s, [0, 10]: a row of every thread's CPU and run-queue time this often (0: none)
  stack_depth: 6          # -, [1, 50]: innermost frames kept of each thread's stack in a stall's record
  output_path: ''         # -, any: file the records are appended to as JSON lines ('': only a summary in the log every 30 s)
