"""FollowerController: the whole follower control of Section 3.6 as one ROS-free object.

The ROS node (nodes/follower_controller) and the simulator's lockstep runner both call

    controller = FollowerController(ControllerConfig.from_yaml('config/follower_controller.yaml'))
    out = controller.update(now_s, robot_pose, people_frame, prediction, nav_feedback, scan)

once per control cycle, and then: publish (out.cmd_v_mps, out.cmd_w_radps) when
out.publish_cmd; send out.nav_goal to navigation when it is not None; cancel the
navigation goal when out.cancel_nav. Navigation's status for that goal comes back as
the next call's `nav_feedback`. The predictor is an input too: a Prediction (the
latest one available) or a callable `predict(now_s) -> Prediction`, called only when
the controller needs a prediction (on loss, then every `repredict_period_s` in LPP).

Who drives: the controller in TRACKING (eq. 9), LOP (eq. 10) and SEARCHING; navigation
(move_base) in LPP, and in LOP once eq. 10's straight line is blocked (`lop_mode: auto`);
then out.publish_cmd is false so the two never fight over /cmd_vel. Idle, it leaves the
base to other sources too: nothing in INIT, zero velocity for `stop_hold_s` after entering
STOPPED, then nothing (a velocity mux gives the base to rviz goals or teleoperation).
Any stale or missing input (people, odometry/pose, scan; map -> odom's source when the pose
carries its arrival, RobotPose.localized_s) gives zero velocity at once
and STOPPED, with the reason (stale: older than its timeout by the time the next cycle's
command reaches the base, so that the zero is at the base within the timeout of the input's
last message; the inputs age by their stamps); the target re-identified with fresh inputs resumes TRACKING.
When the inputs are fresh again the interrupted state resumes (TRACKING, or the recovery
with its LOP or goal), so a node that died and came back, or a load spike, costs a pause,
not the run. A clock that jumps back (a bag played again) stops the robot too and forgets
what was seen before the jump: inputs stamped ahead of the clock count as stale. A follower
stopped so tracks the target re-identified, or, once the inputs are fresh and it is not in view
for `restart_search_after_s`, searches for it (as a respawned controller does).
"""
import dataclasses
import math
from dataclasses import dataclass
from typing import Callable, Optional, Tuple, Union

import numpy as np
import yaml

from follower_nav.geometry import wrap_angle
from follower_nav.ros_params import Bounds, OneOf, check_fields, parameter, read_config
from person_follower.control.control_laws import (LopGains, RandomSearch, RotateSearch, TrackingGains,
                                                  lop_command, tracking_command)
from person_follower.control.interfaces import (ControlOutput, NavFeedback, NavGoal, NavStatus, PeopleFrame,
                                                Point2D, Prediction, RobotPose, Scan, State,
                                                TargetObservation)
from person_follower.control.crossing import (WALKING_MPS, PersonTracks, ScanMovers, approach_speed_limit,
                                              to_robot_frame, yield_scale)
from person_follower.control.safety import (CyclePeriod, MapExplainer, SafetyLayer, SafetyLimits, Watchdog,
                                            arm_length_clearance, clearances_m, line_blocked)
from person_follower.control.state_machine import StateMachine
from person_follower.control.strategies import (STRATEGIES, RecoveryContext, RecoveryStep, make_strategy)

PERSON_POINTS_MARGIN_M = 0.15   # scan returns this far beyond a predicted person's radius are that person's

PredictionSource = Union[None, Prediction, Callable[[float], Optional[Prediction]]]
SEARCH_MODES = ('strategy', 'rotate', 'random')
LOP_MODES = ('auto', 'direct', 'navigation')
CLOCK_EPSILON_S = 1e-6   # ages within this of a timeout count as on time (float clock noise)
STANDING_MPS = 0.01       # m/s: odometry slower than this (and STANDING_RADPS) is a robot standing
STANDING_RADPS = 0.02    # rad/s
LATE_SCALE_MARGIN = 0.05  # -: navigation driving on late inputs is braked again at a scale this far below its lowest
CLOCK_JUMP_S = 0.05      # the clock going back by more than this is a jump (a bag restarting), not noise
LOOKED_RAD = 0.15        # the LOP's look (a strategy's lop_turn_distance_m) is done within this of its heading
POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)
UNIT = Bounds(0.0, 1.0)
# Gains and limits that may change while the controller runs (FollowerController.retune,
# dynamic_reconfigure's cfg/FollowerController.cfg); every other parameter is fixed at start-up.
TUNABLE_PARAMETERS = (
    'k_tv', 'k_tw', 'area_fraction',                                     # eq. 9
    'k_lv', 'k_lw', 'lop_turn_in_place_rad',                             # eq. 10
    'max_linear_mps', 'max_reverse_mps', 'max_angular_radps',            # limits
    'max_linear_accel_mps2', 'max_linear_decel_mps2', 'max_angular_accel_radps2',
    'stop_distance_m', 'slow_distance_m', 'clearance_margin_m', 'avoid_turn_radps')


@dataclass(frozen=True)
class ControllerConfig:
    """Every parameter of the controller core (documented in config/follower_controller.yaml)."""
    strategy: str = parameter('paper', '-', OneOf(tuple(STRATEGIES)))
    search_mode: str = parameter('strategy', '-', OneOf(SEARCH_MODES))
    confidence_threshold: float = parameter(0.5, '-', UNIT)
    # eq. 9
    k_tv: float = parameter(85e-7, 'm/s/px^2', POSITIVE)
    k_tw: float = parameter(258.8e-7, 'rad/s/px^2', POSITIVE)
    area_fraction: float = parameter(0.5, '-', Bounds(0.0, 1.0, low_open=True, high_open=True))
    # eq. 10
    k_lv: float = parameter(1.0, '1/s', POSITIVE)
    k_lw: float = parameter(1.0, '1/s', POSITIVE)
    lop_turn_in_place_rad: float = parameter(0.6, 'rad', POSITIVE)
    lop_mode: str = parameter('auto', '-', OneOf(LOP_MODES))
    # limits and safety
    max_linear_mps: float = parameter(0.6, 'm/s', POSITIVE)
    max_reverse_mps: float = parameter(0.3, 'm/s', NON_NEGATIVE)
    max_angular_radps: float = parameter(1.0, 'rad/s', POSITIVE)
    max_linear_accel_mps2: float = parameter(0.8, 'm/s^2', POSITIVE)
    max_linear_decel_mps2: float = parameter(1.5, 'm/s^2', POSITIVE)
    max_angular_accel_radps2: float = parameter(2.0, 'rad/s^2', POSITIVE)
    stop_distance_m: float = parameter(0.45, 'm', POSITIVE, doc_range='> robot_half_width_m')
    slow_distance_m: float = parameter(1.0, 'm', doc_range='> stop_distance_m')
    robot_half_width_m: float = parameter(0.25, 'm', POSITIVE)
    avoid_turn_radps: float = parameter(0.5, 'rad/s', NON_NEGATIVE)
    clearance_margin_m: float = parameter(0.05, 'm', NON_NEGATIVE)
    person_clearance_m: float = parameter(0.3, 'm', NON_NEGATIVE)
    unmapped_clearance_m: float = parameter(0.25, 'm', NON_NEGATIVE)
    arm_length_m: float = parameter(0.2, 'm', NON_NEGATIVE)
    steer_max_radps: float = parameter(0.6, 'rad/s', NON_NEGATIVE)
    steer_lookahead_s: float = parameter(1.0, 's', POSITIVE)
    view_half_angle_rad: float = parameter(0.45, 'rad', Bounds(0.0, math.pi, low_open=True), doc_range='(0, pi]')
    map_match_distance_m: float = parameter(0.2, 'm', NON_NEGATIVE)
    person_radius_m: float = parameter(0.25, 'm', POSITIVE)
    crossing_horizon_s: float = parameter(2.0, 's', NON_NEGATIVE)
    scan_movers: bool = parameter(True, '-')
    approach_limit: bool = parameter(True, '-')
    # watchdog
    people_timeout_s: float = parameter(0.3, 's', POSITIVE)
    odom_timeout_s: float = parameter(0.3, 's', POSITIVE)
    scan_timeout_s: float = parameter(0.3, 's', POSITIVE)
    localization_timeout_s: float = parameter(0.3, 's', POSITIVE)
    input_slowdown_fraction: float = parameter(0.65, '-', UNIT)
    cmd_latency_s: float = parameter(0.02, 's', NON_NEGATIVE, doc_range='[0, timeouts)')
    # recovery
    lost_timeout_s: float = parameter(0.3, 's', POSITIVE)
    close_loss_distance_m: float = parameter(1.0, 'm', NON_NEGATIVE)
    lop_tolerance_m: float = parameter(0.4, 'm', POSITIVE)
    lop_timeout_s: float = parameter(15.0, 's', POSITIVE)
    lpp_timeout_s: float = parameter(30.0, 's', POSITIVE)
    goal_update_distance_m: float = parameter(0.5, 'm', POSITIVE)
    repredict_period_s: float = parameter(1.0, 's', POSITIVE)
    viewpoint_period_s: float = parameter(0.4, 's', POSITIVE)
    goal_update_yaw_rad: float = parameter(0.5, 'rad', POSITIVE)
    max_viewpoints: int = parameter(6, '-', Bounds(1))
    prediction_max_age_s: float = parameter(2.0, 's', POSITIVE)
    search_angular_speed_radps: float = parameter(0.6, 'rad/s', POSITIVE)
    search_linear_speed_mps: float = parameter(0.3, 'm/s', NON_NEGATIVE)
    random_min_drive_s: float = parameter(1.0, 's', POSITIVE)
    random_max_drive_s: float = parameter(3.0, 's', doc_range='>= random_min_drive_s')
    search_timeout_s: float = parameter(20.0, 's', POSITIVE)
    random_seed: int = parameter(0, '-', Bounds(0))
    restart_search_after_s: float = parameter(1.0, 's', POSITIVE)
    # who drives the base
    stop_hold_s: float = parameter(1.0, 's', NON_NEGATIVE)
    handover_hold_s: float = parameter(0.25, 's', NON_NEGATIVE)

    @classmethod
    def from_dict(cls, values: dict, require_all: bool = False) -> 'ControllerConfig':
        """Config from a dict of parameters, as read_dataclass reads the parameter server (extra
        keys are ignored: node parameters). Raises ParamError (a ValueError) naming the parameter
        when one is missing (require_all), has the wrong type or breaks its rule."""
        return read_config(cls, values, required=require_all)

    @classmethod
    def from_yaml(cls, path: str, **overrides) -> 'ControllerConfig':
        with open(path) as f:
            values = yaml.safe_load(f) or {}
        values.update(overrides)
        return cls.from_dict(values)

    def tuned(self, values: dict) -> 'ControllerConfig':
        """A copy with the TUNABLE_PARAMETERS found in `values` replaced (other keys ignored),
        checked as from_dict checks: ValueError naming the parameter when one is wrong."""
        merged = dataclasses.asdict(self)
        merged.update({name: values[name] for name in TUNABLE_PARAMETERS if name in values})
        return ControllerConfig.from_dict(merged, require_all=True)

    def validate(self) -> None:
        """Each field's rule (a config built in code is checked too), then what spans fields."""
        check_fields(self)

        def need(name, ok, what):
            if not ok:
                raise ValueError('~%s = %r must be %s' % (name, getattr(self, name), what))
        need('stop_distance_m', self.stop_distance_m > self.robot_half_width_m, '> ~robot_half_width_m')
        shortest_timeout_s = min(self.people_timeout_s, self.odom_timeout_s, self.scan_timeout_s,
                                 self.localization_timeout_s)
        need('cmd_latency_s', self.cmd_latency_s < shortest_timeout_s, '< the input timeouts')
        need('slow_distance_m', self.slow_distance_m > self.stop_distance_m, '> ~stop_distance_m')
        need('random_max_drive_s', self.random_max_drive_s >= self.random_min_drive_s,
             '>= ~random_min_drive_s')


class FollowerController:
    """State machine + control laws + recovery strategy + safety layer, in lockstep."""

    def __init__(self, config: ControllerConfig = ControllerConfig()):
        config.validate()
        self.config = config
        self.strategy = make_strategy(config.strategy)
        self.machine = StateMachine()
        self.target_acquired_before = False    # resume_after_restart(): INIT may search
        self.restarted_s = None
        self.tracking_gains = TrackingGains(config.k_tv, config.k_tw, config.area_fraction)
        self.lop_gains = LopGains(config.k_lv, config.k_lw, config.lop_turn_in_place_rad)
        self.safety = SafetyLayer(self._safety_limits(config))
        self.watchdog = self._make_watchdog(config)
        self.cycle_period = CyclePeriod()
        self.watch_period = CyclePeriod()    # the node's watch between cycles (watch_inputs); unused: 0
        mode = self.strategy.search_mode if config.search_mode == 'strategy' else config.search_mode
        if mode == 'random':
            self.searcher = RandomSearch(config.search_angular_speed_radps, config.search_linear_speed_mps,
                                         config.random_min_drive_s, config.random_max_drive_s,
                                         config.slow_distance_m, config.random_seed)
        else:
            self.searcher = RotateSearch(config.search_angular_speed_radps)
        self.search_mode = mode
        # What the target looked like when last seen.
        self.last_people_stamp_s = -math.inf
        self.last_seen_s: Optional[float] = None
        self.last_target: Optional[TargetObservation] = None
        self.last_image_size = (640, 480)
        self.last_observed_xy: Optional[Point2D] = None      # LOP
        self.last_observed_distance_m = math.inf
        # The current recovery.
        self.prediction: Optional[Prediction] = None
        self.prediction_asked_s = -math.inf
        self.goal: Optional[NavGoal] = None
        self.goal_index = 0
        self.goals_tried = 0
        self.next_goal_id = 0
        self.last_predicted_xy: Optional[Point2D] = None
        self.lop_via_navigation = False     # LOP handed to navigation (eq. 10's straight line blocked)
        self.lop_looking: Optional[float] = None   # the look eq. 10's last stretch turns to (_lop_look), or None
        self.lop_look_in_place = False      # the look turns in place: the safety layer stopped its forward v
        self._lop_look_asked_v_mps = 0.0    # the forward v the look asked the safety layer for last cycle
        self._out: Optional[ControlOutput] = None
        self._raw_v = self._raw_w = 0.0
        self.latest_now_s: Optional[float] = None
        self.person_tracks = PersonTracks(radius_m=config.person_radius_m)
        self.scan_movers = ScanMovers(radius_m=config.person_radius_m) if config.scan_movers else None
        self.last_scan_stamp_s = -math.inf
        self.map_explainer: Optional[MapExplainer] = None   # set_map(): which scan returns are walls
        self.interrupted: Optional[Tuple[State, Optional[Point2D]]] = None   # (state, goal) a watchdog stop cut
        # After a clock jump that stopped an active follower: (jump time, first cycle with fresh inputs or None)
        self.after_jump: Optional[Tuple[float, Optional[float]]] = None
        self._lead_s = 0.0          # this cycle's watchdog lead: the robot's reaction time in the approach limit
        self._base_cmd: Optional[Tuple[float, float, float]] = None   # (time, v, w) last published driving
        # While navigation drives and an input ages: (start time, v, w) the braking started from (None: not braking)
        self._nav_brake: Optional[Tuple[float, float, float]] = None
        self._nav_late_scale: Optional[float] = None   # the lowest scale since a braking span passed (late inputs)

    @staticmethod
    def _safety_limits(config: ControllerConfig) -> SafetyLimits:
        return SafetyLimits(
            config.max_linear_mps, config.max_reverse_mps, config.max_angular_radps,
            config.max_linear_accel_mps2, config.max_linear_decel_mps2, config.max_angular_accel_radps2,
            config.stop_distance_m, config.slow_distance_m, config.robot_half_width_m,
            config.avoid_turn_radps, config.clearance_margin_m, config.person_clearance_m,
            config.crossing_horizon_s, unmapped_clearance_m=config.unmapped_clearance_m,
            steer_max_radps=config.steer_max_radps, steer_lookahead_s=config.steer_lookahead_s,
            view_half_angle_rad=config.view_half_angle_rad, approach_limit=config.approach_limit,
            arm_length_m=config.arm_length_m)

    def retune(self, config: ControllerConfig) -> None:
        """Take new gains and limits from the next update on, keeping the state, the recovery
        and the smoothing's last command. Raises ValueError, naming the parameter, when
        `config` is invalid or differs in a parameter outside TUNABLE_PARAMETERS."""
        config.validate()
        fixed = [f.name for f in dataclasses.fields(config)
                 if f.name not in TUNABLE_PARAMETERS and getattr(config, f.name) != getattr(self.config, f.name)]
        if fixed:
            raise ValueError('parameter %r cannot change while running (tunable: %s)'
                             % (fixed[0], ', '.join(TUNABLE_PARAMETERS)))
        self.config = config
        self.tracking_gains = TrackingGains(config.k_tv, config.k_tw, config.area_fraction)
        self.lop_gains = LopGains(config.k_lv, config.k_lw, config.lop_turn_in_place_rad)
        self.safety.limits = self._safety_limits(config)
        if isinstance(self.searcher, RandomSearch):
            self.searcher.min_clearance_m = config.slow_distance_m

    def set_map(self, occupancy_map) -> None:
        """The static map (follower_nav.map_io.OccupancyMap; None: none): scan returns it does not
        explain are kept unmapped_clearance_m away, its walls clearance_margin_m. Without a map
        every return is taken as a wall."""
        self.map_explainer = (None if occupancy_map is None
                              else MapExplainer(occupancy_map, self.config.map_match_distance_m))

    def _unmapped(self, robot: Optional[RobotPose], scan: Optional[Scan],
                  people: Optional[np.ndarray] = None) -> Optional[np.ndarray]:
        """Mask over scan.points_xy() of the returns neither the map explains nor a predicted person
        (`people`, robot frame: kept person_clearance_m away by the crossing check) within its
        radius + PERSON_POINTS_MARGIN_M; None without a map or a pose."""
        explainer = self.map_explainer        # one read: a node's /map callback may replace it
        if explainer is None or robot is None or scan is None:
            return None
        points = scan.points_xy()
        unmapped = explainer.unmapped(points, (robot.x_m, robot.y_m, robot.yaw_rad))
        if people is not None and len(people) and unmapped.any():
            distance = np.hypot(points[:, None, 0] - people[None, :, 0], points[:, None, 1] - people[None, :, 1])
            unmapped &= ~np.any(distance <= people[None, :, 4] + PERSON_POINTS_MARGIN_M, axis=1)
        return unmapped

    @staticmethod
    def _make_watchdog(config: 'ControllerConfig') -> Watchdog:
        """The inputs and their budgets to the zero command at the base (see update)."""
        return Watchdog({'people': config.people_timeout_s, 'pose': config.odom_timeout_s,
                         'scan': config.scan_timeout_s, 'localization': config.localization_timeout_s},
                        optional=('localization',))

    @property
    def state(self) -> State:
        return self.machine.state

    @staticmethod
    def input_stamps(people: Optional[PeopleFrame], pose_s: Optional[float], scan_s: Optional[float],
                     localized_s: Optional[float] = None) -> dict:
        """The watchdog's {input: the time it counts from}: the people's image stamp (the older of
        colour and depth), the odometry's and the scan's stamps, the arrival of map -> odom."""
        stamps = {'people': people.stamp_s if people else None, 'pose': pose_s, 'scan': scan_s}
        if localized_s is not None:     # the localizer's own liveness
            stamps['localization'] = localized_s
        return stamps

    def watch_inputs(self, now_s: float, people: Optional[PeopleFrame], pose_s: Optional[float],
                     scan_s: Optional[float], localized_s: Optional[float] = None) -> str:
        """Between the control cycles (the node's faster watch timer): the stale inputs ('' when
        all are fresh, or when the robot is not driven: INIT, STOPPED) judged by the age they will
        have when the watch's next zero would reach the base. The caller sends a zero command when
        this is not ''; the next update() stops (its lead is no longer than the watch's). Only the
        watch's period is remembered here (thread-safe against update() for that)."""
        period_s = self.watch_period.tick(now_s)
        if self.state in (State.INIT, State.STOPPED) or period_s <= 0.0:
            return ''
        stamps = self.input_stamps(people, pose_s, scan_s, localized_s)
        return self.watchdog.stale(now_s, stamps, period_s + self.config.cmd_latency_s)

    # ------------------------------------------------------------------ update
    def update(self, now_s: float, robot: Optional[RobotPose], people: Optional[PeopleFrame],
               prediction: PredictionSource = None, nav: NavFeedback = NavFeedback(),
               scan: Optional[Scan] = None) -> ControlOutput:
        """One control cycle; see the module docstring for how to use the output."""
        out = ControlOutput(0.0, 0.0, True, self.state, self.machine.previous, self.machine.reason,
                            strategy=self.strategy.name)
        self._out = out
        self._raw_v = self._raw_w = 0.0
        if self.latest_now_s is not None and now_s < self.latest_now_s - CLOCK_JUMP_S:
            self._clock_jumped_back(now_s)
        self.latest_now_s = now_s
        new_frame = (people is not None and people.stamp_s > self.last_people_stamp_s
                     and people.stamp_s <= now_s + Watchdog.FUTURE_TOLERANCE_S)   # not from before a jump
        target = people.target if people is not None else None
        if target is not None and not math.isfinite(target.center_u_px + target.box_area_px):
            target = None                     # a box without numbers is no sighting
            out.note = 'target box not finite: ignored'
        if new_frame:
            self.person_tracks.update(people.stamp_s, people.people)
            self.last_people_stamp_s = people.stamp_s
            if people.image_width_px > 0 and people.image_height_px > 0:
                self.last_image_size = (people.image_width_px, people.image_height_px)
            if target is not None:
                self._remember_target(people.stamp_s, target, robot)

        stamps = self.input_stamps(people, robot.stamp_s if robot else None, scan.stamp_s if scan else None,
                                   robot.localized_s if robot is not None else None)
        # Until the next cycle's command reaches the base, this one drives it: the watchdog judges
        # the inputs by the age they will have then (Watchdog). With a watch between the cycles
        # (watch_inputs), the next zero can come from the watch's next tick instead.
        period_s = self.cycle_period.tick(now_s)
        self._lead_s = period_s + self.config.cmd_latency_s     # the reaction time to anything else
        watch_s, watch_last_s = self.watch_period.period_s, self.watch_period.last_s
        if watch_s > 0.0 and watch_last_s is not None and now_s - watch_last_s <= max(period_s, 2.0 * watch_s):
            # The watch runs (it ticked within the last cycle): judged as the watch judges, so that
            # the two never disagree (a watch starved below the cycle's rate is conservative).
            period_s = watch_s
        lead_s = period_s + self.config.cmd_latency_s
        stale = self.watchdog.stale(now_s, stamps, lead_s)
        if stale:
            if self.state not in (State.INIT, State.STOPPED):
                self.interrupted = (self.state, self.goal.xy if self.goal is not None else None)
                self._cancel_goal()
                self._go(State.STOPPED, now_s, 'inputs failed: %s' % stale)
            out.cmd_v_mps, out.cmd_w_radps = self.safety.stop(now_s)
            out.publish_cmd = self._holds_stop(now_s)
            out.note = 'watchdog: %s' % stale
            return self._finish(now_s)

        seen_now = new_frame and target is not None
        if self.state == State.STOPPED and self.interrupted is not None and not seen_now:
            self._resume(now_s, robot)
        self.interrupted = None if self.state != State.STOPPED else self.interrupted
        if seen_now and self.state != State.TRACKING:
            if self._navigation_drives():
                self._cancel_goal()
            self._go(State.TRACKING, now_s, 'target identified' if self.state == State.INIT
                     else 'target re-identified in %s' % self.state.name)
            self._reset_recovery()
        if self.after_jump is not None:
            self._look_after_jump(now_s, robot)

        if self.state == State.INIT and self.target_acquired_before and not seen_now:
            # A restarted controller (a respawn): the identifier knows the target, but it may be out
            # of view, and INIT alone would wait for it for ever. Look for it.
            self.restarted_s = now_s if self.restarted_s is None else self.restarted_s
            if now_s - self.restarted_s >= self.config.restart_search_after_s:
                self._enter(now_s, robot, RecoveryStep(
                    State.SEARCHING, 'restarted after the target was acquired; not in view for %.1f s: searching'
                    % (now_s - self.restarted_s)))

        if self.state == State.TRACKING:
            self._track(now_s, robot, prediction)
        if self.state == State.LOP:
            self._lop(now_s, robot, prediction, nav, scan)
        if self.state == State.LPP:
            self._lpp(now_s, robot, prediction, nav)
        if self.state == State.SEARCHING:
            self._search(now_s, scan)

        if self._navigation_drives():
            scale, oldest = self.watchdog.speed_scale(now_s, stamps, self.config.input_slowdown_fraction, lead_s,
                                                      start_lead_s=max(lead_s, self._lead_s))
            if not self._brake_navigation(now_s, robot, scan, scale, oldest, lead_s):
                out.publish_cmd = False      # navigation drives; the controller stays quiet
                self.safety.stop(now_s)
            self._pause_navigation_for_people(now_s, robot, scan)
        elif self.state in (State.INIT, State.STOPPED):
            out.cmd_v_mps, out.cmd_w_radps = self.safety.stop(now_s)
            out.publish_cmd = self._holds_stop(now_s)
        else:
            scale, oldest = self.watchdog.speed_scale(now_s, stamps, self.config.input_slowdown_fraction, lead_s,
                                                      start_lead_s=max(lead_s, self._lead_s))
            people_around = self._people_around(now_s, robot, scan)
            out.cmd_v_mps, out.cmd_w_radps, out.note = self.safety.filter(
                now_s, self._raw_v, self._raw_w, scan, scale, people_around,
                self._unmapped(robot, scan, people_around), self._target_in_robot_frame(robot), lead_s)
            if scale < 1.0:
                out.note = '; '.join(n for n in (out.note, 'speed x%.2f: %s aging' % (scale, oldest)) if n)
        return self._finish(now_s)

    def _target_in_robot_frame(self, robot: Optional[RobotPose]) -> Optional[Tuple[float, float]]:
        """While following, the target's last observed position in the robot frame (the safety
        layer steers round what is in the way keeping it in view); None otherwise."""
        if self.state != State.TRACKING or robot is None or self.last_observed_xy is None:
            return None
        dx, dy = self.last_observed_xy[0] - robot.x_m, self.last_observed_xy[1] - robot.y_m
        c, s = math.cos(robot.yaw_rad), math.sin(robot.yaw_rad)
        return c * dx + s * dy, -s * dx + c * dy

    def resume_after_restart(self):
        """This controller replaces one that had acquired the target (a respawned node): in INIT,
        a target not in view for `restart_search_after_s` is searched for (INIT -> SEARCHING)
        instead of waited for; the identifier still knows it."""
        self.target_acquired_before = True
        self.restarted_s = None

    # ------------------------------------------------------------------ states
    def _track(self, now_s, robot, prediction_source):
        # Lost only when fresh frames keep arriving without the target: frames that stop
        # coming are the watchdog's business (STOPPED), not a reason to drive to the LOP. The
        # time unseen is the frames' own (their image stamps: from the last frame with the target
        # to the newest without it), not the clock's: frames that reach the controller late (the
        # vision pipeline behind under load) would otherwise count their latency as time unseen,
        # and one or two frames without the target lose it (fault_inputs' bursts, two busy
        # processes: 'target not seen for 0.32 s', re-identified 0.06 s later). In lockstep each
        # cycle has a frame stamped now: the same.
        frames_without_target = self.last_people_stamp_s > self.last_seen_s
        unseen_s = self.last_people_stamp_s - self.last_seen_s
        if not frames_without_target or unseen_s <= self.config.lost_timeout_s + CLOCK_EPSILON_S:
            # Keep the last command through short detection gaps (eq. 9 on the last box).
            width, height = self.last_image_size
            box = self.last_target
            self._raw_v, self._raw_w = tracking_command(box.center_u_px, box.box_area_px, width, height,
                                                        self.tracking_gains)
            return
        lost_for = 'target not seen for %.2f s' % unseen_s
        if self.strategy.uses_prediction:
            self._refresh_prediction(now_s, prediction_source, force=True)
        if self.strategy.close_loss_searches and self.last_observed_distance_m < self.config.close_loss_distance_m:
            self._go(State.LOP, now_s, lost_for)
            self._enter(now_s, robot, RecoveryStep(
                State.SEARCHING, 'last observed distance %.2f m < %.2f m: searching at once'
                % (self.last_observed_distance_m, self.config.close_loss_distance_m)))
            return
        step = self.strategy.on_lost(self._context(now_s, robot))
        self._enter(now_s, robot, dataclasses.replace(step, reason='%s; %s' % (lost_for, step.reason)))

    def _lop(self, now_s, robot, prediction_source, nav: NavFeedback, scan):
        if self.last_observed_xy is None:
            return self._leave_lop(now_s, robot, prediction_source, 'no last observed position')
        distance_m = math.hypot(self.last_observed_xy[0] - robot.x_m, self.last_observed_xy[1] - robot.y_m)
        if distance_m <= self.config.lop_tolerance_m:
            return self._leave_lop(now_s, robot, prediction_source, 'LOP reached (%.2f m)' % distance_m)
        if self.machine.time_in_state_s(now_s) > self.config.lop_timeout_s:
            return self._leave_lop(now_s, robot, prediction_source, 'LOP not reached in %.1f s (%.2f m left)'
                                   % (self.config.lop_timeout_s, distance_m))
        if self.lop_via_navigation:
            if nav.goal_id == self.goal.goal_id and nav.status in (NavStatus.SUCCEEDED, NavStatus.FAILED):
                why = ('LOP reached by navigation' if nav.status == NavStatus.SUCCEEDED
                       else 'navigation to the LOP failed: %s' % (nav.reason or 'no reason given'))
                self.goal = None
                return self._leave_lop(now_s, robot, prediction_source, why)
            # Only once the robot is round what blocked eq. 10's line: from inside the door the frame hides what
            # the viewpoint would show (paper_two_corners seed 11 episode 9: turned in place to 72 deg 0.3 m short
            # of the door, saw the frame, ended the LOP, and move_base turned round once to the viewpoint: 5.5 s).
            look = None
            if self.strategy.lop_look_on_navigation and not self._lop_line_blocked(robot, scan):
                look = self._lop_look(now_s, robot, prediction_source, distance_m)
            if look is None:
                return                     # navigation drives on
            # The look takes the base from navigation, from the motion navigation left it (odometry), as
            # _brake_navigation does: from zero the turn rate ramped up over 0.4 s while v braked to a stop.
            self._cancel_goal()
            self.lop_via_navigation = False
            if math.isfinite(robot.v_mps + robot.w_radps):
                self.safety.last_v_mps, self.safety.last_w_radps = robot.v_mps, robot.w_radps
        else:
            look = self._lop_look(now_s, robot, prediction_source, distance_m)
        if look is not None:
            error_rad = wrap_angle(look - robot.yaw_rad)
            if abs(error_rad) <= LOOKED_RAD:
                return self._leave_lop(now_s, robot, prediction_source, 'looked %.0f deg %.2f m from the LOP'
                                       % (math.degrees(look), distance_m))
            if self.lop_looking is None:
                self.lop_look_in_place, self._lop_look_asked_v_mps = False, 0.0
            self.lop_looking = look
            # A forward v the safety layer stops (something ahead: the wall's corner the robot turns round) makes it
            # turn the robot away from the obstacle, against the look, every cycle the look asks for v again
            # (fresh18_t_split seed 20 episode 4: at the junction's corner the look turned 50 deg in 3.4 s, turned
            # back each time, and the target walked out of the depth range). Once stopped, the look turns in place.
            if self._lop_look_asked_v_mps > 0.0 and self.safety.last_v_mps == 0.0:
                self.lop_look_in_place = True
            v, _ = lop_command(robot, self.last_observed_xy, self.lop_gains)
            to_lop = wrap_angle(math.atan2(self.last_observed_xy[1] - robot.y_m, self.last_observed_xy[0] - robot.x_m)
                                - robot.yaw_rad)
            # Eq. 10's v on towards the LOP, never into a straight line the scan shows blocked (the door frame a
            # navigation leg was going round): there the turn is in place.
            blocked = self.config.lop_mode != 'direct' and self._lop_line_blocked(robot, scan)
            self._raw_v = 0.0 if (blocked or self.lop_look_in_place) else v * max(0.0, math.cos(to_lop))
            self._lop_look_asked_v_mps = self._raw_v
            # At the turn rate limit to the last LOOKED_RAD: eq. 10's w = error took 1.6 s to turn 56 deg.
            w_max = self.config.max_angular_radps
            self._raw_w = max(-w_max, min(w_max, error_rad * w_max / LOOKED_RAD))
            self._out.note = 'LOP: turning to look %.0f deg' % math.degrees(look)
            return
        mode = self.config.lop_mode
        if mode == 'navigation' or (mode == 'auto' and self._lop_line_blocked(robot, scan)):
            # Eq. 10 drives straight; round a door frame the planner has to take over.
            self.lop_via_navigation = True
            self._send_goal(robot, self.last_observed_xy, predicted=False)
            self._out.note = 'LOP by navigation: the straight line is blocked'
            return
        self._raw_v, self._raw_w = lop_command(robot, self.last_observed_xy, self.lop_gains)

    def _lop_look(self, now_s, robot, prediction_source, distance_m) -> Optional[float]:
        """The heading eq. 10's last stretch turns to instead of the LOP's, or None (eq. 10 as the paper's).

        For a strategy with lop_turn_distance_m (belief): within it of the LOP, driving by eq. 10, the look of
        a viewpoint the prediction chose within it of the robot, re-asked every viewpoint_period_s, once it is
        off the camera's axis by more than view_half_angle_rad; then that look (at the turn rate limit) until it
        is reached. Round a corner eq. 10 faces the corner, while the target walks off to the side: the look turns
        the camera to them as soon as the corner lets it see there, instead of after the LOP and a move_base
        goal (identity_lookalike_junction seed 15 episode 4: the target 4.8 m away, 86 deg to the side, when
        the LOP was reached; seen 2.4 s later).

        On a navigation leg to the LOP (eq. 10's line blocked: lop_via_navigation) the same look, whatever the
        distance to the LOP, for a strategy with lop_look_on_navigation, once the caller has found the line clear
        again (the robot round the door's frame): the caller then takes the base from navigation. Round a door's
        frame the LOP lies round the corner, and its distance says nothing of what the camera can see; move_base
        turns the camera only as its path turns (paper_single_corner seed 11 episode 0: the robot through the door
        at 10.5 s, facing east, the target 4 m down the south corridor; seen at 12.3 s, move_base's path turning
        it)."""
        reach_m = self.strategy.lop_turn_distance_m
        if reach_m <= 0.0 or (self.lop_via_navigation and not self.strategy.lop_look_on_navigation):
            return None
        if self.lop_looking is not None:
            return self.lop_looking    # turning to it: kept (a camera turning thins the belief, and its look moves on)
        if distance_m > reach_m and not self.lop_via_navigation:
            return None
        self._refresh_prediction(now_s, prediction_source, force=False)
        p = self.prediction
        if p is None or not p.success or p.goal_yaw_rad is None or p.goal_xy is None \
                or math.hypot(p.goal_xy[0] - robot.x_m, p.goal_xy[1] - robot.y_m) > reach_m:
            return None
        if abs(wrap_angle(p.goal_yaw_rad - robot.yaw_rad)) <= self.config.view_half_angle_rad:
            return None           # the camera looks that way already: eq. 10 on to the LOP
        return p.goal_yaw_rad

    def _lop_line_blocked(self, robot, scan) -> bool:
        """Whether eq. 10's straight line to the LOP is blocked in the scan, the target itself not
        counted: a return the map does not explain within a person's radius (+ the margin that
        gives a person's returns to that person) of the LOP is most likely the target standing
        where it was last seen (a detector miss, not an occlusion). Planning round it would turn
        the camera off the person the robot looks for (same_colour_distractor with the SSD: the
        target standing 1.2 m ahead, lost, and move_base's path round it turned the robot 34
        degrees away until the target walked off); eq. 10 faces it and the safety layer stops
        short of it."""
        dx, dy = self.last_observed_xy[0] - robot.x_m, self.last_observed_xy[1] - robot.y_m
        c, s = math.cos(robot.yaw_rad), math.sin(robot.yaw_rad)
        goal_in_robot = (c * dx + s * dy, -s * dx + c * dy)   # base_link, as Scan.points_xy
        radius_m = self.config.robot_half_width_m + self.config.clearance_margin_m
        at_lop = None
        unmapped = self._unmapped(robot, scan)
        if unmapped is not None:
            points = scan.points_xy()
            near_lop = np.hypot(points[:, 0] - goal_in_robot[0], points[:, 1] - goal_in_robot[1]) \
                <= self.config.person_radius_m + PERSON_POINTS_MARGIN_M
            at_lop = unmapped & near_lop
        return line_blocked(scan, goal_in_robot, radius_m, ignored=at_lop)

    def _brake_navigation(self, now_s, robot, scan, scale, oldest, lead_s) -> bool:
        """Navigation drives (LPP, or LOP handed to it), but an input ages (speed scale < 1): the
        robot must stop whoever drives, so the controller takes the base (cmd_vel_mux gives the
        follower priority over navigation) and brakes as it brakes its own commands, until the
        command is zero, the inputs are fresh again or the watchdog stops the robot. It brakes
        from the command the base still keeps within `handover_hold_s` of the hand-over (the mux
        holds the follower's last command that long and keeps navigation off it: fault_inputs, two
        busy processes, a depth drop-out as LOP was handed over stood 0.68 s after the last depth
        image), later from the base's own motion (odometry): silent, the controller left
        navigation's 0.6 m/s on the base until the watchdog's zero (standing 0.66 s after the last
        depth image in a lockstep chain). A robot standing has nothing to brake (the watchdog's
        stop holds it). An input that stops is stale within the slowdown's span of the braking's
        start; one that is only late (aging, never stale) gets the base back to navigation after
        that span, instead of the controller overriding navigation's path with the command it braked
        from, until the inputs are fresh again or age more than they did while late (LATE_SCALE_MARGIN
        below the lowest scale since): an input that stops then is braked for again.
        True when it published (the command is in self._out)."""
        if scale >= 1.0:
            self._nav_brake = self._nav_late_scale = None
            return False
        if self._nav_late_scale is not None and scale < self._nav_late_scale - LATE_SCALE_MARGIN:
            self._nav_brake = None                          # older than ever while late: stopping after all
        if self._nav_brake is None:
            held = self._base_cmd
            if held is not None and (held[1] != 0.0 or held[2] != 0.0) and \
                    0.0 <= now_s - held[0] <= self.config.handover_hold_s + CLOCK_EPSILON_S:
                start = (held[1], held[2])                  # the base keeps the controller's last command
            elif robot is not None and math.isfinite(robot.v_mps + robot.w_radps):
                start = (robot.v_mps, robot.w_radps)        # navigation's motion, as odometry measures it
            else:
                return False
            if abs(start[0]) < STANDING_MPS and abs(start[1]) < STANDING_RADPS:
                return False
            self._nav_brake = (now_s, start[0], start[1])
            self.safety.last_v_mps, self.safety.last_w_radps = start
        start_s, v, w = self._nav_brake
        span_s = (1.0 - self.config.input_slowdown_fraction) * max(self.watchdog.timeouts_s.values()) \
            + max(lead_s, self._lead_s) + lead_s
        if now_s - start_s > span_s + CLOCK_EPSILON_S:      # late, not stopped: navigation drives again
            self._nav_late_scale = scale if self._nav_late_scale is None else min(self._nav_late_scale, scale)
            return False
        out = self._out
        out.cmd_v_mps, out.cmd_w_radps, note = self.safety.filter(now_s, v, w, scan, scale, reaction_s=lead_s)
        out.publish_cmd = True
        out.note = '; '.join(n for n in (note, 'braking navigation: speed x%.2f: %s aging' % (scale, oldest)) if n)
        return True

    def _holds_stop(self, now_s) -> bool:
        """Idle, the controller leaves the base to other sources (rviz goals, teleoperation
        through a velocity mux): nothing in INIT, zero velocity for `stop_hold_s` after
        entering STOPPED (the robot brakes at once), then nothing."""
        return self.state == State.STOPPED and \
            self.machine.time_in_state_s(now_s) <= self.config.stop_hold_s + CLOCK_EPSILON_S

    def _navigation_drives(self) -> bool:
        return self.state == State.LPP or (self.state == State.LOP and self.lop_via_navigation)

    def _leave_lop(self, now_s, robot, prediction_source, why):
        if self.lop_via_navigation:
            self._cancel_goal()
        if self.strategy.uses_prediction and (self.strategy.fresh_prediction_each_step
                                              or not (self.prediction and self.prediction.success)):
            self._refresh_prediction(now_s, prediction_source, force=True)
        step = self.strategy.after_lop(self._context(now_s))
        self._enter(now_s, robot, dataclasses.replace(step, reason='%s; %s' % (why, step.reason)))

    def _lpp(self, now_s, robot, prediction_source, nav: NavFeedback):
        if nav.goal_id == self.goal.goal_id and nav.status in (NavStatus.SUCCEEDED, NavStatus.FAILED):
            why = ('goal reached' if nav.status == NavStatus.SUCCEEDED
                   else 'navigation failed: %s' % (nav.reason or 'no reason given'))
            return self._leave_goal(now_s, robot, why, cancel=False, prediction_source=prediction_source)
        if self.machine.time_in_state_s(now_s) > self.config.lpp_timeout_s:
            return self._leave_goal(now_s, robot, 'goal not reached in %.1f s' % self.config.lpp_timeout_s,
                                    cancel=True, prediction_source=prediction_source)
        # Re-ask the predictor as the prediction may change, and re-send a goal that moved.
        if self._refresh_prediction(now_s, prediction_source, force=False):
            if self.strategy.replans_viewpoint and not self.prediction.success and not self.prediction.unanswered:
                # The belief the viewpoint came from is refuted (the camera saw where it was without
                # the target): driving on looks where the target is not (a ROS run drove 24 s back
                # towards the start after "belief refuted"). A slow answer is no verdict.
                return self._leave_goal(now_s, robot, 'viewpoint dropped', cancel=True)
            goals = self.prediction.ranked_goals() if self.prediction.success else ()
            if self.goal_index < len(goals):
                goal_xy = goals[self.goal_index]
                yaw = self.prediction.goal_yaw_rad
                turned = yaw is not None and abs(wrap_angle(yaw - self.goal.yaw_rad)) \
                    > self.config.goal_update_yaw_rad
                if turned or math.hypot(goal_xy[0] - self.goal.x_m, goal_xy[1] - self.goal.y_m) \
                        > self.config.goal_update_distance_m:
                    self._send_goal(robot, goal_xy)
        self._raw_v = self._raw_w = 0.0

    def _leave_goal(self, now_s, robot, why, cancel, prediction_source=None):
        if cancel:
            self._cancel_goal()
        self.goals_tried += 1
        if self.strategy.fresh_prediction_each_step:
            self._refresh_prediction(now_s, prediction_source, force=True)
        step = self.strategy.after_goal(self._context(now_s))
        self._enter(now_s, robot, dataclasses.replace(step, reason='%s; %s' % (why, step.reason)))

    def _search(self, now_s, scan):
        searched_s = self.machine.time_in_state_s(now_s)
        if searched_s > self.config.search_timeout_s:
            self._go(State.STOPPED, now_s, 'target not found after searching %.1f s' % searched_s)
            self._raw_v = self._raw_w = 0.0
            return
        front_m, _ = clearances_m(scan, self.config.robot_half_width_m)
        self._raw_v, self._raw_w = self.searcher.command(now_s, front_m)

    def _people_around(self, now_s, robot, scan):
        """The people predicted round the robot (camera tracks and moving scan blobs), robot frame."""
        if robot is None:
            return None
        pose = (robot.x_m, robot.y_m, robot.yaw_rad)
        if self.scan_movers is not None and scan is not None and scan.stamp_s > self.last_scan_stamp_s:
            self.last_scan_stamp_s = scan.stamp_s
            points = scan.points_xy()
            explainer = self.map_explainer    # one read: a node's /map callback may replace it
            if explainer is not None:
                # Not the map's walls: a walker 0.25 m off a wall is one blob with it otherwise, too
                # wide for a person (corner_occluder episode 28: unseen until 0.1 m away).
                points = points[explainer.unmapped(points, pose)]
            self.scan_movers.update(scan.stamp_s, pose, points)
        movers = self.person_tracks.current(now_s) + (self.scan_movers.current() if self.scan_movers else [])
        return to_robot_frame(movers, pose)

    def _pause_navigation_for_people(self, now_s, robot, scan):
        """While navigation drives, a person predicted to come too close makes the controller
        command zero (over navigation, through the velocity mux). The controller does not see
        navigation's command: it judges navigation speeding up from the measured speed to
        max_linear_mps (at max_linear_accel_mps2) on the measured turn. Judged at the measured
        speed alone, a pause would end as soon as the robot stood (a standing robot meets nobody)
        and navigation would creep on into the person, pause after pause.

        Only walkers (WALKING_MPS or faster) pause it: yielding lets a walker pass, but a person
        standing will not, and a pause judged on the straight line ahead never ends while navigation
        would steer round them as round any obstacle of the scan. (A corridor bystander 0.4 m to
        the side of the straight line held the robot in LPP for 60 s in a follow_distractors run.)
        Except at arm's length: anyone, standing too (a scan return the map does not explain or a
        predicted person within arm_length_m of the footprint, on any side), pauses it as the safety
        layer stops the controller's own commands (corner_occluder episode 29: navigation drove off
        at 0.03-0.15 m/s from a walker waiting 0.03 m behind the robot, as they set off past it)."""
        people = self._people_around(now_s, robot, scan)
        lim = self.safety.limits
        if scan is not None and lim.arm_length_m > 0.0:
            points = scan.points_xy()
            unknown = self._unmapped(robot, scan, people)
            unknown = unknown if unknown is not None else np.zeros(len(points), dtype=bool)
            close_m, x, y = arm_length_clearance(points, unknown, people, lim.robot_half_width_m)
            if close_m < lim.arm_length_m:
                self._out.publish_cmd = True
                self._out.cmd_v_mps, self._out.cmd_w_radps = self.safety.stop(now_s)
                self._out.note = 'navigation paused: someone %.2f m away at (%.1f, %.1f) m' % (max(close_m, 0.0), x, y)
                return
        if people is None or not len(people):
            return
        people = people[np.hypot(people[:, 2], people[:, 3]) >= WALKING_MPS]
        if not len(people):
            return
        v_mps = robot.v_mps if robot.v_mps < 0.0 else max(robot.v_mps, lim.max_linear_mps)
        scale, who = yield_scale(v_mps, robot.w_radps, people, lim.robot_half_width_m,
                                 lim.person_clearance_m, lim.crossing_horizon_s, v0_mps=robot.v_mps,
                                 accel_mps2=lim.max_linear_accel_mps2, decel_mps2=lim.max_linear_decel_mps2)
        if scale < 1.0:
            self._out.publish_cmd = True
            self._out.cmd_v_mps, self._out.cmd_w_radps = self.safety.stop(now_s)
            self._out.note = 'navigation paused: yielding for a person at (%.1f, %.1f) m' % (
                people[who, 0], people[who, 1])
            return
        if lim.approach_limit and robot.v_mps >= 0.0:
            # The approach limit (crossing.approach_speed_limit) on the speed navigation may have by
            # the time the next command reaches the base: over it, pause (navigation's speed is not
            # the controller's to scale; it speeds up again from standing, pause after pause).
            limit_mps, who = approach_speed_limit(people, lim.robot_half_width_m, lim.person_clearance_m,
                                                  lim.max_linear_decel_mps2, self._lead_s)
            if robot.v_mps + lim.max_linear_accel_mps2 * self._lead_s > limit_mps:
                self._out.publish_cmd = True
                self._out.cmd_v_mps, self._out.cmd_w_radps = self.safety.stop(now_s)
                self._out.note = 'navigation paused: a walker approaching at (%.1f, %.1f) m allows %.2f m/s' % (
                    people[who, 0], people[who, 1], limit_mps)

    def _resume(self, now_s, robot):
        """Back to the state a watchdog stop interrupted, its inputs being fresh again."""
        state, goal_xy = self.interrupted
        self.interrupted = None
        why = 'inputs fresh again: resuming %s' % state.name
        if state == State.LPP and goal_xy is not None:
            self._enter(now_s, robot, RecoveryStep(State.LPP, why, goal_xy))
        elif state == State.SEARCHING:
            self._enter(now_s, robot, RecoveryStep(State.SEARCHING, why))
        elif state in (State.TRACKING, State.LOP):
            self._go(state, now_s, why)
            self.lop_via_navigation = False

    def _clock_jumped_back(self, now_s):
        """Stop, and forget the timeline before the jump: its sightings, LOP, prediction and the people
        tracked round the robot (camera tracks, scan movers). A follower that
        was following or recovering (or stopped by the watchdog) then looks for the target as a respawned
        one does (_look_after_jump): a bag played again must not leave the robot waiting for ever."""
        why = 'clock jumped back by %.2f s' % (self.latest_now_s - now_s)
        self.machine.entered_s = min(self.machine.entered_s, now_s)
        active = self.state not in (State.INIT, State.STOPPED) or self.interrupted is not None
        self.after_jump = (now_s, None) if active else self.after_jump
        if self.state not in (State.INIT, State.STOPPED):
            self._cancel_goal()
            self._go(State.STOPPED, now_s, why)
        self.safety.stop(now_s)
        self.cycle_period.reset()
        self.watch_period.reset()
        self.last_people_stamp_s = -math.inf
        # The people round the robot belong to the old timeline too: with the scan's stamp latched,
        # the scan movers were not updated again until the clock passed the jump, and a walker seen
        # before it stood "at arm's length" for that long (fault_time_jump: 18 s standing, someone
        # 0.16 m away at (0.7, 0.0) m, after a 20 s jump).
        self.last_scan_stamp_s = -math.inf
        self.person_tracks = PersonTracks(radius_m=self.config.person_radius_m)
        self.scan_movers = ScanMovers(radius_m=self.config.person_radius_m) if self.config.scan_movers else None
        self.last_seen_s = None
        self.last_observed_xy = None
        self.last_observed_distance_m = math.inf
        self._reset_recovery()
        self.interrupted = None
        self._out.note = why

    def _look_after_jump(self, now_s, robot):
        """Stopped by a clock jump, with fresh inputs again: the target re-identified tracks (update()); not
        in view for `restart_search_after_s` of fresh inputs, it is searched for, as by a respawned
        controller (the sightings, the LOP and the prediction belong to the old timeline: there is nothing
        to resume). Before, the robot waited for a re-identification for ever (fault_time_jump under a
        stricter identifier: the target stood close in front of it, legs below the image)."""
        jumped_s, fresh_s = self.after_jump
        if self.state != State.STOPPED or self.interrupted is not None:
            self.after_jump = None          # re-identified, or a later stop of its own
            return
        fresh_s = now_s if fresh_s is None else fresh_s
        self.after_jump = (jumped_s, fresh_s)
        if now_s - fresh_s >= self.config.restart_search_after_s - CLOCK_EPSILON_S:
            self.after_jump = None
            self._enter(now_s, robot, RecoveryStep(
                State.SEARCHING, 'clock jumped back %.1f s ago; target not in view for %.1f s: searching'
                % (now_s - jumped_s, now_s - fresh_s)))

    # ------------------------------------------------------------------ helpers
    def _enter(self, now_s, robot, step: RecoveryStep):
        """Take the recovery step chosen by the strategy (or by the 1 m rule)."""
        self._go(step.state, now_s, step.reason)
        self.lop_via_navigation, self.lop_looking = False, None
        if step.state == State.LPP:
            self.goal_index = self.strategy.goal_index(self.goals_tried)
            self._send_goal(robot, step.goal_xy)
        elif step.state == State.SEARCHING:
            width = self.last_image_size[0]
            turn_left = self.last_target is None or self.last_target.center_u_px <= 0.5 * width
            self.searcher.start(now_s, turn_left)
        self._raw_v = self._raw_w = 0.0

    def _go(self, state, now_s, reason):
        self._out.transitions.append(self.machine.go(state, now_s, reason))

    def _send_goal(self, robot, goal_xy, predicted=True):
        yaw = self._goal_heading(robot, goal_xy) if predicted else \
            math.atan2(goal_xy[1] - robot.y_m, goal_xy[0] - robot.x_m)
        self.goal = NavGoal(self.next_goal_id, float(goal_xy[0]), float(goal_xy[1]), yaw)
        self.next_goal_id += 1
        if predicted:
            self.last_predicted_xy = (float(goal_xy[0]), float(goal_xy[1]))
        self._out.nav_goal = self.goal

    def _goal_heading(self, robot, goal_xy) -> float:
        """Arrive looking where the target is walking: along the end of the predicted path
        when the goal is its end, else along LOP -> goal, else along robot -> goal."""
        usable = self.prediction is not None and self.prediction.success
        if usable and self.prediction.goal_yaw_rad is not None and self.prediction.goal_xy is not None \
                and math.dist(self.prediction.goal_xy, goal_xy) < 0.5:
            return self.prediction.goal_yaw_rad    # a viewpoint's look direction
        path = self.prediction.path_xy if usable else ()
        if len(path) >= 2 and math.dist(path[-1], goal_xy) < 0.5:
            end = path[-1]
            for before in reversed(path[:-1]):
                if math.dist(before, end) > 0.05:
                    return math.atan2(end[1] - before[1], end[0] - before[0])
        start = self.last_observed_xy
        if start is not None and math.dist(start, goal_xy) > 0.5:
            return math.atan2(goal_xy[1] - start[1], goal_xy[0] - start[0])
        return math.atan2(goal_xy[1] - robot.y_m, goal_xy[0] - robot.x_m)

    def _cancel_goal(self):
        if self.goal is not None:
            self._out.cancel_nav = True
            self._out.nav_goal = None
            self.goal = None

    def _refresh_prediction(self, now_s, source: PredictionSource, force: bool) -> bool:
        """Update self.prediction from `source`; True when a new one was taken."""
        if source is None:
            return False
        if isinstance(source, Prediction):
            if source.stamp_s < now_s - self.config.prediction_max_age_s or source is self.prediction:
                return False
            self.prediction = source
            return True
        period_s = self.config.viewpoint_period_s if self.strategy.replans_viewpoint \
            else self.config.repredict_period_s
        if not force and now_s - self.prediction_asked_s < period_s:
            return False
        self.prediction_asked_s = now_s
        try:
            result = source(now_s)
        except Exception as exc:  # a foreign predictor's bug must not take the controller down
            result = Prediction.failure(now_s, 'predictor raised %s: %s' % (type(exc).__name__, exc))
        if result is None:
            result = Prediction.failure(now_s, 'predictor returned nothing')
        previous = self.prediction
        if result.unanswered and previous is not None and previous.success \
                and previous.stamp_s >= now_s - self.config.prediction_max_age_s:
            # A predictor too slow to answer this once is not a verdict: keep its last answer
            # while it is fresh (a belief's viewpoint, the paper's LPP), rather than search.
            return False
        self.prediction = result
        return True

    def _remember_target(self, stamp_s, target: TargetObservation, robot: Optional[RobotPose]):
        self.last_seen_s = stamp_s
        self.last_target = target
        if target.position_xy is not None and all(math.isfinite(c) for c in target.position_xy):
            self.last_observed_xy = (float(target.position_xy[0]), float(target.position_xy[1]))
            if math.isfinite(target.distance_m):
                self.last_observed_distance_m = float(target.distance_m)
            elif robot is not None:
                self.last_observed_distance_m = math.hypot(self.last_observed_xy[0] - robot.x_m,
                                                           self.last_observed_xy[1] - robot.y_m)

    def _reset_recovery(self):
        self.lop_via_navigation, self.lop_looking = False, None
        self.prediction = None
        self.prediction_asked_s = -math.inf
        self.goal = None
        self.goals_tried = self.goal_index = 0

    def _context(self, now_s, robot=None) -> RecoveryContext:
        return RecoveryContext(now_s, self.prediction, self.goals_tried, self.config.confidence_threshold,
                               self.config.max_viewpoints, self.last_observed_xy,
                               None if robot is None else (robot.x_m, robot.y_m))

    def _finish(self, now_s) -> ControlOutput:
        out = self._out
        if not self._navigation_drives():
            self._nav_brake = self._nav_late_scale = None
            if out.publish_cmd:      # the controller's own command (braking navigation's is not a hand-over)
                self._base_cmd = (now_s, out.cmd_v_mps, out.cmd_w_radps)
        out.state, out.previous_state, out.reason = self.state, self.machine.previous, self.machine.reason
        out.target_visible = (self.state == State.TRACKING and self.last_seen_s is not None
                              and now_s - self.last_seen_s <= self.config.lost_timeout_s + CLOCK_EPSILON_S)
        out.last_observed_xy = self.last_observed_xy
        out.last_predicted_xy = self.last_predicted_xy
        out.goal_xy = self.goal.xy if (self.goal is not None and self._navigation_drives()) else None
        seen_recently = out.target_visible or self.last_seen_s is None
        out.time_lost_s = 0.0 if seen_recently else now_s - self.last_seen_s
        out.time_in_state_s = self.machine.time_in_state_s(now_s)
        return out
