"""The control laws of Section 3.6 (eq. 9, 10) and the searching behaviours.

Sign convention (REP 103): x forward, y left, positive angular velocity w turns the
robot counter-clockwise, i.e. to the LEFT. The image column u grows to the right, so a
target on the left of the image has c_u < u_centre and needs w > 0.

Eq. 9 as printed, w = k_tw (320 - c_u)^2, is never negative: it would turn the robot
the same way whichever side the target is on. We keep the square's gain profile
(gentle near the centre, strong at the edges) and restore the sign of (320 - c_u):
    w = k_tw * sign(u_c - c_u) * (u_c - c_u)^2,   u_c = image_width / 2.
The paper's sentence "turns right if c_u is less than 320" describes the same motion in
its own convention (it calls positive w "right"); with REP 103 a target left of centre
(c_u < 320) turns the robot left, towards it. All outputs here are raw; the safety layer
clamps and smooths them.
"""
import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from follower_nav.geometry import wrap_angle
from person_follower.control.interfaces import Point2D, RobotPose


@dataclass(frozen=True)
class TrackingGains:
    """Eq. 9 constants (k_tv in m/s per px^2, k_tw in rad/s per px^2)."""
    k_tv: float = 85e-7
    k_tw: float = 258.8e-7
    area_fraction: float = 0.5   # the 0.5 of 0.5A: box area kept at half the image


def tracking_command(center_u_px: float, box_area_px: float, image_width_px: int,
                     image_height_px: int, gains: TrackingGains = TrackingGains()) -> Tuple[float, float]:
    """Eq. 9: (V, w) from the target box; forward while a < 0.5A, towards the box centre."""
    image_area_px = float(image_width_px * image_height_px)          # A
    v = gains.k_tv * (gains.area_fraction * image_area_px - box_area_px)
    offset_px = 0.5 * image_width_px - center_u_px                  # > 0: target left of centre
    w = gains.k_tw * math.copysign(offset_px * offset_px, offset_px)
    return v, w


@dataclass(frozen=True)
class LopGains:
    """Eq. 10 constants, and the heading error above which the robot turns in place first."""
    k_lv: float = 1.0   # 1/s
    k_lw: float = 1.0   # 1/s
    turn_in_place_rad: float = 0.6


def lop_command(robot: RobotPose, goal_xy: Point2D, gains: LopGains = LopGains()) -> Tuple[float, float]:
    """Eq. 10 towards `goal_xy`: V = k_lv * distance, w = k_lw * wrap(phi_t - theta_r).

    phi_t is the bearing of the goal from the robot, recomputed every cycle (closed loop).
    The paper's robot "first turns, then moves forward": while the heading error exceeds
    `turn_in_place_rad` the forward speed is zero.
    """
    dx, dy = goal_xy[0] - robot.x_m, goal_xy[1] - robot.y_m
    distance_m = math.hypot(dx, dy)
    heading_error_rad = wrap_angle(math.atan2(dy, dx) - robot.yaw_rad)
    w = gains.k_lw * heading_error_rad
    v = gains.k_lv * distance_m if abs(heading_error_rad) <= gains.turn_in_place_rad else 0.0
    return v, w


class RotateSearch:
    """Rotate in place towards the side where the target was last seen, scanning."""

    def __init__(self, angular_speed_radps: float):
        self.angular_speed_radps = angular_speed_radps
        self.direction = 1.0

    def start(self, now_s: float, turn_left: bool) -> None:
        self.direction = 1.0 if turn_left else -1.0

    def command(self, now_s: float, front_clearance_m: float) -> Tuple[float, float]:
        return 0.0, self.direction * self.angular_speed_radps


class RandomSearch:
    """The previous work's random search: turn to a random heading, drive a random while.

    Each leg turns in place by an angle drawn uniformly from [-pi, pi] (at the search
    angular speed), then drives straight for a duration drawn from
    [min_drive_s, max_drive_s], cut short when the way ahead is closer than
    `min_clearance_m`. Deterministic for a given seed.
    """

    def __init__(self, angular_speed_radps: float, linear_speed_mps: float, min_drive_s: float,
                 max_drive_s: float, min_clearance_m: float, seed: int = 0):
        self.angular_speed_radps = angular_speed_radps
        self.linear_speed_mps = linear_speed_mps
        self.min_drive_s, self.max_drive_s = min_drive_s, max_drive_s
        self.min_clearance_m = min_clearance_m
        self.rng = np.random.default_rng(seed)
        self._turn_end_s = self._drive_end_s = 0.0
        self._turn_sign = 1.0

    def start(self, now_s: float, turn_left: bool) -> None:
        # The first leg turns towards the side where the target was last seen.
        self._new_leg(now_s, first_sign=1.0 if turn_left else -1.0)

    def _new_leg(self, now_s: float, first_sign: Optional[float] = None) -> None:
        angle_rad = float(self.rng.uniform(-math.pi, math.pi))
        if first_sign is not None:
            angle_rad = first_sign * abs(angle_rad)
        self._turn_sign = 1.0 if angle_rad >= 0.0 else -1.0
        self._turn_end_s = now_s + abs(angle_rad) / self.angular_speed_radps
        self._drive_end_s = self._turn_end_s + float(self.rng.uniform(self.min_drive_s, self.max_drive_s))

    def command(self, now_s: float, front_clearance_m: float) -> Tuple[float, float]:
        if now_s < self._turn_end_s:
            return 0.0, self._turn_sign * self.angular_speed_radps
        if now_s < self._drive_end_s and front_clearance_m > self.min_clearance_m:
            return self.linear_speed_mps, 0.0
        self._new_leg(now_s)
        return 0.0, self._turn_sign * self.angular_speed_radps
