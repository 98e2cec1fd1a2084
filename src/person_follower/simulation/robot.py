"""Differential-drive kinematics with velocity and acceleration limits."""
import math
from dataclasses import dataclass

import numpy as np

from follower_nav.geometry import wrap_angle


def integrate_unicycle(x, y, yaw, v_mps, w_radps, dt_s):
    """Exact pose after driving at constant (v, w) for dt (an arc, or a line when w ~ 0)."""
    if abs(w_radps) < 1e-9:
        return x + v_mps * dt_s * math.cos(yaw), y + v_mps * dt_s * math.sin(yaw), yaw
    radius = v_mps / w_radps
    new_yaw = yaw + w_radps * dt_s
    return (x + radius * (math.sin(new_yaw) - math.sin(yaw)),
            y - radius * (math.cos(new_yaw) - math.cos(yaw)),
            wrap_angle(new_yaw))


@dataclass
class DriveLimits:
    max_linear_mps: float = 1.0
    max_angular_radps: float = 2.0
    max_linear_accel_mps2: float = 1.5
    max_angular_accel_radps2: float = 4.0


class DiffDriveRobot:
    """A circular differential-drive base tracking velocity commands within its limits.

    ``pose`` is the true pose in the map; ``odom_pose`` the pose integrated from the
    wheel odometry, which drifts from it when odometry noise is set (fractions of
    the travelled distance and turned angle, as in AMCL's alpha parameters).
    """

    def __init__(self, start_pose, radius_m, limits, odom_noise=(0.0, 0.0), rng=None):
        self.pose = tuple(float(v) for v in start_pose)
        self.odom_pose = (0.0, 0.0, 0.0)            # odom frame starts at the robot's start pose
        self.velocity = (0.0, 0.0)                  # (v m/s, w rad/s) actually driven
        self.odom_velocity = (0.0, 0.0)             # (v, w) as the wheel encoders report it
        self.radius_m = float(radius_m)
        self.limits = limits
        self.odom_noise = odom_noise                # (translation fraction, rotation fraction)
        self.rng = rng if rng is not None else np.random.default_rng(0)

    def achievable_velocity(self, v_cmd, w_cmd, dt_s):
        """The (v, w) reached after dt from the current velocity towards the command."""
        lim = self.limits
        v_cmd = _clamp(float(v_cmd), lim.max_linear_mps)
        w_cmd = _clamp(float(w_cmd), lim.max_angular_radps)
        v0, w0 = self.velocity
        dv = _clamp(v_cmd - v0, lim.max_linear_accel_mps2 * dt_s)
        dw = _clamp(w_cmd - w0, lim.max_angular_accel_radps2 * dt_s)
        return v0 + dv, w0 + dw

    def propose(self, v_cmd, w_cmd, dt_s):
        """Pose and velocity after dt under the command, without committing them."""
        v, w = self.achievable_velocity(v_cmd, w_cmd, dt_s)
        return integrate_unicycle(*self.pose, v, w, dt_s), (v, w)

    def commit(self, pose, velocity, dt_s):
        """Accept a proposed motion and integrate the (noisy) odometry for it."""
        v, w = velocity
        trans_noise, rot_noise = self.odom_noise
        v_odom, w_odom = v, w
        if trans_noise > 0 or rot_noise > 0:
            v_odom = v * (1.0 + self.rng.normal(0.0, trans_noise))
            w_odom = w * (1.0 + self.rng.normal(0.0, rot_noise)) + abs(v) * self.rng.normal(0.0, rot_noise * 0.1)
        self.odom_pose = integrate_unicycle(*self.odom_pose, v_odom, w_odom, dt_s)
        self.odom_velocity = (v_odom, w_odom)
        self.pose = pose
        self.velocity = velocity

    def stop(self):
        self.velocity = (0.0, 0.0)
        self.odom_velocity = (0.0, 0.0)


def _clamp(value, bound):
    """value limited to [-bound, bound]: np.clip's result for a scalar, at a tenth of its cost
    (called at every physics tick)."""
    return min(max(value, -bound), bound)
