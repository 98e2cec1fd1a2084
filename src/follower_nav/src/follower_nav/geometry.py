"""Planar angles and yaw quaternions: the one implementation for follower_nav and person_follower.

It lives in follower_nav because follower_nav may import no person_follower module, while
person_follower depends on follower_nav. Plain maths on numbers and numpy arrays; the ROS message
forms (geometry_msgs/Quaternion) are `follower_nav.ros_msgs.yaw_to_quaternion` / `quaternion_to_yaw`.
"""
import math

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap_angle(angle_rad):
    """Angle (rad) wrapped to [-pi, pi): a float for a number, an array for an array."""
    if np.ndim(angle_rad) == 0:
        return (float(angle_rad) + math.pi) % TWO_PI - math.pi
    return (np.asarray(angle_rad) + math.pi) % TWO_PI - math.pi


def quaternion_from_yaw(yaw_rad):
    """(x, y, z, w) of the rotation by yaw_rad about z."""
    return (0.0, 0.0, math.sin(yaw_rad / 2.0), math.cos(yaw_rad / 2.0))


def yaw_from_quaternion(x, y, z, w):
    """Yaw (rad) of the quaternion (x, y, z, w), normalised first; NaN when it is no rotation
    (all zeros, or not finite)."""
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not norm > 1e-6 or not math.isfinite(norm):
        return math.nan
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
