"""Reference policies for the lockstep runner that cheat with ground truth.

They exercise the simulator (benchmarks, sensor tests) without the perception and
control stack; they are not recovery strategies and are never used to score one.
"""
import math

from person_follower.simulation.lockstep import ReferencePolicy
from follower_nav.geometry import wrap_angle


class GroundTruthFollower(ReferencePolicy):
    """Follows the true target along the path it walked (breadcrumbs), ``distance_m`` behind.

    Steering at the breadcrumbs rather than at the target takes the robot through
    doors and round corners the way the target went.
    """

    def __init__(self, distance_m=1.2, max_linear_mps=0.6, max_angular_radps=1.2, lookahead_m=0.6):
        self.distance_m = distance_m
        self.max_linear_mps = max_linear_mps
        self.max_angular_radps = max_angular_radps
        self.lookahead_m = lookahead_m
        self.world = None
        self.crumbs = []
        self.next_crumb = 0

    def reset(self, setup):
        self.crumbs = []
        self.next_crumb = 0

    def act(self, observation):
        target = self.world.target
        if target is None:
            return 0.0, 0.0
        if not self.crumbs or math.dist(self.crumbs[-1], target.position) > 0.05:
            self.crumbs.append(target.position)
        x, y, yaw = self.world.robot.pose
        while self.next_crumb < len(self.crumbs) - 1 and \
                math.dist((x, y), self.crumbs[self.next_crumb]) < self.lookahead_m:
            self.next_crumb += 1
        remaining = math.dist((x, y), self.crumbs[self.next_crumb]) + sum(
            math.dist(a, b) for a, b in zip(self.crumbs[self.next_crumb:], self.crumbs[self.next_crumb + 1:]))
        aim = self.crumbs[self.next_crumb]
        heading_error = wrap_angle(math.atan2(aim[1] - y, aim[0] - x) - yaw)
        w = max(-self.max_angular_radps, min(self.max_angular_radps, 2.0 * heading_error))
        v = max(0.0, min(self.max_linear_mps, 0.8 * (remaining - self.distance_m)))
        return v * max(0.0, math.cos(heading_error)) ** 2, w
