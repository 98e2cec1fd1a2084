"""The whole follower in lockstep with the simulator, without ROS.

``FollowerPipeline`` is a lockstep Policy that runs, on each simulated frame, the
same cores as the ROS nodes, built from the same ``config/*.yaml`` files (with
config/sim_world.yaml laid over them, as sim.launch does, and the robot profile overlay
when one is chosen):

    camera frame -> detector (ground_truth: the anonymous boxes, degraded; ssd: the SSD on the
    rendered image) and tracker, the node's own steps built from config/person_detector.yaml by the
    node's builder (detector_config.detection_steps_from_params -> detector_flow.DetectionSteps),
    scheduled on the stepped clock as the node's threads schedule them (NewestFrameDetection): the
    newest frame whenever the detector is free, each detection taking 1 / ``detector_rate_hz`` of sim
    time, its boxes carried by the optical flow into the newest frames in between
    -> HSV identification on the image + depth position in the map -> predictor history
    -> FollowerController (state machine, eq. 9/10, safety) -> Navigator (costmap,
    global planner, DWA) when the controller sends an LPP goal -> (v, w)

The pipeline sees only the sensors (lockstep.Observation) and the robot's own setup
(lockstep.RobotSetup). Localization is exact by default (the simulator's map -> odom);
with ``localizer='pf'`` the pipeline runs follower_nav's particle-filter core
(``Localizer``, follower_nav's config/localizer.yaml, as its nodes/localizer) on the odometry and the
scans instead, started at the robot's start pose, and reports its pose estimate so that
the judge measures the localization error against the truth. It reports what it decided (the
identifier's choice per frame, transitions, goals, predictions) to a sink.

``run_episode`` is the harness: it runs one scenario, records the truth beside the
pipeline's outputs in an EpisodeRecord, and has the judge (evaluation/judge.py)
measure it.
"""
import copy
import math
import os
import time
from dataclasses import dataclass, field, replace
from typing import Optional

import numpy as np
import yaml

from follower_nav import config_files as nav_config_files
from follower_nav.localization import Localizer, compose, read_localizer_params
from follower_nav.map_io import load_map
from follower_nav.navigator import NavState, build_navigator, read_navigation_params
from follower_nav.ros_params import dict_getter, read_config
from person_follower.control.controller import ControllerConfig, FollowerController
from person_follower.control.interfaces import (NavFeedback, NavStatus, PeopleFrame, RobotPose, Scan, State,
                                                TargetObservation)
from person_follower.evaluation.judge import at_destination, judge_choice, judge_episode
from person_follower.evaluation.metrics import Choice, EpisodeRecord, LabelledBox
from person_follower.perception.detector import GroundTruthDetector
from person_follower.perception.detector_config import (detection_steps_from_params, detector_from_params,
                                                        params_from_config)
from person_follower.perception.detector_flow import NewestFrameDetection
from person_follower.perception.identification_config import identification_from_config
from person_follower.perception.identifier import controller_gates
from person_follower.perception.position import CameraIntrinsics, optical_frame_in_map
from person_follower.prediction.belief import scan_view, view_from_camera
from person_follower.prediction.belief_cache import BeliefPredictionCache
from person_follower.prediction.online import (online_predictor_from_params, to_control_prediction,
                                               trajectory_predictor_params)
from person_follower.simulation.lockstep import LockstepRunner, Policy

CONFIG_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'config')
PROFILES = ('default', 'natural')                   # robot profiles: config/robot_<name>.yaml overlays
SIM_WORLD = 'sim_world'                             # config/sim_world.yaml: the simulator's world, laid under a profile
LOCALIZERS = ('exact', 'pf')                        # the simulator's map -> odom, or follower_nav's particle filter
DETECTORS = ('ground_truth', 'ssd')                # the simulator's anonymous boxes, or the SSD on the image
BASE_PROFILE_KEYS = ('max_linear_mps', 'max_angular_radps', 'max_linear_accel_mps2', 'max_angular_accel_radps2')


def config_path(name, config_dir=None):
    """config/<name>.yaml of person_follower, or of follower_nav for its nodes (move_base, localizer,
    ...); from config_dir when given, where follower_nav's files may be left out (the package's then)."""
    if config_dir:
        path = os.path.join(config_dir, name + '.yaml')
        if name not in nav_config_files.NODES or os.path.isfile(path):
            return path
    if name in nav_config_files.NODES:
        return nav_config_files.config_path(name)
    return os.path.join(CONFIG_DIR, name + '.yaml')


def load_config(name, config_dir=None):
    with open(config_path(name, config_dir)) as f:
        return yaml.safe_load(f)


def merge_overlay(base, overlay):
    """``base`` with the keys of ``overlay`` replacing its own, nested mappings merged (a copy)."""
    merged = copy.deepcopy(base)
    for key, value in (overlay or {}).items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge_overlay(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def load_profile(name, config_dir=None):
    """The overlay of a robot profile: {node name: {key: value}}; {} for 'default'."""
    if name in (None, '', 'default'):
        return {}
    if name not in PROFILES:
        raise ValueError('unknown robot profile %r, expected one of %s' % (name, ', '.join(PROFILES)))
    return load_config('robot_' + name, config_dir) or {}


def load_sim_world(config_dir=None):
    """The simulated world's overlay: config_dir's sim_world.yaml, or the package's when config_dir
    has none (a config folder copied before the file existed, or one with only the nodes' files)."""
    if config_dir and not os.path.isfile(os.path.join(config_dir, SIM_WORLD + '.yaml')):
        config_dir = None
    return load_config(SIM_WORLD, config_dir) or {}


def profile_base(robot_spec, profile):
    """The scenario's robot spec with the profile's base limits (its ``simulator: robot_*`` keys)."""
    values = {key: profile.get('simulator', {}).get('robot_' + key) for key in BASE_PROFILE_KEYS}
    changes = {key: float(value) for key, value in values.items() if value}
    return replace(robot_spec, **changes) if changes else robot_spec


@dataclass
class PipelineOptions:
    strategy: str = 'paper'
    model: str = 'lr'
    profile: str = 'default'            # robot profile (PROFILES): config overlay for base and planners
    localizer: str = 'exact'            # LOCALIZERS: exact map -> odom, or the particle filter ('pf')
    detector_miss_rate: float = 0.0
    detector_jitter_px: float = 2.0
    detector_false_positive_rate: float = 0.0
    detector: str = 'ground_truth'      # DETECTORS
    detector_rate_hz: float = 0.0       # detections per second of sim time, each on the newest frame and ready
    #                                     1 / rate later, the flow in between (0: every frame, no latency)
    control_every_frames: int = 1       # controller cycles per camera frame
    nav_period_s: Optional[float] = None   # navigator cycle, s (None: 1 / move_base's controller_frequency_hz)
    config_dir: Optional[str] = None
    seed: int = 0                       # the episode's seed: detector noise and the random search
    on_transition: Optional[object] = None   # callable(Transition) for live printing
    extra: dict = field(default_factory=dict)


@dataclass
class CameraFrame:
    """One camera frame as the robot has it: images, the ground_truth backend's anonymous
    boxes, and where the camera was (its pose in the map, from localization)."""
    time_s: float
    image: np.ndarray
    depth: Optional[np.ndarray]
    boxes: list
    robot_pose: tuple                   # (x, y, yaw) of base_link in the map
    camera_to_map: tuple                # (translation xyz, quaternion xyzw) of the optical frame


def episode_detector_params(options, detector_params):
    """The detector node's parameters for an episode (the one place the backend is chosen): ``ssd`` as
    configured, or ``ground_truth`` with the evaluation's degradations and the episode's seed in place
    of the ``gt_*`` keys and ``seed`` (as sim.launch's gt_miss_rate / gt_jitter_px / seed args replace
    them); the node's other keys (gt_min_visible_fraction, the tracker, the flow) as configured."""
    if options.detector == 'ssd':
        return replace(detector_params, backend='ssd')
    return replace(detector_params, backend='ground_truth', gt_miss_rate=options.detector_miss_rate,
                   gt_jitter_px=options.detector_jitter_px,
                   gt_false_positive_rate=options.detector_false_positive_rate, seed=options.seed)


def build_detector(options, detector_params):
    """The episode's detector backend alone, built as the node builds it (detector_from_params)."""
    return detector_from_params(episode_detector_params(options, detector_params))


class StackConfig:
    """Every core's parameters from config/*.yaml with the simulated world's overlay
    (config/sim_world.yaml, as sim.launch loads it) and the robot profile laid over them."""

    def __init__(self, options):
        cfg = options.config_dir
        profile = merge_overlay(load_sim_world(cfg), load_profile(options.profile, cfg))
        self.profile = profile
        self.identifier = merge_overlay(load_config('target_identifier', cfg), profile.get('target_identifier'))
        if options.detector not in DETECTORS:
            raise ValueError('detector must be one of %s, got %r' % (', '.join(DETECTORS), options.detector))
        self.detector = params_from_config(merge_overlay(load_config('person_detector', cfg),
                                                         profile.get('person_detector')))
        self.predictor = trajectory_predictor_params(   # as nodes/trajectory_predictor, the episode's model
            merge_overlay(load_config('trajectory_predictor', cfg), profile.get('trajectory_predictor')), options.model)
        self.navigation = merge_overlay(load_config('move_base', cfg), profile.get('move_base'))
        frequency_hz = read_navigation_params(dict_getter(self.navigation)).navigator.controller_frequency_hz
        self.nav_period_s = options.nav_period_s or 1.0 / frequency_hz
        if options.localizer not in LOCALIZERS:
            raise ValueError('localizer must be one of %s, got %r' % (', '.join(LOCALIZERS), options.localizer))
        self.localizer = merge_overlay(load_config('localizer', cfg), profile.get('localizer'))
        controller_values = merge_overlay(load_config('follower_controller', cfg), profile.get('follower_controller'))
        controller_values['strategy'] = options.strategy
        controller_values['random_seed'] = int(options.seed) & 0x7FFFFFFF
        self.controller = read_config(ControllerConfig, controller_values, required=True)   # as the node


class FollowerPipeline(Policy):
    """Perception, prediction, control and navigation cores driven by the lockstep runner.

    ``sink`` receives what the stack decided: add_choice, add_transition, add_goal and
    the ``predictions`` list (an EpisodeRecord does).
    """

    def __init__(self, options, sink=None):
        self.options = options
        self.config = StackConfig(options)
        self.sink = sink if sink is not None else EpisodeRecord('')

    def reset(self, setup):
        o = self.options
        self.setup = setup
        rate = o.detector_rate_hz
        self.detection = NewestFrameDetection.of(   # the node's steps, on the stepped clock
            detection_steps_from_params(episode_detector_params(o, self.config.detector)),
            1.0 / rate if rate > 0 else 0.0)
        self.detector, self.tracker = self.detection.detector, self.detection.tracker
        self.identifier_params, self.identification = identification_from_config(self.config.identifier)
        self.online = online_predictor_from_params(self.config.predictor)
        # The node's policy for the belief's prediction: refreshed on its period while lost and unseen,
        # a request answered with the latest when fresh enough (prediction/belief_cache.py).
        self.belief_cache = BeliefPredictionCache(self.config.predictor.belief_predict_rate_hz)
        self.target_seen = False
        occupancy = load_map(setup.map_path)
        self.online.set_map(occupancy)
        self.controller = FollowerController(self.config.controller)
        self.controller.set_map(occupancy)          # as the node takes /map
        self.navigator = build_navigator(occupancy, self.config.navigation)
        cam = setup.camera
        self.intrinsics = CameraIntrinsics(cam.fx, cam.fy, cam.cx, cam.cy, width=cam.width, height=cam.height)
        self.people_frame = None
        self.scan = None
        self.command = (0.0, 0.0)
        self.nav_goal_id = -1
        self.last_nav_s = -math.inf
        self.nav_command = (0.0, 0.0)
        self.frame_count = 0
        self.last_output = None
        self.last_choice = None
        self.localizer = self.build_localizer(occupancy, setup) if o.localizer == 'pf' else None

    def build_localizer(self, occupancy, setup):
        """The localizer node's core from follower_nav's config/localizer.yaml, started where the robot starts
        (as the launch files give it the scenario's start) with the configured spread."""
        params, tolerance_s, covariance = read_localizer_params(dict_getter(self.config.localizer))
        localizer = Localizer(occupancy, params, tolerance_s, np.random.default_rng([self.options.seed, 0x10CA1]))
        localizer.set_initial_pose(setup.base.start, covariance, (0.0, 0.0, 0.0))   # odometry starts at zero
        return localizer

    # -- helpers -------------------------------------------------------------------------
    def robot_pose(self, observation):
        """map -> base_link: map -> odom (the simulator's, or the particle filter's fed this
        tick's scan) composed with the odometry."""
        if self.localizer is None:
            return compose(observation.map_to_odom, observation.odom_pose)
        if observation.scan is not None:
            lidar = self.setup.lidar
            self.localizer.update(observation.time_s, observation.odom_pose, observation.scan, lidar.angles(),
                                  (lidar.x_offset_m, 0.0, 0.0), lidar.range_min_m, lidar.range_max_m)
        pose = compose(self.localizer.map_to_odom, observation.odom_pose)
        self.sink.add_pose_estimate(observation.time_s, pose)
        return pose

    def camera_to_map(self, pose):
        """(translation, quaternion) of the optical frame in the map for base_link at pose."""
        cam = self.setup.camera
        x, y, yaw = pose
        return optical_frame_in_map((x + cam.x_offset_m * math.cos(yaw), y + cam.x_offset_m * math.sin(yaw)),
                                    cam.height_m, yaw)

    def expected_gates(self):
        """The controller's gates for the identifier while the target is lost (as nodes/target_identifier)."""
        out = self.last_output
        if out is None or out.target_visible:
            return ()
        p = self.identifier_params
        return controller_gates(out.last_observed_xy, out.last_predicted_xy, out.time_lost_s,
                                p.state_gate_radius_m, p.max_target_speed_mps)

    def perceive(self, frame, detections):
        """One camera frame's tracked boxes through identification; returns the target or None."""
        t = frame.time_s
        people, target_index = self.identification.process(
            frame.image, frame.depth, detections, self.intrinsics, frame.camera_to_map, t, self.expected_gates())
        target = None
        box = xy = None
        if target_index >= 0:
            person = people[target_index]
            det = person.detection
            box = (det.u_min, det.v_min, det.u_max, det.v_max)
            if person.position_map is not None:
                xy = (float(person.position_map[0]), float(person.position_map[1]))
            distance = person.estimate.distance_m if person.estimate is not None else float('nan')
            target = TargetObservation(det.center[0], float(det.area_px), xy, distance)
        located = tuple((p.detection.track_id, float(p.position_map[0]), float(p.position_map[1]))
                        for p in people if p.position_map is not None)
        self.people_frame = PeopleFrame(t, target, self.intrinsics.width, self.intrinsics.height, located)
        view = None       # a belief predictor thins its belief where a frame without the target looked
        if target is None and frame.depth is not None and self.online.keeps_belief:
            i = self.intrinsics
            # The people the frame showed but did not identify: as the node passes them on (FrameVerdict).
            others = [p.position_map[:2] for p in people if p.position_map is not None]
            pred = self.config.predictor     # the depth band and column step as the node reads them
            view = view_from_camera(t, frame.depth, i.fx, i.cx, i.cy, *frame.camera_to_map, pred.view_band_rows,
                                    pred.view_column_step, people_xy=others, fy=i.fy)
        self.target_seen = target is not None
        if self.target_seen:
            self.belief_cache.target_seen()
        self.online.observe(t, t, xy if target is not None else None, view)
        self.last_choice = Choice(t, box, xy)
        self.sink.add_choice(t, box, xy)
        return target

    def belief_prediction(self, now_s):
        """The online predictor's prediction, kept by the belief cache as nodes/trajectory_predictor keeps it."""
        result = self.online.predict(now_s)
        if self.online.keeps_belief:
            self.belief_cache.store(result, now_s, self.online.predictor.active)
        return result

    def refresh_belief(self, now_s):
        """The node's belief timer on the stepped clock: recompute while the belief is active and the target unseen."""
        if self.online.keeps_belief and self.belief_cache.refresh_due(now_s) and self.online.predictor.active \
                and not self.target_seen:
            self.belief_prediction(now_s)

    def predict(self, now_s):
        """The controller's request, answered as the node's ~predict answers it."""
        result = None
        if self.online.keeps_belief:
            result = self.belief_cache.answer(now_s, self.online.predictor.active)
        if result is None:
            result = self.belief_prediction(now_s)
        prediction = to_control_prediction(result, now_s)
        if prediction.success:
            self.sink.predictions.append((now_s, list(prediction.path_xy), prediction.goal_xy))
        return prediction

    def update_costmap(self, pose):
        """Every scan into the navigator's costmap through ``Navigator.on_scan``, as nodes/move_base feeds
        each scan, with a goal or without, from the laser's pose in the map."""
        scan = self.scan
        x, y, yaw = pose
        laser_pose = (x + scan.origin_x_m * math.cos(yaw), y + scan.origin_x_m * math.sin(yaw), yaw)
        self.navigator.on_scan(laser_pose, scan.ranges_m, scan.angle_min_rad, scan.angle_increment_rad,
                               scan.range_min_m, scan.range_max_m)

    def nav_feedback(self):
        state = self.navigator.state
        if state in (NavState.ACTIVE, NavState.RECOVERING):
            status = NavStatus.ACTIVE
        elif state == NavState.SUCCEEDED:
            status = NavStatus.SUCCEEDED
        elif state == NavState.ABORTED:
            status = NavStatus.FAILED
        else:
            status = NavStatus.IDLE
        return NavFeedback(status, self.nav_goal_id, self.navigator.reason)

    @property
    def state(self):
        return self.controller.state

    @property
    def learning_target(self):
        return self.controller.state == State.INIT

    # -- the policy ----------------------------------------------------------------------
    def act(self, observation):
        t = observation.time_s
        pose = self.robot_pose(observation)
        if observation.scan is not None:
            lidar = self.setup.lidar
            self.scan = Scan(t, observation.scan, float(lidar.angles()[0]), 2.0 * math.pi / lidar.beams,
                             lidar.range_min_m, lidar.range_max_m, lidar.x_offset_m)
            self.update_costmap(pose)
            if self.online.keeps_belief:     # as nodes/trajectory_predictor's on_scan: the laser's pose in the map
                x, y, yaw = pose[:3]
                s = self.scan
                self.online.observe_scan(scan_view(
                    t, s.ranges_m, s.angle_min_rad, s.angle_increment_rad, s.range_min_m, s.range_max_m,
                    (x + s.origin_x_m * math.cos(yaw), y + s.origin_x_m * math.sin(yaw), yaw)))
        new_frame = observation.image is not None
        if new_frame:
            if isinstance(self.detector, GroundTruthDetector):
                self.detector.set_ground_truth(observation.boxes or [])
            frame = CameraFrame(t, observation.image, observation.depth, observation.boxes or [], pose,
                                self.camera_to_map(pose))
            for seen, detections in self.detection.step(frame, observation.image, t):
                self.perceive(seen, detections)
                self.frame_count += 1

        self.refresh_belief(t)
        if new_frame and self.frame_count % self.options.control_every_frames == 0:
            robot = RobotPose(t, *pose, *observation.odom_velocity)
            out = self.controller.update(t, robot, self.people_frame, self.predict, self.nav_feedback(), self.scan)
            self.last_output = out
            for change in out.transitions:
                self.sink.add_transition(change.stamp_s, change.previous.name, change.current.name, change.reason)
                if self.options.on_transition is not None:
                    self.options.on_transition(change)
            if out.cancel_nav:
                self.navigator.cancel()
            if out.nav_goal is not None:
                goal = out.nav_goal
                self.navigator.set_goal((goal.x_m, goal.y_m, goal.yaw_rad), t)
                self.nav_goal_id = goal.goal_id
                self.sink.add_goal(t, goal.xy, out.state.name, out.reason)
            self.command = (out.cmd_v_mps, out.cmd_w_radps) if out.publish_cmd else None

        if self.command is None:            # LPP: navigation drives
            period_s = self.config.nav_period_s
            if t - self.last_nav_s >= period_s - 1e-9:
                dt = t - self.last_nav_s if math.isfinite(self.last_nav_s) else period_s
                self.last_nav_s = t
                cmd = self.navigator.step(pose, observation.odom_velocity, t, dt)
                self.nav_command = (cmd.v_mps, cmd.w_radps)
            return self.nav_command
        return self.command


def labelled(truth_boxes):
    """The renderer's truth boxes as the judge's labelled boxes."""
    return [LabelledBox(b.person_id, bool(b.is_target), (b.u_min, b.v_min, b.u_max, b.v_max), b.visible_fraction)
            for b in truth_boxes]


class TruthRecorder:
    """The harness's observer: the world's truth into the record, and the judge's online view
    (the latest verdict), so that an episode can end as soon as it has been decided."""

    def __init__(self, record):
        self.record = record
        self.truth_boxes = None
        self.truth_time_s = None

    def __call__(self, world, observation, truth_boxes):
        target = world.target
        self.record.add_sample(world.time_s, world.robot.pose[:2], target.position if target else None)
        if truth_boxes is not None:
            self.truth_boxes = labelled(truth_boxes)
            self.truth_time_s = world.time_s
            self.record.add_truth_frame(world.time_s, self.truth_boxes)

    def verdict(self, choice, target_xy):
        boxes = self.truth_boxes if choice is not None and choice.time_s == self.truth_time_s else None
        return judge_choice(choice, boxes, target_xy) if choice is not None else None


def episode_frozen(world, pipeline):
    """Nothing can change any more: the controller has STOPPED, the robot stands still,
    and every person has finished walking (the rest of the episode would be the same)."""
    return (pipeline.state == State.STOPPED and world.robot.velocity == (0.0, 0.0)
            and all(p.finished for p in world.people))


def run_episode(scenario, options, camera_rate_hz=25.0, physics_dt_s=0.02, config=None, duration_s=None,
                patience=''):
    """Run one closed-loop episode; returns (EpisodeRecord, metrics dict)."""
    profile = load_profile(options.profile, options.config_dir)
    scenario = replace(scenario, robot=profile_base(scenario.robot, profile))
    record = EpisodeRecord(scenario.name, options.strategy, options.model, options.seed, patience)
    if scenario.success is not None:
        record.success_center, record.success_radius_m = scenario.success.center, scenario.success.radius_m
    pipeline = FollowerPipeline(options, sink=record)
    truth = TruthRecorder(record)
    runner = LockstepRunner(scenario, pipeline, seed=options.seed, config=config, physics_dt_s=physics_dt_s,
                            camera_rate_hz=camera_rate_hz, observer=truth)
    start = time.perf_counter()
    latest = {'verdict': None}

    def decided(world):
        # The judge's success condition on the tick just recorded, as judge_episode will see it.
        sample = record.samples[-1]
        choice = pipeline.last_choice
        if choice is not None and choice.identified and (latest['verdict'] is None
                                                         or latest['verdict'].time_s != choice.time_s):
            latest['verdict'] = truth.verdict(choice, sample.target_xy)
        if at_destination(record, sample.robot_xy, sample.target_xy, pipeline.state.name, latest['verdict']):
            return True
        latest['frozen'] = episode_frozen(world, pipeline)
        return latest['frozen']
    log = runner.run(duration_s=duration_s, stop_when_successful=False, stop_when=decided)
    record.collisions = len(log.collisions)
    record.collisions_moving = sum(1 for c in log.collisions if c.robot_moving)
    record.collisions_standing = record.collisions - record.collisions_moving
    clearance = runner.world.min_person_clearance_moving_m
    record.min_person_clearance_moving_m = clearance if clearance != float('inf') else None
    record.wall_time_s = time.perf_counter() - start
    # An episode stopped because it was frozen would have stayed so to its end.
    record.horizon_s = (duration_s or scenario.duration_s) if latest.get('frozen') else None
    target = runner.world.target
    record.target_final_xy = target.position if target else None
    return record, judge_episode(record)
