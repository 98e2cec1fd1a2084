"""Conversions between follower_nav's numpy types and ROS messages (used by the nodes).

Messages only: nothing here needs a running master, so the conversions are unit-tested.
"""
import math

import numpy as np
from geometry_msgs.msg import Pose, PoseStamped, Quaternion
from nav_msgs.msg import MapMetaData, OccupancyGrid, Odometry, Path

from follower_nav.geometry import quaternion_from_yaw, yaw_from_quaternion
from follower_nav.map_io import OccupancyMap


def yaw_to_quaternion(yaw):
    """geometry_msgs/Quaternion of a yaw (rad)."""
    return Quaternion(*quaternion_from_yaw(yaw))


def quaternion_to_yaw(q):
    """Yaw of a quaternion message; NaN when it is not a valid rotation (all zeros)."""
    return yaw_from_quaternion(q.x, q.y, q.z, q.w)


def pose_msg(x, y, yaw):
    pose = Pose()
    pose.position.x, pose.position.y = float(x), float(y)
    pose.orientation = yaw_to_quaternion(0.0 if not math.isfinite(yaw) else yaw)
    return pose


def odometry_msg(stamp, frame_id, child_frame_id, pose_xyyaw, velocity):
    """nav_msgs/Odometry: the planar pose (x, y, yaw) in frame_id, the twist (forward v, turn rate w)
    in child_frame_id; no covariance."""
    msg = Odometry()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.child_frame_id = child_frame_id
    msg.pose.pose = pose_msg(*pose_xyyaw)
    msg.twist.twist.linear.x, msg.twist.twist.angular.z = float(velocity[0]), float(velocity[1])
    return msg


def map_metadata(occupancy_map, stamp=None):
    info = MapMetaData()
    if stamp is not None:
        info.map_load_time = stamp
    info.resolution = occupancy_map.resolution
    info.width = occupancy_map.width
    info.height = occupancy_map.height
    info.origin = pose_msg(occupancy_map.origin_x, occupancy_map.origin_y, occupancy_map.origin_yaw)
    return info


def occupancy_grid(values, occupancy_map, frame_id, stamp=None):
    """OccupancyGrid of int8 ``values[iy, ix]`` on the grid of ``occupancy_map``."""
    msg = OccupancyGrid()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.info = map_metadata(occupancy_map, stamp)
    msg.data = np.asarray(values, dtype=np.int8).ravel().tolist()
    return msg


def occupancy_map_from_msg(msg):
    """OccupancyMap of a nav_msgs/OccupancyGrid (raises ValueError when malformed)."""
    info = msg.info
    if info.width == 0 or info.height == 0 or len(msg.data) != info.width * info.height:
        raise ValueError('OccupancyGrid has %d cells for %dx%d' % (len(msg.data), info.width, info.height))
    data = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
    yaw = quaternion_to_yaw(info.origin.orientation)
    origin = (info.origin.position.x, info.origin.position.y, 0.0 if math.isnan(yaw) else yaw)
    return OccupancyMap(data, info.resolution, origin)


def path_msg(poses_xyyaw, frame_id, stamp):
    """nav_msgs/Path of (N, 2) or (N, 3) poses (NaN yaw written as 0)."""
    msg = Path()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    poses = np.asarray(poses_xyyaw, dtype=float)
    if poses.size == 0:               # no plan (e.g. the local planner found no safe rollout)
        return msg
    for row in poses.reshape(len(poses), -1):
        ps = PoseStamped()
        ps.header = msg.header
        ps.pose = pose_msg(row[0], row[1], row[2] if len(row) > 2 else 0.0)
        msg.poses.append(ps)
    return msg
