#!/usr/bin/python3
"""rostest: input faults on the whole stack (test/ros/fault_stack.launch), the robot following.

test_1: camera, depth, scan, odometry and /tf cut for 0.2 s, 1 s and 5 s each, at speed. A cut
of 1 s or 5 s leaves an input the robot needs stale: the follower must stop (watchdog, STOPPED),
the zero command after its last moving one at the base within one timeout (0.3 s) of the
input's last message (issue 14's goal, the watchdog's budget), the robot standing once it has
braked from its speed at the base's deceleration; 0.2 s is under the timeout (a stop then is
allowed, not required). After each cut the follower must track at speed again by itself.
test_2: bursts of malformed messages on every input (truncated, unknown encoding, 0x0, NaN and
huge depth, NaN scans, odometry, tf and people, an out-of-range target index) and of duplicated
and out-of-order real messages: the target must not be lost (no LOP, LPP or SEARCHING) and the
watchdog must not stop the robot for a scan or odometry burst's input (the real messages keep
coming beside the burst). The inputs' latencies (arrival here minus stamp) are printed after each test.
Both: no node of the stack may die (same process before and after).
Each trial's figures are printed (the rostest log) and kept in the test's output.
"""
import json
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image, LaserScan

from fault_harness import Burster, FaultRig, Recorder, malformed_messages, _transitions

from person_follower.msg import PersonArray

TIMEOUT_S = 0.3                 # config/follower_controller.yaml: people, odom and scan timeouts
BASE_DECEL_MPS2 = 1.5           # the simulated base (scenario default max_linear_accel_mps2)
PHYSICS_STEP_S = 0.02           # the simulator's clock step
# a burst's last word -> the watchdog's name of the input it lands on (scans and odometry)
BURST_INPUT = {'scan': 'scan', 'odom': 'pose', 'odometry': 'pose'}


class FaultInputsTest(unittest.TestCase):
    rig = None

    @classmethod
    def setUpClass(cls):
        rospy.init_node('fault_inputs_test')
        cls.rig = FaultRig()

    def report(self, what):
        print('FAULT %s' % json.dumps(what), flush=True)

    def test_1_dropouts(self):
        rig = self.rig
        failures = []
        rig.wait_moving()               # the whole stack up
        for duration_s in (1.0, 5.0, 0.2):
            for name in ('camera', 'depth', 'scan', 'odom', 'tf'):
                before = rig.node_pids()
                rig.wait_moving()
                trial = rig.dropout(name, duration_s)
                self.report(trial.summary())
                if duration_s >= 1.0:
                    if not any(s.startswith('STOPPED (inputs failed') for s in trial.states):
                        failures.append('%s: no watchdog stop (%s)' % (trial.fault, trial.states))
                    if trial.zero_cmd_s is None or trial.zero_cmd_latency_s > TIMEOUT_S + 1e-9:
                        failures.append('%s: zero command %s s after the input\'s last message (last moving %.2f s)'
                                        % (trial.fault, trial.zero_cmd_latency_s, trial.cmd_latency_s))
                    braking_s = trial.braking_from_mps / BASE_DECEL_MPS2
                    if trial.standing_s is None or \
                            trial.standing_latency_s > trial.cmd_latency_s + braking_s + 2 * PHYSICS_STEP_S:
                        failures.append('%s: standing %s s after the last message, moving command at %.2f s'
                                        % (trial.fault, trial.standing_latency_s, trial.cmd_latency_s))
                rig.wait_moving(after_s=trial.end_s)     # at speed again after the cut, by itself
                died = rig.restarted(before)
                if died:
                    failures.append('%s: restarted %s' % (trial.fault, died))
        self.report({'latency': rig.latency_summary()})
        self.assertEqual(failures, [], '\n'.join(failures))

    def test_2_bursts(self):
        rig, burster = self.rig, Burster()
        recorders = {'scan': Recorder('/scan', LaserScan), 'odom': Recorder('/odom', Odometry),
                     'people': Recorder('/target_identifier/people', PersonArray),
                     'camera': Recorder('/camera/rgb/image_raw', Image, keep=5)}
        outputs = {'scan': '/faulty/scan', 'odom': '/faulty/odom', 'people': '/target_identifier/people',
                   'camera': '/camera/rgb/image_raw'}
        bursts = [(kind, lambda t=topic, k=typ, m=msgs: burster.burst(t, k, m))
                  for kind, (topic, typ, msgs) in malformed_messages().items()]
        for name in ('scan', 'odom', 'people', 'camera'):
            for order in ('duplicated', 'reversed'):
                bursts.append(('%s %s' % (order, name),
                               lambda n=name, o=order: recorders[n].replay(burster, outputs[n], o)))
        burster.prepare([(topic, typ) for topic, typ, _ in malformed_messages().values()])
        failures = []
        rig.wait_moving()
        for kind, burst in bursts:
            before = rig.node_pids()
            rig.wait_moving()
            start_s = rospy.get_time()
            burst()
            rig.sleep(1.0)
            states = _transitions(rig.states.between(start_s - 0.5, rospy.get_time()))
            died = rig.restarted(before)
            self.report({'burst': kind, 'states': states, 'restarted': died})
            lost = [s for s in states if s.split(' ')[0] in ('LOP', 'LPP', 'SEARCHING')]
            if lost:
                failures.append('%s: the target was lost: %s' % (kind, lost))
                self.report({'burst': kind, 'trace': rig.people_trace(start_s - 1.0, rospy.get_time())})
            # The real scans and odometry keep coming beside a burst of them: the controller ages
            # them by their stamps, newest first, so their input must not go stale. (A people stop
            # during a burst is reported, not failed: on a loaded machine the vision pipeline can
            # fall 0.2 s behind, burst or not; the latencies are printed below.)
            own = BURST_INPUT.get(kind.split(' ')[-1])
            stops = [s for s in states if own and s.startswith('STOPPED (inputs failed: %s stale' % own)]
            if stops:
                failures.append('%s: watchdog stop: %s' % (kind, stops))
            if died:
                failures.append('%s: restarted %s' % (kind, died))
        self.report({'latency': rig.latency_summary()})
        self.assertEqual(failures, [], '\n'.join(failures))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'fault_inputs', FaultInputsTest)
