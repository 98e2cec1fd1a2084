#!/usr/bin/python3
"""rostest: kill -9 of each node of the stack in turn while the robot follows at speed
(test/ros/fault_stack.launch with the particle-filter localizer).

For each of person_detector, target_identifier, trajectory_predictor, move_base,
follower_controller, localizer and cmd_vel_mux: the node is killed with SIGKILL; it must be
started again by roslaunch (respawn) and the follower must track at speed again by itself,
with no other node of the stack restarted (nothing else crashed). Where the robot needs the
killed node while tracking, it must stop:
- the detector or the identifier: people stop; the zero command after the last moving one at
  the base within one timeout (0.3 s) of the last people message, as for a stopped input;
- the controller: its commands stop; cmd_vel_mux gives zero once its follower input times out;
- the localizer: map -> odom stops; the people (located through it) and the pose go stale;
- cmd_vel_mux: nothing reaches the base, which stops on its own command timeout.
The predictor and move_base are not needed while tracking: the robot may drive on.
Each trial's figures are printed (FAULT {...}).
"""
import json
import unittest

import rospy
import rostest

from fault_harness import FaultRig

TIMEOUT_S = 0.3                 # config/follower_controller.yaml: people, odom and scan timeouts
CONTROL_PERIOD_S = 0.05         # 20 Hz controller and cmd_vel_mux
PHYSICS_STEP_S = 0.02
BASE_DECEL_MPS2 = 1.5
MUX_FOLLOWER_TIMEOUT_S = 0.25   # config/cmd_vel_mux.yaml inputs/follower/timeout_s
BASE_CMD_TIMEOUT_S = 0.5        # config/simulator.yaml cmd_vel_timeout_s
KILLS = [  # node, the input that stops for the robot ('people', None = the kill itself), stop needed
    ('/person_detector', 'people', True),
    ('/target_identifier', 'people', True),
    ('/trajectory_predictor', None, False),
    ('/move_base', None, False),
    ('/follower_controller', None, True),
    ('/localizer', None, True),
    ('/cmd_vel_mux', None, True),
]


class FaultKillsTest(unittest.TestCase):
    def test_kill_each_node(self):
        rospy.init_node('fault_kills_test')
        rig = FaultRig()
        failures = []
        rig.wait_moving()               # the whole stack up
        after = rig.node_pids()
        for node, input_name, stop_needed in KILLS:
            before = after              # looked up before the wait: the kill follows it at once
            rig.wait_moving()
            trial = rig.kill(node, input_name=input_name, pids=before)
            try:
                rig.wait_moving(limit_s=180.0, after_s=trial.end_s)
                resumed = True
            except AssertionError as exc:
                resumed = False
                failures.append('%s: the follower did not resume: %s' % (trial.fault, exc))
            others = rig.restarted({n: pid for n, pid in before.items() if n != node})
            after = rig.node_pids()
            trial.extra.update({'resumed': resumed, 'others_restarted': others})
            print('FAULT %s' % json.dumps(trial.summary()), flush=True)
            if not trial.extra['respawned']:
                failures.append('%s: not started again' % trial.fault)
            if others:
                failures.append('%s: other nodes restarted: %s' % (trial.fault, others))
            if not stop_needed:
                continue
            braking_s = trial.braking_from_mps / BASE_DECEL_MPS2
            if node in ('/person_detector', '/target_identifier'):
                if trial.zero_cmd_s is None or trial.zero_cmd_latency_s > TIMEOUT_S + 1e-9:
                    failures.append('%s: zero command %s s after the last people message'
                                    % (trial.fault, trial.zero_cmd_latency_s))
                cmd_bound_s = None      # the zero command's bound above
                stand_bound_s = trial.cmd_latency_s + braking_s + 2 * PHYSICS_STEP_S
            elif node == '/follower_controller':
                cmd_bound_s = 0.0
                stand_bound_s = MUX_FOLLOWER_TIMEOUT_S + CONTROL_PERIOD_S + braking_s + 2 * PHYSICS_STEP_S
            elif node == '/cmd_vel_mux':
                cmd_bound_s = None      # nothing reaches the base until the new mux passes the follower on
                stand_bound_s = BASE_CMD_TIMEOUT_S + braking_s + 2 * PHYSICS_STEP_S
            else:
                cmd_bound_s = stand_bound_s = None      # the localizer: a stop is required, reported
            if trial.standing_s is None:
                failures.append('%s: the robot never stood (%s)' % (trial.fault, trial.states))
                continue
            if cmd_bound_s is not None and trial.cmd_latency_s > cmd_bound_s + 1e-9:
                failures.append('%s: moving command %.2f s after the reference' % (trial.fault, trial.cmd_latency_s))
            if stand_bound_s is not None and trial.standing_latency_s > stand_bound_s + 1e-9:
                failures.append('%s: standing after %.2f s > %.2f s'
                                % (trial.fault, trial.standing_latency_s, stand_bound_s))
        self.assertEqual(failures, [], '\n'.join(failures))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'fault_kills', FaultKillsTest)
