"""follower_nav's message conversions: a Path from poses, including none (an empty local plan)."""
import math

import numpy as np
import pytest
import rospy

from follower_nav.ros_msgs import odometry_msg, path_msg


def test_path_from_poses_and_from_nothing():
    stamp = rospy.Time(12, 0)
    empty = path_msg(np.zeros((0, 3)), 'map', stamp)
    assert empty.header.frame_id == 'map' and empty.poses == []
    path = path_msg([[1.0, 2.0, math.pi / 2], [3.0, 4.0, float('nan')]], 'map', stamp)
    assert [(p.pose.position.x, p.pose.position.y) for p in path.poses] == [(1.0, 2.0), (3.0, 4.0)]
    q = path.poses[0].pose.orientation
    assert (q.z, q.w) == pytest.approx((math.sin(math.pi / 4), math.cos(math.pi / 4)))
    assert path.poses[1].pose.orientation.w == 1.0          # NaN yaw written as 0
    assert path_msg([[0.5, 0.5]], 'odom', stamp).poses[0].pose.position.x == 0.5


def test_odometry_of_a_planar_pose_and_twist():
    stamp = rospy.Time(3, 500)
    msg = odometry_msg(stamp, 'odom', 'base_link', (1.0, -2.0, math.pi), (np.float64(0.4), -0.25))
    assert (msg.header.stamp, msg.header.frame_id, msg.child_frame_id) == (stamp, 'odom', 'base_link')
    p = msg.pose.pose
    assert (p.position.x, p.position.y, p.position.z) == (1.0, -2.0, 0.0)
    assert (p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w) == pytest.approx((0, 0, 1, 0))
    assert (msg.twist.twist.linear.x, msg.twist.twist.angular.z) == (0.4, -0.25)
    assert type(msg.twist.twist.linear.x) is float


def test_malformed_scans_are_named():
    from follower_nav.scan_check import scan_problem
    assert scan_problem(-3.14, 0.0175, 0.15, 8.0, 360) == ''
    assert scan_problem(-3.14, 0.0175, 0.15, 8.0, 0) == 'no ranges'
    assert scan_problem(-3.14, float('nan'), 0.15, 8.0, 360).startswith('angles not usable')
    assert scan_problem(-3.14, 0.0, 0.15, 8.0, 360).startswith('angles not usable')
    assert scan_problem(-3.14, 0.0175, 8.0, 0.15, 360).startswith('range limits not usable')
