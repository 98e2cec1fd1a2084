#!/usr/bin/python3
"""rostest: a 2D Nav Goal drives the robot while the follower is idle; one owner of /cmd_vel."""
import math
import os
import sys
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist
from std_msgs.msg import Bool, String

from person_follower.msg import FollowerState

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nav_common import SimWatcher  # noqa: E402

GOAL = (5.7, 2.0, math.pi / 2)        # through the lab door and up the corridor, 6.5 m away


class NavRvizGoal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('nav_rviz_goal_test')
        cls.sim = SimWatcher()
        cls.states = set()
        cls.owners = []
        rospy.Subscriber('/follower_controller/state', FollowerState,
                         lambda m: cls.states.add(m.state_name), queue_size=50)
        rospy.Subscriber('/cmd_vel_mux/active', String, lambda m: cls.owners.append((rospy.get_time(), m.data)),
                         queue_size=20)
        cls.goal_pub = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1, latch=True)
        cls.teleop_pub = rospy.Publisher('/cmd_vel_mux/teleop', Twist, queue_size=1)
        cls.stop_pub = rospy.Publisher('/cmd_vel_mux/stop', Bool, queue_size=1, latch=True)
        assert cls.sim.wait_ready(60.0), 'simulator or move_base did not come up'
        rospy.wait_for_message('/amcl_pose', PoseWithCovarianceStamped, timeout=60.0)   # localizer up
        deadline = rospy.get_time() + 20.0
        while 'INIT' not in cls.states and rospy.get_time() < deadline:
            rospy.sleep(0.1)
        rospy.sleep(2.0)

    def speed(self):
        with self.sim.lock:
            return [abs(v) for t, v, _ in self.sim.commands[-3:]]

    def test_goal_reached_while_idle_with_one_owner_of_cmd_vel(self):
        self.assertEqual(self.states, {'INIT'})
        publishers = dict(rosgraph.Master('/nav_rviz_goal_test').getSystemState()[0])
        self.assertEqual(publishers.get('/cmd_vel'), ['/cmd_vel_mux'])

        goal = PoseStamped()
        goal.header.frame_id = 'map'
        goal.header.stamp = rospy.Time.now()
        goal.pose.position.x, goal.pose.position.y = GOAL[:2]
        goal.pose.orientation.z, goal.pose.orientation.w = math.sin(GOAL[2] / 2), math.cos(GOAL[2] / 2)
        start_s = rospy.get_time()
        self.goal_pub.publish(goal)

        # Driving: navigation holds the base and /cmd_vel carries its commands alone.
        x0, y0 = self.sim.truth[:2]
        while math.hypot(self.sim.truth[0] - x0, self.sim.truth[1] - y0) < 0.2:
            self.assertLess(rospy.get_time() - start_s, 10.0, 'the robot did not start moving')
            rospy.sleep(0.1)
        moving_s = rospy.get_time()
        rospy.sleep(2.0)
        self.assertEqual(self.owners[-1][1], 'navigation', self.owners)
        moving = self.sim.commands_between(moving_s, rospy.get_time())
        self.assertGreaterEqual(len(moving), 8, 'too few commands to judge (move_base at 10 Hz)')
        zeros = [c for c in moving if c[1] == 0.0 and c[2] == 0.0]
        self.assertLess(len(zeros), 0.05 * len(moving), 'zero commands interleaved: %d of %d' % (
            len(zeros), len(moving)))

        # A person's override: teleoperation's zero command holds the base, navigation's are dropped.
        override_s = rospy.get_time()
        while rospy.get_time() < override_s + 1.5:
            self.teleop_pub.publish(Twist())
            rospy.sleep(0.05)
        during = self.sim.commands_between(override_s + 0.3, rospy.get_time())
        self.assertTrue(during and all(c[1] == 0.0 and c[2] == 0.0 for c in during), during[-5:])
        self.assertIn('teleop', [o for _, o in self.owners])

        # The safety stop: zero at once and held, whatever navigation sends, until released.
        self.stop_pub.publish(Bool(True))
        rospy.sleep(1.5)
        stopped_s = rospy.get_time()
        held = self.sim.commands_between(stopped_s - 1.0, stopped_s)
        self.assertTrue(held and all(c[1] == 0.0 and c[2] == 0.0 for c in held))
        self.assertEqual(self.owners[-1][1], 'safety_stop')
        self.stop_pub.publish(Bool(False))

        # Navigation resumes and arrives; the follower stayed idle all along.
        deadline = rospy.get_time() + 60.0
        arrived = False
        while rospy.get_time() < deadline and not arrived:
            rospy.sleep(0.2)
            x, y, yaw, _ = self.sim.truth
            arrived = math.hypot(x - GOAL[0], y - GOAL[1]) < 0.35 and self.owners[-1][1] == ''
        x, y, yaw, _ = self.sim.truth
        self.assertTrue(arrived, 'robot at (%.2f, %.2f), owners %s' % (x, y, self.owners[-4:]))
        self.assertLess(abs(math.remainder(yaw - GOAL[2], 2 * math.pi)), 0.35)
        self.assertEqual(self.states, {'INIT'})
        self.assertEqual(self.sim.collisions, 0)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'nav_rviz_goal_test', NavRvizGoal)
