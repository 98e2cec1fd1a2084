"""move_base-style recovery behaviours: clear the obstacle layer, rotate, back up.

Each behaviour is started once and then stepped at the control rate until it says
it is done; it commands (v, w) itself, within the robot's limits.
"""
import abc
import math

import numpy as np

from follower_nav.geometry import wrap_angle


class RecoveryBehavior(abc.ABC):
    name = 'recovery'

    def start(self, pose, now_s, costmap):
        """Begin; may act on the costmap (clearing) at once."""

    @abc.abstractmethod
    def step(self, pose, now_s, obstacles_xy):
        """(v, w, done) for this control cycle."""


class ClearCostmapRecovery(RecoveryBehavior):
    """Forget marked obstacles farther than ``reset_distance_m`` (0: all of them)."""

    def __init__(self, reset_distance_m=0.0):
        self.reset_distance_m = float(reset_distance_m)
        self.name = 'clear_costmap' if self.reset_distance_m <= 0 else 'conservative_reset'

    def start(self, pose, now_s, costmap):
        if costmap is None:
            return
        if self.reset_distance_m > 0:
            costmap.clear_obstacle_layer(keep_within_m=self.reset_distance_m, center_xy=pose[:2])
        else:
            costmap.clear_obstacle_layer()

    def step(self, pose, now_s, obstacles_xy):
        return 0.0, 0.0, True


class RotateRecovery(RecoveryBehavior):
    """Turn in place through a full circle (a circular robot can always do so)."""
    name = 'rotate'

    def __init__(self, speed_radps=1.0, timeout_s=15.0):
        self.speed_radps = float(speed_radps)
        self.timeout_s = float(timeout_s)

    def start(self, pose, now_s, costmap):
        self._last_yaw = float(pose[2])
        self._turned = 0.0
        self._start_s = float(now_s)

    def step(self, pose, now_s, obstacles_xy):
        self._turned += abs(float(wrap_angle(pose[2] - self._last_yaw)))
        self._last_yaw = float(pose[2])
        done = self._turned >= 2.0 * math.pi or now_s - self._start_s > self.timeout_s
        return 0.0, (0.0 if done else self.speed_radps), done


class BackUpRecovery(RecoveryBehavior):
    """Reverse ``distance_m`` straight back unless that would bring the robot closer than
    its radius + 5 cm to an obstacle point (closer than it already is, for a robot already
    that close: backing away from a door frame it touches is allowed); otherwise stop."""
    name = 'back_up'

    def __init__(self, distance_m=0.3, speed_mps=0.1, robot_radius_m=0.25, timeout_s=10.0):
        self.distance_m = float(distance_m)
        self.speed_mps = float(speed_mps)
        self.robot_radius_m = float(robot_radius_m)
        self.timeout_s = float(timeout_s)

    def start(self, pose, now_s, costmap):
        self._start_pose = tuple(float(v) for v in pose)
        self._start_s = float(now_s)

    def step(self, pose, now_s, obstacles_xy):
        x0, y0, yaw0 = self._start_pose
        moved = math.hypot(pose[0] - x0, pose[1] - y0)
        if moved >= self.distance_m or now_s - self._start_s > self.timeout_s:
            return 0.0, 0.0, True
        if obstacles_xy is not None and len(obstacles_xy):
            # The closest each point comes while the robot reverses the remaining distance:
            # at the foot of the perpendicular if that lies on the way, else at either end.
            rel = np.asarray(obstacles_xy, dtype=float).reshape(-1, 2) - np.asarray(pose[:2], dtype=float)
            c, s = math.cos(pose[2]), math.sin(pose[2])
            along = c * rel[:, 0] + s * rel[:, 1]          # > 0: ahead of the robot
            across = -s * rel[:, 0] + c * rel[:, 1]
            remaining = self.distance_m - moved
            now = np.hypot(along, across)
            back = np.clip(-along, 0.0, remaining)          # reversing by b brings along to along + b
            closest = np.hypot(along + back, across)
            allowed = np.minimum(self.robot_radius_m + 0.05, now - 1e-3)
            if np.any(closest < allowed):
                return 0.0, 0.0, True
        return -self.speed_mps, 0.0, False
