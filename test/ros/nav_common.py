"""Helpers shared by the follower_nav rostests (not a test node itself)."""
import threading

import actionlib
import rospy
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt32

from follower_nav.ros_msgs import quaternion_to_yaw, yaw_to_quaternion


def goal_msg(x, y, yaw=None):
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = 'map'
    goal.target_pose.header.stamp = rospy.Time.now()
    goal.target_pose.pose.position.x = x
    goal.target_pose.pose.position.y = y
    if yaw is None:
        goal.target_pose.pose.orientation.w = 0.0       # all zeros: any final heading
    else:
        goal.target_pose.pose.orientation = yaw_to_quaternion(yaw)
    return goal


class SimWatcher:
    """Ground truth, collisions and /cmd_vel as they arrive (sim time stamps)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.truth = None
        self.collisions = 0
        self.commands = []           # (sim time, v, w)
        rospy.Subscriber('/sim/ground_truth/robot', Odometry, self.on_truth, queue_size=10)
        rospy.Subscriber('/sim/collisions', UInt32, self.on_collisions, queue_size=10)
        rospy.Subscriber('/cmd_vel', Twist, self.on_cmd, queue_size=50)
        self.client = actionlib.SimpleActionClient('move_base', MoveBaseAction)

    def on_truth(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.truth = (p.position.x, p.position.y, quaternion_to_yaw(p.orientation), msg.header.stamp.to_sec())

    def on_collisions(self, msg):
        self.collisions = msg.data

    def on_cmd(self, msg):
        with self.lock:
            self.commands.append((rospy.get_time(), msg.linear.x, msg.angular.z))

    def wait_ready(self, timeout_s=30.0):
        deadline = rospy.Time.now() + rospy.Duration(timeout_s)
        while self.truth is None and not rospy.is_shutdown() and rospy.Time.now() < deadline:
            rospy.sleep(0.1)
        return self.truth is not None and self.client.wait_for_server(rospy.Duration(timeout_s))

    def commands_between(self, t0, t1):
        with self.lock:
            return [c for c in self.commands if t0 <= c[0] <= t1]
