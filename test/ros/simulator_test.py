#!/usr/bin/python3
"""rostest: the simulator publishes its sensors at their rates, resolves the tf chain, obeys /cmd_vel.

The sensor mountings come from urdf/sim_robot.urdf through robot_state_publisher, once:
it alone publishes /tf_static, and no sensor frame ever travels on /tf.
"""
import math
import time
import unittest

import rosgraph
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from tf2_msgs.msg import TFMessage

from follower_nav.geometry import wrap_angle
from follower_nav.ros_msgs import quaternion_to_yaw
from person_follower.msg import GroundTruthBoxArray, TruthBoxArray, TruthPeople


class SimulatorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('simulator_test')
        cls.stamps = {}
        cls.last = {}
        topics = {'/scan': LaserScan, '/odom': Odometry, '/camera/rgb/image_raw': Image,
                  '/camera/depth_registered/image_raw': Image, '/camera/rgb/camera_info': CameraInfo,
                  '/sim/ground_truth/robot': Odometry, '/sim/ground_truth/boxes': GroundTruthBoxArray,
                  '/sim/ground_truth/labelled_boxes': TruthBoxArray, '/sim/ground_truth/people': TruthPeople}
        for topic, kind in topics.items():
            cls.stamps[topic] = []
            rospy.Subscriber(topic, kind, cls.recorder(topic), queue_size=50)
        cls.tf_children = set()
        rospy.Subscriber('/tf', TFMessage, cls.note_tf_children, queue_size=100)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.cmd_pub = rospy.Publisher('/cmd_vel', Twist, queue_size=1)
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < 0.5:
            rospy.sleep(0.05)
            if rospy.Time.now() > deadline:
                break

    @classmethod
    def note_tf_children(cls, msg):
        cls.tf_children.update(t.child_frame_id for t in msg.transforms)

    @classmethod
    def recorder(cls, topic):
        def record(msg):
            cls.stamps[topic].append(msg.header.stamp.to_sec())
            cls.last[topic] = msg
        return record

    def rate_over(self, topic, start, end):
        stamps = [s for s in self.stamps[topic] if start <= s < end]
        return len(stamps) / (end - start)

    def test_1_sensor_rates_and_formats(self):
        # Count from when every topic is connected and flowing: a subscription that connects late
        # (a slow start-up) would otherwise count as messages the simulator did not send.
        topics = ('/scan', '/odom', '/camera/rgb/image_raw', '/camera/depth_registered/image_raw',
                  '/camera/rgb/camera_info', '/sim/ground_truth/boxes', '/sim/ground_truth/labelled_boxes',
                  '/sim/ground_truth/people')
        deadline = time.monotonic() + 60.0
        while not all(self.stamps[t] for t in topics) and time.monotonic() < deadline:
            time.sleep(0.05)
        start = rospy.Time.now().to_sec()
        rospy.sleep(3.0)
        end = rospy.Time.now().to_sec() - 0.2
        expected = {'/scan': 10.0, '/odom': 50.0, '/camera/rgb/image_raw': 30.0,
                    '/camera/depth_registered/image_raw': 30.0, '/camera/rgb/camera_info': 30.0,
                    '/sim/ground_truth/boxes': 30.0, '/sim/ground_truth/labelled_boxes': 30.0,
                    '/sim/ground_truth/people': 50.0}
        for topic, rate in expected.items():
            measured = self.rate_over(topic, start, end)
            self.assertAlmostEqual(measured, rate, delta=0.2 * rate, msg='%s at %.1f Hz' % (topic, measured))
        image = self.last['/camera/rgb/image_raw']
        depth = self.last['/camera/depth_registered/image_raw']
        info = self.last['/camera/rgb/camera_info']
        self.assertEqual((image.width, image.height, image.encoding), (640, 480, 'bgr8'))
        self.assertEqual((depth.width, depth.height, depth.encoding), (640, 480, '32FC1'))
        self.assertEqual(image.header.frame_id, 'camera_rgb_optical_frame')
        # 60 degree horizontal field of view: fx = 320 / tan(30 deg).
        self.assertAlmostEqual(info.K[0], 320.0 / math.tan(math.radians(30.0)), places=3)
        scan = self.last['/scan']
        self.assertEqual(len(scan.ranges), 360)
        self.assertEqual(scan.header.frame_id, 'laser')
        # The truth boundary: the detector's boxes carry corners and visibility only; who is
        # who goes to the judge on its own types.
        boxes = self.last['/sim/ground_truth/boxes']
        self.assertTrue(boxes.boxes, 'the target stands in view at the start')
        self.assertEqual(set(boxes.boxes[0].__slots__), {'u_min', 'v_min', 'u_max', 'v_max', 'visible_fraction'})
        labelled = self.last['/sim/ground_truth/labelled_boxes']
        self.assertTrue(any(b.is_target for b in labelled.boxes), 'the target stands in view at the start')
        people = self.last['/sim/ground_truth/people']
        self.assertTrue(0 <= people.target_index < len(people.people))
        self.assertTrue(people.people[people.target_index].is_target)

    def test_2_tf_chain_resolves(self):
        for parent, child in (('map', 'odom'), ('odom', 'base_link'), ('base_link', 'camera_rgb_optical_frame'),
                              ('map', 'camera_rgb_optical_frame'), ('base_link', 'laser')):
            t = self.tf_buffer.lookup_transform(parent, child, rospy.Time(0), rospy.Duration(5.0))
            self.assertIsNotNone(t)
        optical = self.tf_buffer.lookup_transform('map', 'camera_rgb_optical_frame', rospy.Time(0))
        self.assertAlmostEqual(optical.transform.translation.z, 1.47, places=3)
        # The simulator renders the camera 0.10 m ahead of base_link, looking along +x (z forward).
        camera = self.tf_buffer.lookup_transform('base_link', 'camera_depth_optical_frame', rospy.Time(0))
        t, q = camera.transform.translation, camera.transform.rotation
        sign = 1.0 if q.w >= 0.0 else -1.0          # q and -q are the same rotation
        self.assertEqual([round(v, 4) for v in (t.x, t.y, t.z)], [0.1, 0.0, 1.47])
        self.assertEqual([round(sign * v, 4) for v in (q.x, q.y, q.z, q.w)], [-0.5, 0.5, -0.5, 0.5])

    def test_2b_sensor_tf_has_one_publisher(self):
        state = rosgraph.Master('/simulator_test').getSystemState()
        publishers = {topic: set(nodes) for topic, nodes in state[0]}
        self.assertEqual(publishers.get('/tf_static'), {'/robot_state_publisher'})
        # robot_state_publisher also advertises /tf (for moving joints; this robot has none).
        rospy.sleep(1.0)
        self.assertTrue(self.tf_children, 'nothing on /tf')
        self.assertLessEqual(self.tf_children, {'odom', 'base_link'})

    def test_3_cmd_vel_moves_the_robot_as_integrated(self):
        rospy.wait_for_message('/sim/ground_truth/robot', Odometry, timeout=5.0)
        start = self.last['/sim/ground_truth/robot'].pose.pose
        t0 = rospy.Time.now().to_sec()
        # Turn in place at 0.5 rad/s for 2 s: the robot ramps up at 4 rad/s^2 (0.125 s),
        # so the yaw gained is 0.5 * 2 - 0.5 * 0.5 * 0.125 = 0.969 rad (plus the stop ramp).
        cmd = Twist()
        cmd.angular.z = 0.5
        while rospy.Time.now().to_sec() - t0 < 2.0:
            self.cmd_pub.publish(cmd)
            rospy.sleep(0.02)
        self.cmd_pub.publish(Twist())
        rospy.sleep(1.0)
        end = self.last['/sim/ground_truth/robot'].pose.pose
        turned = wrap_angle(quaternion_to_yaw(end.orientation) - quaternion_to_yaw(start.orientation))
        self.assertAlmostEqual(turned, 0.969 + 0.031, delta=0.06)   # stop ramp adds 0.5*0.5*0.125
        self.assertAlmostEqual(end.position.x, start.position.x, delta=0.01)
        self.assertAlmostEqual(end.position.y, start.position.y, delta=0.01)

    def test_4_stale_cmd_vel_stops_the_base(self):
        cmd = Twist()
        cmd.angular.z = -0.5
        self.cmd_pub.publish(cmd)
        rospy.sleep(1.5)                                  # > cmd_vel_timeout_s
        twist = self.last['/sim/ground_truth/robot'].twist.twist
        self.assertEqual((twist.linear.x, twist.angular.z), (0.0, 0.0))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'simulator', SimulatorTest)
