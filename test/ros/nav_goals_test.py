#!/usr/bin/python3
"""rostest: move_base goals across maps/lab_corridor in the simulator (exact localization)."""
import math
import os
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import MapMetaData, OccupancyGrid, Path
from nav_msgs.srv import GetMap

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nav_common import SimWatcher, goal_msg  # noqa: E402


class NavGoals(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('nav_goals_test')
        cls.sim = SimWatcher()
        cls.plans = []
        cls.costmaps = []
        rospy.Subscriber('/move_base/global_plan', Path, cls.plans.append, queue_size=10)
        rospy.Subscriber('/move_base/costmap', OccupancyGrid, cls.costmaps.append, queue_size=2)
        assert cls.sim.wait_ready(), 'simulator or move_base did not come up'

    def reach(self, x, y, yaw, timeout_s=60.0):
        start = rospy.get_time()
        self.sim.client.send_goal(goal_msg(x, y, yaw))
        client = self.sim.client
        self.assertTrue(client.wait_for_result(rospy.Duration(timeout_s)), 'no result for (%g, %g)' % (x, y))
        end = rospy.get_time()
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        rospy.sleep(0.3)
        tx, ty, tyaw, _ = self.sim.truth
        self.assertLess(math.hypot(tx - x, ty - y), 0.25, 'stopped at (%.2f, %.2f)' % (tx, ty))
        self.assertLess(abs(math.remainder(tyaw - yaw, 2 * math.pi)), 0.25)
        return start, end

    def test_1_map_server_serves_the_map(self):
        grid = rospy.wait_for_message('/map', OccupancyGrid, timeout=10.0)
        meta = rospy.wait_for_message('/map_metadata', MapMetaData, timeout=10.0)
        self.assertEqual((grid.info.width, grid.info.height), (360, 584))   # 18 m x 29.2 m at 0.05 m
        self.assertAlmostEqual(grid.info.origin.position.x, -3.5)
        self.assertEqual((meta.width, meta.height), (360, 584))
        self.assertEqual(grid.header.frame_id, 'map')
        self.assertEqual(set(grid.data), {-1, 0, 100})
        rospy.wait_for_service('static_map', timeout=10.0)
        served = rospy.ServiceProxy('static_map', GetMap)().map
        self.assertEqual(served.data, grid.data)

    def test_2_goals_across_the_lab_and_corridor(self):
        start, end = self.reach(5.7, 0.0, math.pi / 2)      # through the door, turn to the corridor
        commands = self.sim.commands_between(start, end)
        self.assertGreaterEqual(len(commands) / (end - start), 9.5, '/cmd_vel below 10 Hz')
        self.reach(5.7, 8.0, math.pi / 2)
        self.assertTrue(self.plans, 'no ~global_plan')
        last = self.plans[-1].poses[-1].pose.position
        self.assertLess(math.hypot(last.x - 5.7, last.y - 8.0), 0.05)
        self.assertEqual(self.plans[-1].header.frame_id, 'map')
        self.assertEqual(self.sim.collisions, 0)

    def test_3_new_goal_preempts_without_stopping(self):
        client = self.sim.client
        client.send_goal(goal_msg(5.7, 12.5, math.pi / 2))
        rospy.sleep(4.0)
        self.assertGreater(self.sim.commands_between(rospy.get_time() - 0.5, rospy.get_time())[-1][1], 0.2)
        switched = rospy.get_time()
        first = client.gh                                    # the handle of the first goal
        client.send_goal(goal_msg(8.5, 14.2, 0.0))
        rospy.sleep(1.5)
        self.assertEqual(first.get_goal_status(), GoalStatus.PREEMPTED)
        after = self.sim.commands_between(switched, switched + 1.5)
        self.assertGreater(len(after), 10)
        self.assertGreater(min(v for _, v, _ in after), 0.05, 'the robot stopped between the goals')
        self.assertTrue(client.wait_for_result(rospy.Duration(60.0)))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        tx, ty, _, _ = self.sim.truth
        self.assertLess(math.hypot(tx - 8.5, ty - 14.2), 0.25)

    def test_4_bad_goals_abort_with_reasons(self):
        client = self.sim.client
        client.send_goal(goal_msg(50.0, 50.0, 0.0))
        self.assertTrue(client.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(client.get_state(), GoalStatus.ABORTED)
        self.assertIn('goal_outside_map', client.get_goal_status_text())
        client.send_goal(goal_msg(1.5, -2.6, 0.0))          # inside desk_south, 0.7 m from free space
        self.assertTrue(client.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(client.get_state(), GoalStatus.ABORTED)
        self.assertIn('goal_in_obstacle', client.get_goal_status_text())
        self.assertTrue(self.costmaps, 'no ~costmap')
        self.assertEqual(self.sim.collisions, 0)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'nav_goals', NavGoals)
