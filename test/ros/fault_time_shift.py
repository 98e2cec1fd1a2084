#!/usr/bin/python3
"""Time-shift relay for test/ros/fault_stack.launch (shift:=true): the simulator's clock, camera,
depth, camera_info, boxes, scan, odometry and /tf republished on /faulty/... with every stamp
moved back by the offset last received on /fault/time_offset (std_msgs/Float64, s; at start
-~start_ahead_s, 0 by default: the stack's clock then runs that far ahead of the simulator's).
A new offset makes the stack's clock and all its inputs jump back together, as when a bag is
played again, while the simulated robot and people go on. Starting ahead, a test can jump back at
once instead of waiting for the simulator's clock to pass the jump (the shifted clock stays positive).
"""
import rospy
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from std_msgs.msg import Float64
from tf2_msgs.msg import TFMessage

from person_follower.msg import GroundTruthBoxArray

TOPICS = [('/camera/rgb/image_raw', Image), ('/camera/rgb/camera_info', CameraInfo),
          ('/camera/depth_registered/image_raw', Image), ('/sim/ground_truth/boxes', GroundTruthBoxArray),
          ('/scan', LaserScan), ('/odom', Odometry)]


class TimeShift:
    def __init__(self):
        self.offset = rospy.Duration.from_sec(-float(rospy.get_param('~start_ahead_s', 0.0)))
        self.clock_pub = rospy.Publisher('/faulty/clock', Clock, queue_size=10)
        self.tf_pub = rospy.Publisher('/faulty/tf', TFMessage, queue_size=50)
        self.pubs = {}
        for topic, kind in TOPICS:
            self.pubs[topic] = rospy.Publisher('/faulty' + topic, kind, queue_size=5)
            rospy.Subscriber(topic, kind, self.on_msg, callback_args=topic, queue_size=5, buff_size=2 ** 24)
        rospy.Subscriber('/clock', Clock, self.on_clock, queue_size=10)
        rospy.Subscriber('/tf', TFMessage, self.on_tf, queue_size=50)
        rospy.Subscriber('/fault/time_offset', Float64, self.on_offset, queue_size=1)

    def shifted(self, stamp):
        shifted_s = stamp.to_sec() - self.offset.to_sec()
        return rospy.Time.from_sec(shifted_s) if shifted_s > 0 else rospy.Time(0, 1)

    def on_offset(self, msg):
        rospy.logwarn('time_shift: the stack\'s clock jumps back by %.2f s', msg.data - self.offset.to_sec())
        self.offset = rospy.Duration.from_sec(msg.data)

    def on_clock(self, msg):
        self.clock_pub.publish(Clock(clock=self.shifted(msg.clock)))

    def on_tf(self, msg):
        for transform in msg.transforms:
            transform.header.stamp = self.shifted(transform.header.stamp)
        self.tf_pub.publish(msg)

    def on_msg(self, msg, topic):
        msg.header.stamp = self.shifted(msg.header.stamp)
        self.pubs[topic].publish(msg)


if __name__ == '__main__':
    rospy.init_node('time_shift')
    TimeShift()
    rospy.spin()
