#!/usr/bin/python3
"""rostest: follower_controller alone. The test node plays the rest of the robot: it integrates
/cmd_vel into /odom and tf (map -> odom -> base_link), publishes a free /scan and PersonArray
frames, serves a fake /test/predict and a fake /test/move_base action (goal succeeds after 1 s).

The sequence (one controller, so the tests run in order): TRACKING with the eq. 9 signs, loss
-> LOP driving forward, LOP reached -> LPP with the predicted goal sent to move_base and no
/cmd_vel from the controller, goal reached -> SEARCHING, re-identified -> TRACKING, people
stop arriving -> zero velocity within 0.5 s and STOPPED; tf stops -> STOPPED ('no pose').
While tracking, a dynamic_reconfigure call changes eq. 9's turn gain live (and an invalid one is refused).
"""
import math
import threading
import unittest

import actionlib
import dynamic_reconfigure.client
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from follower_nav.ros_msgs import yaw_to_quaternion
from person_follower.msg import FollowerState, Person, PersonArray
from person_follower.srv import PredictTrajectory, PredictTrajectoryResponse

PREDICTED_GOAL = (6.0, 2.0)


class FakeRobot:
    """Diff-drive integration of /cmd_vel at 50 Hz, published as /odom and tf."""

    def __init__(self):
        self.x = self.y = self.yaw = 0.0
        self.v = self.w = 0.0
        self.publish_tf = True
        self.lock = threading.Lock()
        self.tf = tf2_ros.TransformBroadcaster()
        static = tf2_ros.StaticTransformBroadcaster()
        static.sendTransform([self.transform('map', 'odom', 0, 0, 0),
                              self.transform('base_link', 'laser', 0, 0, 0)])
        self.odom_pub = rospy.Publisher('/odom', Odometry, queue_size=5)
        self.scan_pub = rospy.Publisher('/scan', LaserScan, queue_size=5)
        rospy.Subscriber('/cmd_vel', Twist, self.on_cmd)
        self.last_s = rospy.get_time()
        rospy.Timer(rospy.Duration(0.02), self.step)
        rospy.Timer(rospy.Duration(0.1), self.publish_scan)

    @staticmethod
    def transform(parent, child, x, y, yaw):
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id, t.child_frame_id = parent, child
        t.transform.translation.x, t.transform.translation.y = x, y
        t.transform.rotation = yaw_to_quaternion(yaw)
        return t

    def on_cmd(self, msg):
        with self.lock:
            self.v, self.w = msg.linear.x, msg.angular.z

    def step(self, _):
        now = rospy.get_time()
        with self.lock:
            dt = now - self.last_s
            self.last_s = now
            self.x += self.v * math.cos(self.yaw) * dt
            self.y += self.v * math.sin(self.yaw) * dt
            self.yaw += self.w * dt
            x, y, yaw = self.x, self.y, self.yaw
        if self.publish_tf:
            self.tf.sendTransform(self.transform('odom', 'base_link', x, y, yaw))
        odom = Odometry()
        odom.header.stamp = rospy.Time.now()
        odom.header.frame_id, odom.child_frame_id = 'odom', 'base_link'
        odom.pose.pose.position.x, odom.pose.pose.position.y = x, y
        self.odom_pub.publish(odom)

    def publish_scan(self, _):
        scan = LaserScan()
        scan.header.stamp = rospy.Time.now()
        scan.header.frame_id = 'laser'
        scan.angle_min, scan.angle_increment = -math.pi, 2 * math.pi / 360
        scan.angle_max = math.pi - scan.angle_increment
        scan.range_min, scan.range_max = 0.1, 10.0
        scan.ranges = [8.0] * 360
        self.scan_pub.publish(scan)


class FollowerControllerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('follower_controller_test')
        cls.robot = FakeRobot()
        cls.mode = 'silent'          # 'left', 'right', 'centre', 'none' (no target) or 'silent' (no messages)
        cls.people_pub = rospy.Publisher('/test/people', PersonArray, queue_size=5)
        cls.last_people_s = None
        cls.states, cls.cmds, cls.goals = [], [], []
        rospy.Subscriber('/follower_controller/state', FollowerState, lambda m: cls.states.append(m))
        rospy.Subscriber('/cmd_vel', Twist, lambda m: cls.cmds.append((rospy.get_time(), m)))
        rospy.Service('/test/predict', PredictTrajectory, cls.predict)
        cls.move_base = actionlib.SimpleActionServer('/test/move_base', MoveBaseAction, cls.execute, False)
        cls.move_base.start()
        rospy.Timer(rospy.Duration(0.1), cls.publish_people)

    @classmethod
    def predict(cls, _request):
        response = PredictTrajectoryResponse()
        response.success, response.confidence = True, 0.9
        for pose in (response.goal, response.last_predicted_position):
            pose.header.frame_id = 'map'
            pose.pose.position.x, pose.pose.position.y = PREDICTED_GOAL
            pose.pose.orientation.w = 1.0
        return response

    @classmethod
    def execute(cls, goal):
        cls.goals.append(goal.target_pose)
        end = rospy.get_time() + 1.0
        while rospy.get_time() < end:
            if cls.move_base.is_preempt_requested():
                cls.move_base.set_preempted()
                return
            rospy.sleep(0.05)
        cls.move_base.set_succeeded(MoveBaseResult(), 'arrived')

    @classmethod
    def publish_people(cls, _):
        if cls.mode == 'silent':
            return
        msg = PersonArray()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = 'map'
        msg.image_width, msg.image_height = 640, 480
        msg.target_index = -1
        if cls.mode != 'none':
            person = Person()
            person.center_u = {'left': 150.0, 'right': 490.0, 'centre': 320.0}[cls.mode]
            person.box_area_px = 60000.0             # < 0.5 * 640 * 480 = 153600: forward
            person.is_target = person.has_position = True
            with cls.robot.lock:                     # always 3 m ahead of the robot
                person.position.x = cls.robot.x + 3.0 * math.cos(cls.robot.yaw)
                person.position.y = cls.robot.y + 3.0 * math.sin(cls.robot.yaw)
            person.distance_m = 3.0
            msg.people, msg.target_index = [person], 0
        cls.people_pub.publish(msg)
        cls.last_people_s = rospy.get_time()

    def wait_for_state(self, name, timeout_s, since_s=None):
        """The first ~state message in `name` stamped after since_s (default: now)."""
        since_s = rospy.get_time() if since_s is None else since_s
        end = rospy.get_time() + timeout_s
        while rospy.get_time() < end and not rospy.is_shutdown():
            matches = [m for m in self.states if m.state_name == name and m.header.stamp.to_sec() >= since_s]
            if matches:
                return matches[0]
            rospy.sleep(0.05)
        self.fail('no %s within %.0f s; states: %s' % (name, timeout_s,
                                                       [(m.state_name, m.reason) for m in self.states[-5:]]))

    def cmds_since(self, start_s):
        return [m for t, m in self.cmds if t >= start_s]

    def recent(self, window_s=0.3):
        return self.cmds_since(rospy.get_time() - window_s)

    def settle(self, condition, limit_s):
        """Until condition() holds, for at most limit_s (the fixed wait this replaces): the check after it
        is the same, asked as soon as it can pass instead of at the end of the wait."""
        end = rospy.get_time() + limit_s
        while rospy.get_time() < end and not rospy.is_shutdown() and not condition():
            rospy.sleep(0.05)

    def test_1_tracking_turns_towards_the_target(self):
        type(self).mode = 'left'
        state = self.wait_for_state('TRACKING', 15.0, since_s=0.0)
        self.assertEqual(state.reason, 'target identified')
        self.settle(lambda: self.recent() and all(m.angular.z > 0.0 and m.linear.x > 0.0 for m in self.recent()), 1.0)
        recent = self.cmds_since(rospy.get_time() - 0.3)
        self.assertTrue(recent)
        # c_u = 150 < 320: target on the image's left, turn left (REP 103: w > 0); a < 0.5 A: forward.
        self.assertTrue(all(m.angular.z > 0.0 and m.linear.x > 0.0 for m in recent), recent[-1])
        type(self).mode = 'right'
        self.settle(lambda: self.recent() and all(m.angular.z < 0.0 for m in self.recent()), 1.0)
        recent = self.cmds_since(rospy.get_time() - 0.3)
        self.assertTrue(all(m.angular.z < 0.0 for m in recent), recent[-1])
        self.assertTrue(all(m.linear.x <= 0.6 + 1e-9 and abs(m.angular.z) <= 1.0 + 1e-9
                            for m in self.cmds_since(0)))
        type(self).mode = 'centre'
        rospy.sleep(0.5)

    def test_1b_reconfigure_changes_the_turn_gain_live(self):
        client = dynamic_reconfigure.client.Client('/follower_controller', timeout=10.0)
        type(self).mode = 'left'

        def recent_w():
            recent = self.cmds_since(rospy.get_time() - 0.3)
            self.assertTrue(recent)
            return sum(m.angular.z for m in recent) / len(recent)

        def settled_at(w):
            recent = self.recent()
            return bool(recent) and abs(sum(m.angular.z for m in recent) / len(recent) - w) < 0.02
        # eq. 9 with c_u = 150: w = k_tw * 170^2 = 0.748 rad/s (k_tw = 258.8e-7).
        self.settle(lambda: settled_at(258.8e-7 * 170 ** 2), 1.0)
        self.assertAlmostEqual(recent_w(), 258.8e-7 * 170 ** 2, delta=0.02)
        self.assertAlmostEqual(client.update_configuration({'k_tw': 1.0e-5})['k_tw'], 1.0e-5)
        self.settle(lambda: settled_at(1.0e-5 * 170 ** 2), 1.0)
        self.assertAlmostEqual(recent_w(), 1.0e-5 * 170 ** 2, delta=0.02)      # 0.289 rad/s
        # A change the start-up checks refuse (slow_distance_m must stay > stop_distance_m) is not taken.
        self.assertEqual(client.update_configuration({'slow_distance_m': 0.4})['slow_distance_m'], 1.0)
        self.assertEqual(self.wait_for_state('TRACKING', 1.0).state_name, 'TRACKING')
        client.update_configuration({'k_tw': 258.8e-7})
        self.settle(lambda: settled_at(258.8e-7 * 170 ** 2), 1.0)
        self.assertAlmostEqual(recent_w(), 258.8e-7 * 170 ** 2, delta=0.02)
        type(self).mode = 'centre'
        rospy.sleep(0.5)

    def test_2_loss_goes_to_the_lop(self):
        type(self).mode = 'none'
        start_s = rospy.get_time()
        state = self.wait_for_state('LOP', 2.0, since_s=start_s)
        self.assertLess(rospy.get_time() - start_s, 1.0)
        self.assertIn('target not seen', state.reason)
        self.assertTrue(state.has_last_observed)
        self.settle(lambda: self.recent(0.2) and self.recent(0.2)[-1].linear.x > 0.0, 0.5)
        self.assertTrue(self.cmds_since(rospy.get_time() - 0.2)[-1].linear.x > 0.0)

    def test_3_lop_reached_then_lpp_through_move_base_then_searching(self):
        start_s = rospy.get_time()
        state = self.wait_for_state('LPP', 20.0, since_s=0.0)
        self.assertIn('LOP reached', state.reason)
        self.assertIn('LPP (6.00, 2.00)', state.reason)
        rospy.sleep(0.3)
        self.assertTrue(self.goals)
        goal = self.goals[-1]
        self.assertEqual(goal.header.frame_id, 'map')
        self.assertAlmostEqual(goal.pose.position.x, PREDICTED_GOAL[0])
        self.assertAlmostEqual(goal.pose.position.y, PREDICTED_GOAL[1])
        # While move_base has the goal, the controller leaves /cmd_vel to it.
        self.assertEqual(self.cmds_since(rospy.get_time() - 0.3), [])
        state = self.wait_for_state('SEARCHING', 5.0, since_s=start_s)
        self.assertTrue(state.reason.startswith('goal reached'), state.reason)
        self.settle(lambda: self.recent() and all(m.linear.x == 0.0 and m.angular.z != 0.0 for m in self.recent()), 1.0)
        self.assertTrue(all(m.linear.x == 0.0 and m.angular.z != 0.0
                            for m in self.cmds_since(rospy.get_time() - 0.3)))

    def test_4_reidentified_returns_to_tracking(self):
        start_s = rospy.get_time()
        type(self).mode = 'centre'
        state = self.wait_for_state('TRACKING', 2.0, since_s=start_s)
        self.assertEqual(state.reason, 'target re-identified in SEARCHING')

    def test_5_stops_within_half_a_second_when_people_stop(self):
        self.settle(lambda: self.recent(0.2) and self.recent(0.2)[-1].linear.x > 0.0, 1.0)
        self.assertGreater(self.cmds_since(rospy.get_time() - 0.2)[-1].linear.x, 0.0)
        type(self).mode = 'silent'
        silent_s = rospy.get_time()
        rospy.sleep(1.0)
        last_s = self.last_people_s
        stopped = [t for t, m in self.cmds if t > last_s and m.linear.x == 0.0 and m.angular.z == 0.0]
        self.assertTrue(stopped)
        self.assertLessEqual(stopped[0] - last_s, 0.5)
        moving_after = [t for t, m in self.cmds
                        if t > stopped[0] and (m.linear.x != 0.0 or m.angular.z != 0.0)]
        self.assertEqual(moving_after, [])
        state = self.wait_for_state('STOPPED', 1.0, since_s=silent_s)
        self.assertIn('people stale', state.reason)
        # Frames that stop coming are no target loss: no drive to the LOP on a dead camera.
        self.assertEqual(state.previous_state, FollowerState.TRACKING)

    def test_6_a_dead_tf_stops_the_robot_with_the_reason(self):
        start_s = rospy.get_time()
        type(self).mode = 'centre'
        self.wait_for_state('TRACKING', 2.0, since_s=start_s)
        rospy.sleep(0.5)
        self.robot.publish_tf = False        # odometry keeps coming, tf odom -> base_link stops
        dead_s = rospy.get_time()
        state = self.wait_for_state('STOPPED', 3.0, since_s=dead_s)
        self.assertEqual(state.reason, 'inputs failed: no pose')
        self.assertLess(state.header.stamp.to_sec() - dead_s, 1.0 + 0.3)   # tf_max_age_s = 1 s
        rospy.sleep(0.2)
        recent = self.cmds_since(rospy.get_time() - 0.15)
        self.assertTrue(recent and all(m.linear.x == 0.0 and m.angular.z == 0.0 for m in recent))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'follower_controller_test', FollowerControllerTest)
