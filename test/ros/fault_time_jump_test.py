#!/usr/bin/python3
"""rostest: the stack's clock jumps back, as when a bag is played again
(test/ros/fault_stack.launch shift:=true: the stack's /clock and the stamps of all its inputs
go back together by 20 s, twice, while the simulated robot and people go on).

After each jump: the follower stops (STOPPED, 'clock jumped back', a zero command to the base;
the robot need not stand still, since the inputs of the new timeline come at once), no node
of the stack dies (timers with reset, tf buffers cleared, inputs from before the jump treated
as stale), and the follower tracks at speed again by itself. Figures printed (FAULT {...}).
"""
import json
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Float64

from fault_harness import FaultRig, Trial

JUMP_S = 20.0


class FaultTimeJumpTest(unittest.TestCase):
    def test_clock_jumps_back_twice(self):
        rospy.init_node('fault_time_jump_test')
        rig = FaultRig()
        offset_pub = rospy.Publisher('/fault/time_offset', Float64, queue_size=1, latch=True)
        failures = []
        # The relay's offset at start: the stack's clock ahead of the simulator's by
        # both jumps and a margin (fault_time_jump.test), so the jumps come without waiting.
        offset = -float(rospy.get_param('/time_shift/start_ahead_s', 0.0))
        for _ in range(2):
            rig.wait_moving()
            while rospy.get_time() < offset + JUMP_S + 5.0:     # the shifted clock stays positive
                time.sleep(0.1)
            before = rig.node_pids()
            rig.wait_moving()
            speed = rig.robot_speed()[0]
            start_s = rospy.get_time()
            offset += JUMP_S
            offset_pub.publish(Float64(offset))
            rig.sleep(3.0)
            trial = rig.analyse(Trial('clock back %.0f s' % JUMP_S, start_s, rospy.get_time(), speed, start_s))
            try:
                rig.wait_moving(limit_s=180.0, after_s=trial.end_s)
                resumed = True
            except AssertionError as exc:
                resumed = False
                failures.append('%s: the follower did not resume: %s' % (trial.fault, exc))
            died = rig.restarted(before)
            trial.extra.update({'resumed': resumed, 'restarted': died})
            if not any('clock jumped back' in s for s in trial.states):
                failures.append('%s: no stop for the jump (%s)' % (trial.fault, trial.states))
            zero = [t for t, (v, w) in rig.cmd.between(start_s, trial.end_s) if v == 0.0 and w == 0.0]
            trial.extra['to_zero_cmd_s'] = round(zero[0] - start_s, 3) if zero else None
            if not zero:
                failures.append('%s: no zero command reached the base' % trial.fault)
            if died:
                failures.append('%s: restarted %s' % (trial.fault, died))
            print('FAULT %s' % json.dumps(trial.summary()), flush=True)
        self.assertEqual(failures, [], '\n'.join(failures))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'fault_time_jump', FaultTimeJumpTest)
