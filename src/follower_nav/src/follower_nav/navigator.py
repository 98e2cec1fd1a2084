"""move_base's goal state machine without rospy: plan, control, recover, report.

``Navigator.step`` is called at the control rate. It (re)plans at
``planner_frequency_hz`` with the global planner, asks the local planner for a
command, and when the robot makes no progress runs the recovery behaviours in
turn (move_base's CLEARING state). A new goal given with ``set_goal`` replaces the
current one at once: the next ``step`` plans for it and keeps driving, without
the stop that move_base makes between goals. Failures end with a reason:

- ``goal_outside_map`` / ``goal_in_obstacle`` (no free cell within the planner's
  goal tolerance, and the static map itself blocks it): aborted at once;
- ``no_path`` or a goal blocked by a dynamic obstacle: planning is retried for
  ``planner_patience_s``, then the recovery behaviours run, then it is aborted;
- ``stuck``: the local planner found no safe command, or the robot oscillated,
  and every recovery behaviour has been tried.
"""
import math
from dataclasses import dataclass

import numpy as np

from follower_nav.costmap import Costmap, CostmapParams
from follower_nav.global_planner import CostmapPlanner, GlobalPlannerParams, PlanningError
from follower_nav.local_planner import DWAPlanner, LocalPlannerParams, LocalStatus, OscillationDetector
from follower_nav.ros_params import Bounds, dict_getter, parameter, read_dataclass
from follower_nav.scan_check import scan_problem
from follower_nav.recovery import BackUpRecovery, ClearCostmapRecovery, RotateRecovery


RECOVERY_BEHAVIORS = ('conservative_reset', 'clear_costmap', 'rotate', 'back_up')
POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)


class NavState:
    IDLE = 'idle'
    ACTIVE = 'active'            # planning and controlling
    RECOVERING = 'recovering'
    SUCCEEDED = 'succeeded'
    ABORTED = 'aborted'
    CANCELLED = 'cancelled'

    TERMINAL = (IDLE, SUCCEEDED, ABORTED, CANCELLED)


@dataclass
class NavigatorParams:
    """The navigator's own parameters (config/move_base.yaml's top level, beside the node's ROS
    wiring in follower_nav.node_params.MoveBaseNodeParams)."""
    controller_frequency_hz: float = parameter(10.0, 'Hz', Bounds(1.0, 100.0))   # step's rate (node and runner)
    planner_frequency_hz: float = parameter(1.0, 'Hz', NON_NEGATIVE)    # replanning rate while active (0: when needed)
    planner_patience_s: float = parameter(5.0, 's', NON_NEGATIVE)       # planning may fail this long before aborting
    controller_patience_s: float = parameter(3.0, 's', NON_NEGATIVE)    # no safe command this long starts a recovery
    oscillation_timeout_s: float = parameter(3.0, 's', NON_NEGATIVE)    # no progress this long: a recovery (0: off)
    oscillation_distance_m: float = parameter(0.2, 'm', NON_NEGATIVE)   # progress that resets the oscillation timer
    oscillation_angle_rad: float = parameter(1.0, 'rad', POSITIVE)      # a net turn this large is progress too
    recovery_behavior_enabled: bool = parameter(True, '-')
    recovery_behaviors: tuple = parameter(('clear_costmap', 'back_up', 'rotate'), '-',   # tried in this order
                                          doc_range='list of {%s}' % ', '.join(RECOVERY_BEHAVIORS))
    conservative_reset_dist_m: float = parameter(3.0, 'm', NON_NEGATIVE)   # first clearing keeps obstacles this close
    rotate_speed_radps: float = parameter(1.0, 'rad/s', POSITIVE)
    back_up_distance_m: float = parameter(0.3, 'm', NON_NEGATIVE)
    back_up_speed_mps: float = parameter(0.1, 'm/s', POSITIVE)
    robot_radius_m: float = parameter(0.25, 'm', POSITIVE)

    def validate(self):
        if not self.planner_frequency_hz >= 0:
            raise ValueError('planner_frequency_hz must be >= 0')
        if not (self.planner_patience_s >= 0 and self.controller_patience_s >= 0):
            raise ValueError('planner_patience_s and controller_patience_s must be >= 0')
        if not (self.oscillation_timeout_s >= 0 and self.oscillation_distance_m >= 0
                and self.oscillation_angle_rad > 0):
            raise ValueError('oscillation_timeout_s and oscillation_distance_m must be >= 0, '
                             'oscillation_angle_rad > 0')
        unknown = [name for name in self.recovery_behaviors if name not in RECOVERY_BEHAVIORS]
        if unknown:
            raise ValueError('recovery_behaviors: unknown %s (known: %s)'
                             % (', '.join(map(str, unknown)), ', '.join(RECOVERY_BEHAVIORS)))


@dataclass
class NavCommand:
    v_mps: float
    w_radps: float
    state: str
    reason: str = ''


class Navigator:
    """Drives one goal at a time with a Costmap, a GlobalPlanner and a LocalPlanner."""

    def __init__(self, costmap, global_planner, local_planner, params=None):
        self.params = params if params is not None else NavigatorParams()
        self.params.validate()
        self.costmap = costmap
        self.global_planner = global_planner
        self.local_planner = local_planner
        p = self.params
        make = {'conservative_reset': lambda: ClearCostmapRecovery(p.conservative_reset_dist_m),
                'clear_costmap': lambda: ClearCostmapRecovery(0.0),
                'rotate': lambda: RotateRecovery(p.rotate_speed_radps),
                'back_up': lambda: BackUpRecovery(p.back_up_distance_m, p.back_up_speed_mps, p.robot_radius_m)}
        self.recoveries = [make[name]() for name in p.recovery_behaviors]
        self.state = NavState.IDLE
        self.reason = ''
        self.goal = None                   # (x, y, yaw or nan)
        self.plan = np.zeros((0, 3))       # (N, 3): x, y, direction of travel; last yaw = goal yaw
        self.obstacles_xy = np.zeros((0, 2))
        self.goal_count = 0                # goals received (identifies the active goal)
        self.plan_goal = 0                 # the goal_count self.plan was made for
        # nodes/move_base sets a planner_worker.AsyncPlanner: plans then come from it, the control
        # cycle never waits for a search (None, or once it died: planned inline, as the lockstep runner).
        self.async_planner = None

    # -- inputs -----------------------------------------------------------------------
    def set_goal(self, goal_pose, now_s):
        """Make ``goal_pose`` (x, y[, yaw]) the goal, pre-empting any current goal
        without stopping. A NaN or missing yaw means any final heading."""
        goal = [float(v) for v in goal_pose] + [math.nan] * (3 - len(goal_pose))
        if self.state in NavState.TERMINAL:
            self.plan = np.zeros((0, 3))    # an old goal's plan is driven on only when pre-empted
        self.goal = tuple(goal[:3])
        self.goal_count += 1
        self.state = NavState.ACTIVE
        self.reason = ''
        self._need_plan = True
        self._last_plan_s = -math.inf
        self._first_plan_failure_s = None
        self._planning_failure = ''
        self._last_valid_control_s = float(now_s)
        self._recovery_index = 0
        self._recovery_trigger = None
        self._recovery = None
        self._oscillation = OscillationDetector(self.params.oscillation_timeout_s,
                                                self.params.oscillation_distance_m,
                                                self.params.oscillation_angle_rad)
        self._oscillation_started = False
        self.local_planner.reset()

    @property
    def recovery_trigger_text(self):
        """Why the current recovery behaviour runs, for the log."""
        p = self.params
        return {'oscillation': 'no progress (%.2f m or %.1f rad) in %.1f s'
                % (p.oscillation_distance_m, p.oscillation_angle_rad, p.oscillation_timeout_s),
                'controller': 'no safe command for %.1f s' % p.controller_patience_s,
                'planner': 'no plan for %.1f s' % p.planner_patience_s}.get(getattr(self, '_recovery_trigger', None),
                                                                            'no trigger')

    def cancel(self):
        if self.state not in NavState.TERMINAL:
            self.state = NavState.CANCELLED
            self.reason = 'cancelled'

    def on_scan(self, sensor_pose, ranges, angle_min_rad, angle_increment_rad, range_min_m, range_max_m):
        """A laser scan arrived, from the laser's pose in the map: '' once it is in the costmap, else why
        it was skipped (``scan_check.scan_problem``). The one entry of scans: nodes/move_base calls it for
        every scan it can place in the map, the lockstep runner for every scan of the simulated LiDAR,
        with a goal or without (the costmap is never cleared on a new goal, only by the recoveries and
        ~clear_costmaps), so that both navigate on the same costmap."""
        problem = scan_problem(angle_min_rad, angle_increment_rad, range_min_m, range_max_m, len(ranges))
        if problem:
            return problem
        self.update_from_scan(sensor_pose, ranges, angle_min_rad, angle_increment_rad, range_min_m, range_max_m)
        return ''

    def update_from_scan(self, sensor_pose, ranges, angle_min_rad, angle_increment_rad, range_min_m, range_max_m):
        """One laser scan into the costmap (``on_scan`` once the scan is checked):
        ``scan_in_map`` with the costmap's ``raytrace_range_m``, then ``update_obstacles``."""
        points, free_points = scan_in_map(sensor_pose, ranges, angle_min_rad, angle_increment_rad, range_min_m,
                                          range_max_m, self.costmap.params.raytrace_range_m)
        self.update_obstacles(points, sensor_pose[:2], free_points)

    def update_obstacles(self, points_xy, sensor_xy=None, free_points_xy=None):
        """New scan points in the map frame; marks/clears the costmap when the sensor
        position is given. ``free_points_xy`` are end points of beams that returned
        nothing (max range): only cleared along."""
        points = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        self.obstacles_xy = points[np.all(np.isfinite(points), axis=1)]
        if sensor_xy is not None and self.costmap is not None:
            if free_points_xy is not None and len(free_points_xy):
                self.costmap.clear_points(free_points_xy, sensor_xy, update=False)
            self.costmap.update_obstacles(self.obstacles_xy, sensor_xy)

    # -- the loop ---------------------------------------------------------------------
    def step(self, pose, velocity, now_s, dt):
        """One control cycle: NavCommand (v, w, state, reason)."""
        if self.state in NavState.TERMINAL:
            return NavCommand(0.0, 0.0, self.state, self.reason)
        pose = tuple(float(v) for v in pose)
        if not self._oscillation_started:
            self._oscillation.reset(pose, now_s)
            self._oscillation_started = True
        if self.state == NavState.RECOVERING:
            return self._step_recovery(pose, now_s)

        p = self.params
        due = p.planner_frequency_hz > 0 and now_s - self._last_plan_s >= 1.0 / p.planner_frequency_hz
        wanted = self._need_plan or due or len(self.plan) == 0 or self.plan_goal != self.goal_count
        if self.async_planner is not None and self.async_planner.alive:
            failure = self._plan_async(pose, now_s, wanted)
        else:
            failure = self._replan(pose, now_s) if wanted else None
        if failure is not None:
            return failure
        if len(self.plan) == 0:
            return NavCommand(0.0, 0.0, self.state, 'waiting for a plan')

        v, w, status = self.local_planner.compute_velocity(pose, velocity, self.plan, self.obstacles_xy, dt)
        if status == LocalStatus.GOAL_REACHED:
            if self.plan_goal != self.goal_count:
                # The end of the previous goal's plan, driven on while the new one is made.
                return NavCommand(0.0, 0.0, self.state, 'waiting for a plan')
            return self._finish(NavState.SUCCEEDED, 'goal reached')
        if self._oscillation.update(pose, now_s):
            return self._start_recovery(pose, now_s, 'oscillation')
        if self._oscillation.progressed and self._recovery_trigger == 'oscillation':
            self._recovery_index = 0
        if status == LocalStatus.OK:
            self._last_valid_control_s = now_s
            if self._recovery_trigger == 'controller':
                self._recovery_index = 0
            return NavCommand(v, w, self.state)
        # No safe command: stop, replan on the next cycle, recover after the patience.
        self._need_plan = True
        if now_s - self._last_valid_control_s > p.controller_patience_s:
            return self._start_recovery(pose, now_s, 'controller')
        return NavCommand(0.0, 0.0, self.state, 'no safe command')

    def _plan_async(self, pose, now_s, wanted):
        """Take the planner's newest plan for this goal (an older goal's is dropped) and ask for
        the next when one is wanted; meanwhile the current plan is driven on (a new goal's first
        plan comes one search later, as in move_base, without a stop between goals)."""
        planner = self.async_planner
        result = planner.take()
        if result is not None and result.goal_id == self.goal_count:
            if result.error is not None:
                code, message, permanent = result.error
                failure = self._plan_failed(pose, now_s, PlanningError(code, message, permanent))
                if failure is not None:
                    return failure
            else:
                self._plan_found(result.path, result.requested_s)
            wanted = self._need_plan or self.plan_goal != self.goal_count
        if wanted and not planner.pending(self.goal_count):
            planner.request(self.goal_count, pose[:2], self.goal[:2], self.costmap.cost, now_s)
        return None

    def _replan(self, pose, now_s):
        try:
            path = self.global_planner.make_plan(pose[:2], self.goal[:2])
        except PlanningError as exc:
            return self._plan_failed(pose, now_s, exc)
        self._plan_found(path, now_s)
        return None

    def _plan_failed(self, pose, now_s, exc):
        """No plan: abort at once when permanent, else retry for planner_patience_s, then recover."""
        if exc.permanent:
            return self._finish(NavState.ABORTED, '%s: %s' % (exc.code, exc))
        if self._first_plan_failure_s is None:
            self._first_plan_failure_s = now_s
        self._need_plan = True
        self.plan = np.zeros((0, 3))
        if now_s - self._first_plan_failure_s >= self.params.planner_patience_s:
            # As move_base: recoveries first (clearing may free the way), then abort.
            self._first_plan_failure_s = None
            self._planning_failure = '%s: %s' % (exc.code, exc)
            return self._start_recovery(pose, now_s, 'planner')
        return NavCommand(0.0, 0.0, self.state, '%s: %s' % (exc.code, exc))

    def _plan_found(self, path, planned_s):
        self._first_plan_failure_s = None
        self._need_plan = False
        self._last_plan_s = planned_s
        if self._recovery_trigger == 'planner':
            self._recovery_index = 0
        self.plan = path_with_headings(path, self.goal[2])
        self.plan_goal = self.goal_count

    def _start_recovery(self, pose, now_s, trigger):
        self._recovery_trigger = trigger
        if not self.params.recovery_behavior_enabled or self._recovery_index >= len(self.recoveries):
            tried = 'after the recovery behaviours' if self.params.recovery_behavior_enabled else \
                'and recovery is disabled'
            if trigger == 'planner':
                return self._finish(NavState.ABORTED, '%s, %s' % (self._planning_failure, tried))
            return self._finish(NavState.ABORTED, 'stuck: %s %s'
                                % ('no progress' if trigger == 'oscillation' else 'no safe command', tried))
        self._recovery = self.recoveries[self._recovery_index]
        self._recovery_index += 1
        self._recovery.start(pose, now_s, self.costmap)
        self.state = NavState.RECOVERING
        return self._step_recovery(pose, now_s)

    def _step_recovery(self, pose, now_s):
        v, w, done = self._recovery.step(pose, now_s, self.obstacles_xy)
        name = self._recovery.name
        if done:
            self.state = NavState.ACTIVE
            self._need_plan = True
            self._last_valid_control_s = now_s
            self._oscillation.reset(pose, now_s)
            self._recovery = None
        return NavCommand(v, w, self.state, 'recovery: %s' % name)

    def _finish(self, state, reason):
        self.state = state
        self.reason = reason
        return NavCommand(0.0, 0.0, state, reason)


def path_with_headings(path_xy, goal_yaw):
    """(N, 3) poses along a path: each heading points to the next point; the last is
    the goal yaw (NaN when the goal has none)."""
    path_xy = np.asarray(path_xy, dtype=float).reshape(-1, 2)
    poses = np.zeros((len(path_xy), 3))
    poses[:, :2] = path_xy
    if len(path_xy) > 1:
        d = np.diff(path_xy, axis=0)
        poses[:-1, 2] = np.arctan2(d[:, 1], d[:, 0])
    poses[-1, 2] = goal_yaw if goal_yaw is not None else math.nan
    return poses


def scan_in_map(sensor_pose, ranges, angle_min_rad, angle_increment_rad, range_min_m, range_max_m,
                raytrace_range_m):
    """(obstacle points, free end points), both (N, 2) in the map, of a laser scan taken from
    ``sensor_pose`` (x, y, yaw of the laser in the map). Returns within [range_min, range_max] are
    obstacles; beams that returned nothing (+inf, or beyond range_max) clear free space up to
    ``raytrace_range_m`` (move_base's clearing on max-range readings); NaN and too-near returns
    are neither."""
    x, y, yaw = sensor_pose
    ranges = np.asarray(ranges, dtype=float)
    angles = yaw + angle_min_rad + np.arange(len(ranges)) * angle_increment_rad
    hit = np.isfinite(ranges) & (ranges >= range_min_m) & (ranges <= range_max_m)
    free = np.isposinf(ranges) | (np.isfinite(ranges) & (ranges > range_max_m))
    points = np.stack([x + ranges[hit] * np.cos(angles[hit]), y + ranges[hit] * np.sin(angles[hit])], axis=-1)
    free_points = np.stack([x + raytrace_range_m * np.cos(angles[free]),
                            y + raytrace_range_m * np.sin(angles[free])], axis=-1)
    return points, free_points


@dataclass
class NavigationParams:
    """Every parameter of a Navigator and its parts, as config/move_base.yaml holds them."""
    costmap: CostmapParams
    global_planner: GlobalPlannerParams
    local_planner: LocalPlannerParams
    navigator: NavigatorParams


def read_navigation_params(get):
    """NavigationParams from a rospy.get_param-like ``get`` (``~costmap/...``, ``~global_planner/...``,
    ``~local_planner/...`` and the navigator's own ``~...``). Raises ros_params.ParamError naming a bad one."""
    return NavigationParams(read_dataclass(CostmapParams, get, '~costmap/'),
                            read_dataclass(GlobalPlannerParams, get, '~global_planner/'),
                            read_dataclass(LocalPlannerParams, get, '~local_planner/'),
                            read_dataclass(NavigatorParams, get, '~'))


def navigator_from_params(occupancy_map, params):
    """Costmap + CostmapPlanner + DWAPlanner + Navigator on a map (nodes/move_base: on every /map)."""
    costmap = Costmap(occupancy_map, params.costmap)
    return Navigator(costmap, CostmapPlanner(costmap, params.global_planner),
                     DWAPlanner(params.local_planner, costmap), params.navigator)


def build_navigator(occupancy_map, config=None, get=None):
    """The Navigator of config/move_base.yaml values (a loaded mapping, or a rospy.get_param-like
    ``get``) on a map: what nodes/move_base builds (read_navigation_params + navigator_from_params).
    Raises ros_params.ParamError naming a bad parameter."""
    get = get if get is not None else dict_getter(config or {})
    return navigator_from_params(occupancy_map, read_navigation_params(get))
