#!/usr/bin/python3
"""A minimal robot for follower_nav's rostests (not a test itself): a unicycle driven by /cmd_vel on a
map_server map, with its own clock. It publishes /clock (sim time, ~speed_factor times the wall
clock), /odom and odom -> base_link (exact odometry from the start), a static base_link -> laser,
and /scan ray-cast in the map (360 beams); with ~publish_map_to_odom (no localizer) also the exact
map -> odom. Its true pose in the map is /kinematic_base/truth (nav_msgs/Odometry), for the test
only. Uses follower_nav's map_io and nothing of person_follower."""
import math
import time

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

from follower_nav.map_io import OCCUPIED, load_map
from follower_nav.ros_msgs import yaw_to_quaternion

BEAMS = 360
RANGE_MAX_M = 8.0
LASER_X_M = 0.1


def transform(stamp, parent, child, x, y, yaw):
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.rotation = yaw_to_quaternion(yaw)
    return t


class KinematicBase:
    def __init__(self):
        self.map = load_map(rospy.get_param('~map_file'))
        self.pose = [float(v) for v in rospy.get_param('~start', [1.0, 1.0, 0.0])]
        self.start = list(self.pose)
        self.speed_factor = float(rospy.get_param('~speed_factor', 2.0))
        self.map_to_odom = bool(rospy.get_param('~publish_map_to_odom', False))
        self.dt_s = 0.02
        self.now_s = 1.0
        self.cmd, self.cmd_s = (0.0, 0.0), -1.0
        occupied = self.map.data >= OCCUPIED
        self.occupied = occupied
        self.clock_pub = rospy.Publisher('/clock', Clock, queue_size=10)
        self.odom_pub = rospy.Publisher('/odom', Odometry, queue_size=10)
        self.scan_pub = rospy.Publisher('/scan', LaserScan, queue_size=5)
        self.truth_pub = rospy.Publisher('~truth', Odometry, queue_size=10)
        self.tf = tf2_ros.TransformBroadcaster()
        self.static_tf = tf2_ros.StaticTransformBroadcaster()
        rospy.Subscriber('/cmd_vel', Twist, self.on_cmd, queue_size=5)

    def on_cmd(self, msg):
        if math.isfinite(msg.linear.x) and math.isfinite(msg.angular.z):
            self.cmd, self.cmd_s = (msg.linear.x, msg.angular.z), self.now_s

    def ranges(self):
        x, y, yaw = self.pose
        ox, oy = x + LASER_X_M * math.cos(yaw), y + LASER_X_M * math.sin(yaw)
        angles = yaw - math.pi + np.arange(BEAMS) * (2.0 * math.pi / BEAMS)
        steps = np.arange(0.15, RANGE_MAX_M, self.map.resolution * 0.5)
        px = ox + np.cos(angles)[:, None] * steps[None, :]
        py = oy + np.sin(angles)[:, None] * steps[None, :]
        ix = np.floor((px - self.map.origin_x) / self.map.resolution).astype(int)
        iy = np.floor((py - self.map.origin_y) / self.map.resolution).astype(int)
        inside = (ix >= 0) & (iy >= 0) & (ix < self.occupied.shape[1]) & (iy < self.occupied.shape[0])
        hit = np.zeros_like(inside)
        hit[inside] = self.occupied[iy[inside], ix[inside]]
        hit |= ~inside
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), -1)
        return [float(steps[k]) if k >= 0 else float('inf') for k in first]

    def step(self):
        v, w = self.cmd if self.now_s - self.cmd_s <= 0.5 else (0.0, 0.0)    # a base stops without commands
        x, y, yaw = self.pose
        x += v * math.cos(yaw) * self.dt_s
        y += v * math.sin(yaw) * self.dt_s
        yaw = math.atan2(math.sin(yaw + w * self.dt_s), math.cos(yaw + w * self.dt_s))
        self.pose = [x, y, yaw]
        self.now_s += self.dt_s
        return v, w

    def odometry(self, stamp, frame, child, pose, v, w):
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, frame, child
        msg.pose.pose.position.x, msg.pose.pose.position.y = pose[0], pose[1]
        msg.pose.pose.orientation = yaw_to_quaternion(pose[2])
        msg.twist.twist.linear.x, msg.twist.twist.angular.z = v, w
        return msg

    def odom_pose(self):
        """The pose in odom: the motion since the start, odom's origin at the start pose."""
        x0, y0, a0 = self.start
        dx, dy = self.pose[0] - x0, self.pose[1] - y0
        c, s = math.cos(-a0), math.sin(-a0)
        return (c * dx - s * dy, s * dx + c * dy, math.atan2(math.sin(self.pose[2] - a0), math.cos(self.pose[2] - a0)))

    def run(self):
        stamp = rospy.Time.from_sec(self.now_s)
        self.clock_pub.publish(Clock(clock=stamp))
        statics = [transform(stamp, 'base_link', 'laser', LASER_X_M, 0.0, 0.0)]
        if self.map_to_odom:
            statics.append(transform(stamp, 'map', 'odom', *self.start))
        self.static_tf.sendTransform(statics)
        tick = 0
        wall_dt_s = self.dt_s / self.speed_factor
        wall_next = time.monotonic()
        while not rospy.is_shutdown():
            v, w = self.step()
            stamp = rospy.Time.from_sec(self.now_s)
            self.clock_pub.publish(Clock(clock=stamp))
            tick += 1
            if tick % 2 == 0:           # 25 Hz odometry and tf
                odom = self.odom_pose()
                self.tf.sendTransform(transform(stamp, 'odom', 'base_link', *odom))
                self.odom_pub.publish(self.odometry(stamp, 'odom', 'base_link', odom, v, w))
                self.truth_pub.publish(self.odometry(stamp, 'map', 'base_link', self.pose, v, w))
            if tick % 5 == 0:           # 10 Hz scans
                scan = LaserScan()
                scan.header.stamp, scan.header.frame_id = stamp, 'laser'
                scan.angle_min, scan.angle_increment = -math.pi, 2.0 * math.pi / BEAMS
                scan.angle_max = scan.angle_min + (BEAMS - 1) * scan.angle_increment
                scan.range_min, scan.range_max = 0.15, RANGE_MAX_M
                scan.scan_time = 0.1
                scan.ranges = self.ranges()
                self.scan_pub.publish(scan)
            wall_next += wall_dt_s
            delay = wall_next - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            else:
                wall_next = time.monotonic()    # late (a loaded machine): sim time slows, never jumps


def main():
    rospy.init_node('kinematic_base')
    KinematicBase().run()


if __name__ == '__main__':
    main()
