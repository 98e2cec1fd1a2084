#!/usr/bin/python3
"""follower_nav's rostest (nav_arrive.test): a move_base goal through actionlib reaches the goal.

The robot (kinematic_base.py) starts at (1.5, 1.0) facing +x; the goal (5.5, 1.0) is behind a wall
that runs from the room's south side up to y 3 m, so move_base must plan round it. The test waits for
the action server, sends the goal with SimpleActionClient, and requires SUCCEEDED within 45 s of
sim time with the robot's true position within move_base's xy_goal_tolerance_m (+ 0.05 m) of it and
the localizer's map -> base_link within 0.15 m of the truth."""
import math
import threading
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry

PKG = 'follower_nav'


class NavArrive(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.truth = None
        rospy.Subscriber('/kinematic_base/truth', Odometry, self.on_truth, queue_size=20)
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)

    def on_truth(self, msg):
        p = msg.pose.pose.position
        with self.lock:
            self.truth = (p.x, p.y)

    def test_goal_round_the_wall_is_reached(self):
        client = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)), 'no move_base action server')
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while not rospy.is_shutdown() and rospy.Time.now() < deadline and not self.tf_buffer.can_transform(
                'map', 'base_link', rospy.Time(0)):
            rospy.sleep(0.1)
        self.assertTrue(self.tf_buffer.can_transform('map', 'base_link', rospy.Time(0)), 'no map -> base_link')
        gx, gy = rospy.get_param('~goal')
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = 'map'
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = gx, gy
        goal.target_pose.pose.orientation.w = 1.0
        sent_s = rospy.get_time()
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(45.0)), 'no result within 45 s of sim time')
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        took_s = rospy.get_time() - sent_s
        with self.lock:
            x, y = self.truth
        tolerance = rospy.get_param('/move_base/local_planner/xy_goal_tolerance_m')
        error = math.hypot(x - gx, y - gy)
        rospy.loginfo('nav_arrive: reached (%.2f, %.2f), %.3f m from the goal, in %.1f s', x, y, error, took_s)
        self.assertLessEqual(error, tolerance + 0.05)
        estimate = self.tf_buffer.lookup_transform('map', 'base_link', rospy.Time(0)).transform.translation
        self.assertLess(math.hypot(estimate.x - x, estimate.y - y), 0.15, 'the localizer is off')


if __name__ == '__main__':
    rospy.init_node('nav_arrive_test')
    rostest.rosrun(PKG, 'nav_arrive', NavArrive)
