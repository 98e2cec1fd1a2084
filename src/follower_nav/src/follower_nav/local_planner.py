"""Local planners: a small interface and a vectorised dynamic-window planner (DWA).

``DWAPlanner`` samples (v, w) pairs in the window reachable within one control
period under the acceleration limits, rolls each out as an arc for ``sim_time_s``,
drops every rollout whose footprint touches an obstacle point (live scan points
and the lethal cells of the costmap near the robot), and scores the rest like
base_local_planner does: distance of the end pose from the plan, from a local
goal ``lookahead_m`` along the plan, heading towards that goal and proximity to
obstacles. All rollouts are evaluated at once with numpy and a KD-tree.
Obstacle points the static map does not explain (farther than ``map_match_distance_m``
from its occupied cells: maybe a person the camera does not see) are kept
``unknown_padding_m`` away instead of ``collision_padding_m`` (a rollout that approaches one
closer is dropped), so that walls and door frames stay passable and people get room.
"""
import abc
import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from follower_nav.costmap import NON_NEGATIVE, POSITIVE, footprint_radii
from follower_nav.ros_params import Bounds, check_fields, parameter
from follower_nav.geometry import wrap_angle


ESCAPE_CLEARANCE_M = 0.10   # m: an escape from an obstacle (DWAPlanner._escape) ends this far outside the padding


class LocalStatus:
    OK = 'ok'                                  # a safe command towards the plan
    GOAL_REACHED = 'goal_reached'              # within the xy and yaw tolerances
    NO_TRAJECTORY = 'no_valid_trajectory'      # every rollout collides: stop


class LocalPlanner(abc.ABC):
    """nav_core::BaseLocalPlanner in Python."""

    @abc.abstractmethod
    def compute_velocity(self, pose, velocity, plan, obstacles_xy, dt):
        """(v m/s, w rad/s, status) for the robot at ``pose`` (x, y, yaw) moving at
        ``velocity`` (v, w), following ``plan`` ((N, 2) points, or (N, 3) with the
        goal yaw in the last row's third column, NaN for none) among the obstacle
        points ``obstacles_xy`` (M, 2), all in the map frame; ``dt`` is the control
        period in seconds."""

    def reset(self):
        """Forget per-goal state (called on a new goal)."""


@dataclass
class LocalPlannerParams:
    max_vel_x: float = parameter(0.55, 'm/s', POSITIVE)            # m/s forward
    min_vel_x: float = parameter(0.0, 'm/s', doc_range='<= max_vel_x')             # m/s (negative allows reversing)
    max_vel_theta: float = parameter(1.5, 'rad/s', POSITIVE)         # rad/s
    acc_lim_x: float = parameter(1.0, 'm/s^2', POSITIVE)             # m/s^2
    acc_lim_theta: float = parameter(2.5, 'rad/s^2', POSITIVE)         # rad/s^2
    vx_samples: int = parameter(9, '-', Bounds(2))
    vth_samples: int = parameter(21, '-', Bounds(3))
    accel_samples: int = parameter(2, '-', NON_NEGATIVE)  # faster target speeds beyond the one-period window (0: none)
    sim_time_s: float = parameter(1.6, 's', POSITIVE)
    sim_dt_s: float = parameter(0.1, 's', POSITIVE, doc_range='(0, sim_time_s]')
    robot_radius_m: float = parameter(0.25, 'm', POSITIVE)
    footprint: tuple = parameter([], 'm', doc_range='convex polygon')   # convex polygon; overrides the radius
    collision_padding_m: float = parameter(0.03, 'm', NON_NEGATIVE)  # extra margin around the footprint
    unknown_padding_m: float = parameter(0.25, 'm', NON_NEGATIVE)   # margin round points the map does not explain
    map_match_distance_m: float = parameter(0.2, 'm', NON_NEGATIVE)  # points this close to the map's walls are walls
    path_distance_bias: float = parameter(1.0, '1/m', NON_NEGATIVE)    # per m of end-pose distance from the plan
    goal_distance_bias: float = parameter(1.5, '1/m', NON_NEGATIVE)    # per m of end-pose distance from the local goal
    heading_bias: float = parameter(0.3, '1/rad', NON_NEGATIVE)          # per rad of heading error to the local goal
    occdist_scale: float = parameter(0.6, '-', NON_NEGATIVE)         # weight of obstacle proximity (0..1 per rollout)
    safe_distance_m: float = parameter(0.35, 'm', POSITIVE)      # clearance beyond the footprint below which cost grows
    lookahead_m: float = parameter(1.0, 'm', POSITIVE, doc_range='>= max_vel_x * sim_time_s')  # local goal distance
    xy_goal_tolerance_m: float = parameter(0.2, 'm', POSITIVE)
    yaw_goal_tolerance_rad: float = parameter(0.2, 'rad', POSITIVE)   # >= pi: ignore the goal yaw
    latch_xy_goal_tolerance: bool = parameter(True, '-')  # once in xy tolerance, only rotate
    rotate_gain: float = parameter(1.5, '1/s', POSITIVE)           # 1/s, in-place rotation towards the goal yaw

    def validate(self):
        """Each field's rule (ros_params.check_fields), then what spans fields and the footprint."""
        check_fields(self, '~local_planner/')
        if not self.min_vel_x <= self.max_vel_x:
            raise ValueError('~local_planner/min_vel_x = %r must be <= max_vel_x = %r'
                             % (self.min_vel_x, self.max_vel_x))
        if not self.sim_dt_s <= self.sim_time_s:
            raise ValueError('~local_planner/sim_dt_s = %r must be <= sim_time_s = %r'
                             % (self.sim_dt_s, self.sim_time_s))
        if not self.lookahead_m >= self.max_vel_x * self.sim_time_s:
            # The best rollout ends at the local goal: one that would carry the robot past it in
            # sim_time_s scores worse, so the planner never drives faster than lookahead_m / sim_time_s
            # (with 1.0 m and 1.6 s: 0.62 m/s, whatever max_vel_x says).
            raise ValueError('~local_planner/lookahead_m = %r must be >= max_vel_x * sim_time_s = %r * %r = %.2f'
                             ' (else the planner cannot reach max_vel_x)'
                             % (self.lookahead_m, self.max_vel_x, self.sim_time_s, self.max_vel_x * self.sim_time_s))
        footprint_radii(self.footprint, self.robot_radius_m)


class DWAPlanner(LocalPlanner):
    """Dynamic-window sampling planner; ``costmap`` (optional) adds its lethal cells."""

    def __init__(self, params=None, costmap=None):
        self.params = params if params is not None else LocalPlannerParams()
        self.params.validate()
        self.costmap = costmap
        self.inscribed_m, self.circumscribed_m = footprint_radii(self.params.footprint,
                                                                 self.params.robot_radius_m)
        self.polygon = np.asarray(self.params.footprint, dtype=float).reshape(-1, 2)
        self.last_trajectory = np.zeros((0, 3))   # best rollout (K, 3) for ~local_plan
        self.last_rollouts = 0                    # how many rollouts the last cycle scored
        self.unknown_tree = None                  # KD-tree of the points the static map does not explain
        self.reset()

    def reset(self):
        self._xy_latched = False
        self._escaping = False
        self._plan_key = None
        self._progress_index = 0

    # -- main entry -------------------------------------------------------------------
    def compute_velocity(self, pose, velocity, plan, obstacles_xy, dt):
        p = self.params
        x, y, yaw = (float(v) for v in pose)
        v0, w0 = (float(v) for v in velocity)
        plan = np.asarray(plan, dtype=float)
        if plan.ndim != 2 or plan.shape[0] == 0 or not np.all(np.isfinite(plan[:, :2])):
            self.last_trajectory = np.zeros((0, 3))
            return 0.0, 0.0, LocalStatus.NO_TRAJECTORY
        goal_yaw = plan[-1, 2] if plan.shape[1] > 2 and np.isfinite(plan[-1, 2]) else None
        goal_xy = plan[-1, :2]
        obstacles = self._obstacle_points((x, y), obstacles_xy)
        tree = cKDTree(obstacles) if len(obstacles) else None
        unknown = self._unknown_points(obstacles)
        self.unknown_tree = cKDTree(unknown) if len(unknown) else None

        goal_distance = math.hypot(goal_xy[0] - x, goal_xy[1] - y)
        if goal_distance <= p.xy_goal_tolerance_m:
            self._xy_latched = p.latch_xy_goal_tolerance
        if goal_distance <= p.xy_goal_tolerance_m or self._xy_latched:
            return self._at_goal(yaw, v0, w0, goal_yaw, dt, (x, y), tree)

        local_path, local_goal = self._local_path(plan[:, :2], (x, y), tree)
        v_samples, w_samples = self._window(v0, w0, dt)
        vv, ww = np.meshgrid(v_samples, w_samples, indexing='ij')
        vv, ww = vv.ravel(), ww.ravel()
        steps = int(round(p.sim_time_s / p.sim_dt_s))
        trajectories = rollout((x, y, yaw), vv, ww, p.sim_dt_s, steps)
        clearance, collides = self._check(trajectories, tree, (x, y, yaw))
        valid = ~collides
        # Speeding up: the window's fastest command held for one period, then accelerating
        # towards a faster target as the base would if the next commands kept asking for it.
        # Without these, from rest every forward arc crawled at acc_lim_x * dt for the whole
        # horizon (0.16 m), too short to outscore standing still beside a door frame.
        targets = self._faster_targets(v0, v_samples[-1])
        if len(targets):
            tv, tw = np.meshgrid(targets, w_samples, indexing='ij')
            tv, tw = tv.ravel(), tw.ravel()
            faster = rollout_accelerating((x, y, yaw), v_samples[-1], tv, p.acc_lim_x, tw, dt,
                                          p.sim_dt_s, steps)
            faster_clearance, faster_collides = self._check(faster, tree, (x, y, yaw))
            # The command itself (the fastest window speed at that turn rate) must be safe to hold.
            held = valid[(len(v_samples) - 1) * len(w_samples):]
            faster_valid = ~faster_collides & np.tile(held, len(targets))
            command_v = np.r_[vv, np.full(len(tv), v_samples[-1])]
            vv, ww = np.r_[vv, tv], np.r_[ww, tw]
            trajectories = np.concatenate([trajectories, faster])
            clearance = np.r_[clearance, faster_clearance]
            valid = np.r_[valid, faster_valid]
        else:
            command_v = vv
        self.last_rollouts = len(vv)
        if not valid.any():
            self.last_trajectory = np.zeros((0, 3))
            return 0.0, 0.0, LocalStatus.NO_TRAJECTORY

        end = trajectories[:, -1, :]
        path_tree = cKDTree(local_path)
        path_dist, _ = path_tree.query(end[:, :2])
        goal_dist = np.hypot(end[:, 0] - local_goal[0], end[:, 1] - local_goal[1])
        bearing = np.arctan2(local_goal[1] - end[:, 1], local_goal[0] - end[:, 0])
        heading_error = np.abs(wrap_angle(bearing - end[:, 2]))
        # Near the goal the bearing swings wildly; the position terms suffice there.
        heading_error *= min(1.0, float(goal_dist.min()) / max(p.xy_goal_tolerance_m, 1e-6))
        proximity = np.clip(1.0 - (clearance - self.inscribed_m) / p.safe_distance_m, 0.0, 1.0)
        # A goal close to an obstacle must stay reachable: proximity fades out near it.
        proximity *= min(1.0, goal_distance / (2.0 * p.safe_distance_m))
        score = (p.path_distance_bias * path_dist + p.goal_distance_bias * goal_dist
                 + p.heading_bias * heading_error + p.occdist_scale * proximity)
        score[~valid] = np.inf
        best = int(np.argmin(score))
        forward_blocked = not np.any(valid & (vv > 1e-9))
        escape = self._escape(x, y, yaw, w0, dt, tree, vv[best], forward_blocked=forward_blocked)
        if escape == 'forward':
            forward = np.where(valid & (vv > 1e-9), score, np.inf)
            if np.isfinite(forward).any():
                best = int(np.argmin(forward))
                escape = None
            else:
                escape = self._escape(x, y, yaw, w0, dt, tree, vv[best], turn_only=True,
                                      forward_blocked=forward_blocked)
        if escape is not None:
            return escape
        self.last_trajectory = trajectories[best]
        return float(command_v[best]), float(ww[best]), LocalStatus.OK

    def _escape(self, x, y, yaw, w0, dt, tree, best_v, turn_only=False, forward_blocked=False):
        """Inside the padded footprint of an obstacle (a door frame the robot was driven
        against), every forward arc may come closer to it, so the scoring above would turn
        on the spot towards the goal for ever (a local minimum; measured at the lab door).
        Then turn to face away from the nearest obstacle point instead, and once facing
        away ('forward') take the best valid forward arc, which moves away from it, until
        the robot is out of the padding. The same just outside the padding when no forward
        arc is valid (``forward_blocked``): 9 mm outside it at a door's jamb, heading for a
        goal beyond the jamb, the robot turned to face the goal and stood there for 6 s
        (paper_two_corners, natural walkers, episode 23). None when not needed."""
        if tree is None:
            return None
        distance, index = tree.query((x, y))
        padded_m = self.inscribed_m + self.params.collision_padding_m
        # Inside an unknown obstacle's padding (a person the robot was driven up to while
        # following), forward arcs that pass the person come closer to some return on its far
        # side, and the scoring turned to and fro on the spot beside it for 36 s
        # (paper_distractors, natural walkers, belief episode 18): escape from it as from a jamb.
        unknown_distance, unknown_index = (math.inf, None) if self.unknown_tree is None else \
            self.unknown_tree.query((x, y))
        unknown_m = self.circumscribed_m + self.params.unknown_padding_m
        if distance >= padded_m + ESCAPE_CLEARANCE_M and unknown_distance >= unknown_m + ESCAPE_CLEARANCE_M:
            self._escaping = False
        if best_v > 1e-9 or distance < 1e-6:
            return None
        # Latched until clear: turning away from a jamb frees a forward arc that scores worse than
        # turning back to the goal, and without the latch the robot rocked on the spot between the two.
        self._escaping = self._escaping or distance < padded_m or forward_blocked or unknown_distance < unknown_m
        if not self._escaping:
            return None
        p = self.params
        if distance >= padded_m and unknown_distance < unknown_m:
            px, py = self.unknown_tree.data[unknown_index]
        else:
            px, py = tree.data[index]
        error = float(wrap_angle(math.atan2(y - py, x - px) - yaw))
        if abs(error) < 0.35 and not turn_only:     # facing away: drive out
            return 'forward'
        w = float(np.clip(math.copysign(min(p.max_vel_theta, p.rotate_gain * abs(error)), error),
                          w0 - p.acc_lim_theta * max(dt, 1e-3), w0 + p.acc_lim_theta * max(dt, 1e-3)))
        self.last_trajectory = np.array([[x, y, yaw]])
        return 0.0, w, LocalStatus.OK

    # -- pieces -----------------------------------------------------------------------
    def _window(self, v0, w0, dt):
        """Velocity samples reachable from (v0, w0) within dt (always including a stop
        or the slowest reachable speed, and straight driving)."""
        p = self.params
        dt = max(float(dt), 1e-3)
        v_lo = max(p.min_vel_x, v0 - p.acc_lim_x * dt)
        v_hi = min(p.max_vel_x, v0 + p.acc_lim_x * dt)
        if v_lo > v_hi:                       # moving faster than allowed: brake
            v_lo = v_hi = float(np.clip(v0, p.min_vel_x, p.max_vel_x))
        w_lo = max(-p.max_vel_theta, w0 - p.acc_lim_theta * dt)
        w_hi = min(p.max_vel_theta, w0 + p.acc_lim_theta * dt)
        if w_lo > w_hi:
            w_lo = w_hi = float(np.clip(w0, -p.max_vel_theta, p.max_vel_theta))
        v_samples = np.unique(np.r_[np.linspace(v_lo, v_hi, p.vx_samples), np.clip(0.0, v_lo, v_hi)])
        w_samples = np.unique(np.r_[np.linspace(w_lo, w_hi, p.vth_samples), np.clip(0.0, w_lo, w_hi)])
        return v_samples, w_samples

    def _faster_targets(self, v0, v_hi):
        """Forward speeds above the window's fastest, ``v_hi``, reachable within the horizon
        (none when already at max_vel_x)."""
        p = self.params
        v_reach = min(p.max_vel_x, max(v0, v_hi) + p.acc_lim_x * p.sim_time_s)
        if v_reach <= v_hi + 1e-6 or p.accel_samples == 0:
            return np.zeros(0)
        return np.linspace(v_hi, v_reach, p.accel_samples + 1)[1:]

    def _obstacle_points(self, center_xy, obstacles_xy):
        p = self.params
        reach_m = max(abs(p.max_vel_x), abs(p.min_vel_x)) * p.sim_time_s + self.circumscribed_m + \
            p.collision_padding_m + p.safe_distance_m
        parts = []
        if obstacles_xy is not None:
            points = np.asarray(obstacles_xy, dtype=float).reshape(-1, 2)
            points = points[np.all(np.isfinite(points), axis=1)]
            near = np.hypot(points[:, 0] - center_xy[0], points[:, 1] - center_xy[1]) <= reach_m
            parts.append(points[near])
        if self.costmap is not None:
            parts.append(self.costmap.lethal_points_near(center_xy, reach_m))
        return np.vstack(parts) if parts else np.zeros((0, 2))

    def _local_path(self, plan_xy, robot_xy, tree=None):
        """Plan points from the one nearest the robot up to ``lookahead_m`` further (up to the
        farthest in sight, with the obstacles' ``tree``), and the last of them (the local goal)."""
        key = (plan_xy.shape[0], tuple(plan_xy[0]), tuple(plan_xy[-1]))
        if key != self._plan_key:
            self._plan_key = key
            self._progress_index = 0
        # Search forward from the progress made so that a path passing near itself
        # (a U-turn) is not short-cut.
        segment_lengths = np.hypot(*np.diff(plan_xy, axis=0).T)
        arc = np.r_[0.0, np.cumsum(segment_lengths)]
        start = self._progress_index
        window = (arc >= arc[start]) & (arc <= arc[start] + 2.0 * self.params.lookahead_m + 1.0)
        candidates = np.nonzero(window)[0]
        d = np.hypot(plan_xy[candidates, 0] - robot_xy[0], plan_xy[candidates, 1] - robot_xy[1])
        nearest = int(candidates[np.argmin(d)])
        if d.min() > 2.0 * self.params.lookahead_m:      # lost the thread: search everywhere
            nearest = int(np.argmin(np.hypot(plan_xy[:, 0] - robot_xy[0], plan_xy[:, 1] - robot_xy[1])))
        self._progress_index = nearest
        ahead = np.nonzero(arc <= arc[nearest] + self.params.lookahead_m)[0]
        last = int(max(ahead.max(), nearest))
        if tree is not None and last > nearest:
            last = self._farthest_in_sight(plan_xy, robot_xy, nearest, last, tree)
        local = plan_xy[nearest:last + 1]
        return densify(local, 0.05), plan_xy[last]

    def _farthest_in_sight(self, plan_xy, robot_xy, nearest, last, tree):
        """The farthest plan point in nearest..last that the footprint can reach in a straight line
        (every point of the segment as far from the obstacles as the padded footprint needs, or as
        the robot is now when nearer): the local goal. Round a corner the plan's point lookahead_m
        ahead lies behind the corner's edge; scored by the distance to it, the rollouts that turn
        for it run into the edge, and the robot stood at a door jamb facing it (2.3 m lookahead,
        paper_two_corners, natural walkers: lop_search/lr and paper/lr "LOP not reached" in 12 of 60
        episodes). The last point in sight leads it through the door first."""
        need_m = min(self.inscribed_m + self.params.collision_padding_m, float(tree.query(robot_xy)[0]))
        candidates = np.arange(last, nearest, -1)
        ends = plan_xy[candidates]
        lengths = np.hypot(ends[:, 0] - robot_xy[0], ends[:, 1] - robot_xy[1])
        samples = max(2, int(math.ceil(float(lengths.max()) / 0.05)) + 1)
        fractions = np.linspace(0.0, 1.0, samples)
        points = np.asarray(robot_xy)[None, None, :] + fractions[None, :, None] * \
            (ends - np.asarray(robot_xy))[:, None, :]
        clearance, _ = tree.query(points.reshape(-1, 2))
        clear = np.all(clearance.reshape(len(candidates), samples) >= need_m - 1e-9, axis=1)
        return int(candidates[np.argmax(clear)]) if clear.any() else nearest + 1

    def _unknown_points(self, obstacles):
        """The obstacle points the costmap's static layer does not explain (none without a costmap)."""
        if self.costmap is None or self.params.unknown_padding_m <= self.params.collision_padding_m \
                or not len(obstacles):
            return np.zeros((0, 2))
        return obstacles[self.costmap.static_distance_at(obstacles) > self.params.map_match_distance_m]

    def _unknown_hits(self, trajectories, start_pose):
        """Per rollout: whether it brings the footprint (its circumscribed circle) within
        unknown_padding_m of an unknown point it is approaching (its nearest one at each pose)."""
        n, k, _ = trajectories.shape
        tree = self.unknown_tree
        if tree is None:
            return np.zeros(n, dtype=bool)
        poses = trajectories.reshape(-1, 3)
        d, index = tree.query(poses[:, :2])
        nearest = tree.data[index]
        before = np.hypot(nearest[:, 0] - start_pose[0], nearest[:, 1] - start_pose[1])
        hits = (d < self.circumscribed_m + self.params.unknown_padding_m) & (d < before - 1e-3)
        return hits.reshape(n, k).any(axis=1)

    def _check(self, trajectories, tree, start_pose):
        """Per rollout: minimum clearance (centre to nearest point) and collision flag."""
        clearance, collides = self._check_points(trajectories, tree, start_pose)
        return clearance, collides | self._unknown_hits(trajectories, start_pose)

    def _check_points(self, trajectories, tree, start_pose):
        n, k, _ = trajectories.shape
        if tree is None:
            return np.full(n, np.inf), np.zeros(n, dtype=bool)
        poses = trajectories.reshape(-1, 3)
        radius = self.inscribed_m + self.params.collision_padding_m
        d, _ = tree.query(poses[:, :2])
        start_d, _ = tree.query(np.asarray(start_pose[:2]))
        if start_d >= radius:
            hits = self._footprint_hits(poses, d, tree).reshape(n, k)
        else:
            # Already inside the padding (driven against a door frame): it may still move,
            # as long as no point inside the padded footprint comes closer, each point judged
            # by its own distance (the nearest one's let another, a scan point 2 cm behind an
            # obstacle-layer cell centre, come within that cell's distance: into the frame).
            hits = self._contact_hits(poses, d, tree, start_pose).reshape(n, k)
        return d.reshape(n, k).min(axis=1), hits.any(axis=1)

    def _contact_hits(self, poses, d, tree, start_pose):
        """Poses at which a point inside the padded footprint is closer than it was at
        ``start_pose`` (each point by its own distance)."""
        pad = self.params.collision_padding_m
        hits = self._footprint_hits(poses, d, tree)
        index = np.nonzero(hits)[0]
        if len(index) == 0:
            return hits
        reach = (self.inscribed_m if len(self.polygon) == 0 else self.circumscribed_m) + pad
        neighbours = tree.query_ball_point(poses[index, :2], reach)
        counts = np.array([len(n) for n in neighbours])
        pose_index = np.repeat(index, counts)
        points = tree.data[np.concatenate([np.asarray(n, dtype=int) for n in neighbours])]
        now = np.hypot(points[:, 0] - poses[pose_index, 0], points[:, 1] - poses[pose_index, 1])
        before = np.hypot(points[:, 0] - start_pose[0], points[:, 1] - start_pose[1])
        closer = np.bincount(pose_index[now < before - 1e-3], minlength=len(poses)) > 0
        return hits & closer

    def _footprint_hits(self, poses, d, tree):
        pad = self.params.collision_padding_m
        hits = d < self.inscribed_m + pad
        if len(self.polygon) == 0:
            return hits
        # Convex polygon: poses whose nearest point is between the inscribed and the
        # circumscribed circle need the exact test against the points around them.
        unsure = np.nonzero(~hits & (d < self.circumscribed_m + pad))[0]
        if len(unsure) == 0:
            return hits
        neighbours = tree.query_ball_point(poses[unsure, :2], self.circumscribed_m + pad)
        counts = np.array([len(n) for n in neighbours])
        if counts.sum() == 0:
            return hits
        pose_index = np.repeat(unsure, counts)
        points = tree.data[np.concatenate([np.asarray(n, dtype=int) for n in neighbours])]
        rel = points - poses[pose_index, :2]
        c, s = np.cos(poses[pose_index, 2]), np.sin(poses[pose_index, 2])
        local = np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=-1)
        inside = points_in_convex_polygon(local, self.polygon, pad)
        hit_any = np.bincount(pose_index[inside], minlength=len(poses)) > 0
        return hits | hit_any

    def _at_goal(self, yaw, v0, w0, goal_yaw, dt, robot_xy, tree):
        p = self.params
        self.last_trajectory = np.array([[robot_xy[0], robot_xy[1], yaw]])
        if goal_yaw is None or p.yaw_goal_tolerance_rad >= math.pi:
            return 0.0, 0.0, LocalStatus.GOAL_REACHED
        error = float(wrap_angle(goal_yaw - yaw))
        if abs(error) <= p.yaw_goal_tolerance_rad:
            return 0.0, 0.0, LocalStatus.GOAL_REACHED
        # Rotate in place, braking the translation first, within the limits.
        v = float(np.clip(0.0, v0 - p.acc_lim_x * dt, v0 + p.acc_lim_x * dt))
        w_target = float(np.clip(p.rotate_gain * error, -p.max_vel_theta, p.max_vel_theta))
        # Slow enough to stop at the goal yaw: w^2 <= 2 a |error|.
        w_stop = math.sqrt(2.0 * p.acc_lim_theta * abs(error))
        w_target = math.copysign(min(abs(w_target), w_stop, p.max_vel_theta), error)
        w = float(np.clip(w_target, w0 - p.acc_lim_theta * dt, w0 + p.acc_lim_theta * dt))
        if len(self.polygon) and tree is not None:
            turn = rollout((robot_xy[0], robot_xy[1], yaw), np.array([v]), np.array([w]),
                           p.sim_dt_s, int(round(p.sim_time_s / p.sim_dt_s)))
            _, collides = self._check(turn, tree, (robot_xy[0], robot_xy[1], yaw))
            if collides[0]:
                return 0.0, 0.0, LocalStatus.NO_TRAJECTORY
        return v, w, LocalStatus.OK


def rollout(pose, v, w, dt_s, steps):
    """Poses (n, steps, 3) of n constant-(v, w) arcs from ``pose`` at t = dt, 2 dt, ..."""
    x, y, yaw = pose
    t = dt_s * np.arange(1, steps + 1)[None, :]
    v = np.asarray(v, dtype=float)[:, None]
    w = np.asarray(w, dtype=float)[:, None]
    heading = yaw + w * t
    straight = np.abs(w) < 1e-6
    safe_w = np.where(straight, 1.0, w)
    # Exact arc; for w ~ 0 the straight line (the arc's limit) avoids dividing by w.
    xs = np.where(straight, x + v * t * math.cos(yaw), x + v / safe_w * (np.sin(heading) - math.sin(yaw)))
    ys = np.where(straight, y + v * t * math.sin(yaw), y - v / safe_w * (np.cos(heading) - math.cos(yaw)))
    return np.stack([xs, ys, np.broadcast_to(heading, xs.shape)], axis=-1)


def rollout_accelerating(pose, v_start, v_target, acc, w, hold_s, dt_s, steps, substeps=4):
    """Poses (n, steps, 3) at t = dt, 2 dt, ... of n arcs at constant turn rates ``w`` whose
    speed is ``v_start`` for ``hold_s`` and then rises at ``acc`` to ``v_target`` (n,) and
    stays there. The distance travelled is exact; between the ``substeps`` points of each
    step the speed is taken as constant (a position error of order acc * (dt / substeps)^2)."""
    x, y, yaw = pose
    v_target = np.asarray(v_target, dtype=float)[:, None]
    w = np.asarray(w, dtype=float)[:, None]
    t = (dt_s / substeps) * np.arange(0, steps * substeps + 1)[None, :]
    ramp_s = np.maximum(v_target - v_start, 0.0) / acc
    tau = np.maximum(t - hold_s, 0.0)
    rising = np.minimum(tau, ramp_s)
    s = v_start * np.minimum(t, hold_s) + v_start * rising + 0.5 * acc * rising ** 2 + \
        v_target * np.maximum(tau - ramp_s, 0.0)
    ds = np.diff(s, axis=1)
    heading = yaw + w * t
    h0, h1 = heading[:, :-1], heading[:, 1:]
    straight = np.abs(w) < 1e-6
    turn = np.where(straight, 1.0, w) * (dt_s / substeps)
    # Exact arc of each substep; for w ~ 0 the straight line.
    dx = np.where(straight, ds * np.cos(h0), ds / turn * (np.sin(h1) - np.sin(h0)))
    dy = np.where(straight, ds * np.sin(h0), -ds / turn * (np.cos(h1) - np.cos(h0)))
    xs = x + np.cumsum(dx, axis=1)[:, substeps - 1::substeps]
    ys = y + np.cumsum(dy, axis=1)[:, substeps - 1::substeps]
    return np.stack([xs, ys, np.broadcast_to(h1[:, substeps - 1::substeps], xs.shape)], axis=-1)


def densify(points, spacing_m):
    """Polyline resampled so that consecutive points are at most ``spacing_m`` apart."""
    points = np.asarray(points, dtype=float)
    if len(points) < 2:
        return points.reshape(-1, 2)
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:]):
        n = max(1, int(math.ceil(math.hypot(*(b - a)) / spacing_m)))
        out.append(a + (b - a) * (np.arange(1, n + 1) / n)[:, None])
    return np.vstack(out)


def points_in_convex_polygon(points, polygon, pad_m=0.0):
    """True for points inside a convex polygon (either winding), grown by ``pad_m``."""
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    edge = b - a
    rel = points[:, None, :] - a[None, :, :]
    cross = edge[None, :, 0] * rel[..., 1] - edge[None, :, 1] * rel[..., 0]
    length = np.maximum(np.hypot(edge[:, 0], edge[:, 1]), 1e-12)
    signed = cross / length[None, :]              # signed distance to each edge line
    orientation = np.sign(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]))   # +1 CCW
    return np.all(orientation * signed >= -pad_m, axis=1)


class OscillationDetector:
    """move_base's oscillation check: the robot must move ``distance_m`` (or turn
    ``angle_rad``) within ``timeout_s``, else it is oscillating / stuck."""

    def __init__(self, timeout_s, distance_m, angle_rad=math.inf):
        self.timeout_s = float(timeout_s)
        self.distance_m = float(distance_m)
        self.angle_rad = float(angle_rad)
        self._reference = None
        self.progressed = False        # whether the last update saw enough progress

    def reset(self, pose, now_s):
        self._reference = (tuple(float(v) for v in pose), float(now_s))

    def update(self, pose, now_s):
        """True when oscillating; the reference resets whenever enough progress was made."""
        if self.timeout_s <= 0:
            return False
        if self._reference is None:
            self.reset(pose, now_s)
            return False
        (x0, y0, yaw0), t0 = self._reference
        moved = math.hypot(pose[0] - x0, pose[1] - y0)
        turned = abs(float(wrap_angle(pose[2] - yaw0)))
        self.progressed = moved >= self.distance_m or turned >= self.angle_rad
        if self.progressed:
            self.reset(pose, now_s)
            return False
        return now_s - t0 > self.timeout_s
