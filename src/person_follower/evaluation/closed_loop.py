"""The whole follower in lockstep with the simulator, without ROS.

``FollowerPipeline`` is a lockstep Policy that runs, on each simulated frame, the
same cores as the ROS nodes, built from the same ``config/*.yaml`` files:

    rendered image -> ground_truth detector (misses, jitter, false positives) -> tracker
    -> HSV identification on the image + depth position in the map -> predictor history
    -> FollowerController (state machine, eq. 9/10, safety) -> Navigator (costmap,
    global planner, DWA) when the controller sends an LPP goal -> (v, w)

Localization is exact here (the simulator's map -> odom); the ROS stack runs the
particle filter instead. ``run_episode`` runs one scenario and returns its
EpisodeRecord and the Table-1 metrics.
"""
import math
import os
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
import yaml

from follower_nav.map_io import load_map
from follower_nav.navigator import NavState, build_navigator
from person_follower.control.controller import ControllerConfig, FollowerController
from person_follower.control.interfaces import (NavFeedback, NavStatus, PeopleFrame, RobotPose, Scan,
                                                TargetObservation)
from person_follower.evaluation.metrics import EpisodeRecord, Frame, compute_metrics, success_time
from person_follower.perception.detector import GroundTruthDetector
from person_follower.perception.identification_config import identification_from_config
from person_follower.perception.identifier import controller_gates
from person_follower.perception.position import CameraIntrinsics
from person_follower.perception.tracker import PersonTracker
from person_follower.prediction.online import online_predictor_from_config, to_control_prediction
from person_follower.simulation.lockstep import LockstepRunner, Policy

CONFIG_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'config')
OPTICAL_IN_CAMERA_LINK = (-0.5, 0.5, -0.5, 0.5)    # (x, y, z, w): z forward, x right, y down
CORRECT_TARGET_RADIUS_M = 0.6                       # an identified person this close to the true target is it


def load_config(name, config_dir=None):
    with open(os.path.join(config_dir or CONFIG_DIR, name + '.yaml')) as f:
        return yaml.safe_load(f)


def quaternion_multiply(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


@dataclass
class PipelineOptions:
    strategy: str = 'paper'
    model: str = 'lr'
    detector_miss_rate: float = 0.0
    detector_jitter_px: float = 2.0
    detector_false_positive_rate: float = 0.0
    control_every_frames: int = 1       # controller cycles per camera frame
    nav_period_s: float = 0.1           # navigator (local planner) cycle
    config_dir: Optional[str] = None
    seed: int = 0
    on_transition: Optional[object] = None   # callable(Transition) for live printing
    extra: dict = field(default_factory=dict)


class FollowerPipeline(Policy):
    """Perception, prediction, control and navigation cores driven by the lockstep runner."""

    def __init__(self, options):
        self.options = options
        cfg = options.config_dir
        self.identifier_params = load_config('target_identifier', cfg)
        # The simulator's people are 0.22 m cylinders: their clothes' surface is ~0.2 m from the
        # body axis (sim.launch sets the same for the ROS identifier).
        self.identifier_params['surface_to_axis_m'] = 0.2
        self.predictor_params = load_config('trajectory_predictor', cfg)
        self.navigation_params = load_config('move_base', cfg)
        controller_values = load_config('follower_controller', cfg)
        controller_values['strategy'] = options.strategy
        known = {f for f in ControllerConfig.__dataclass_fields__}
        self.controller_config = ControllerConfig.from_dict({k: v for k, v in controller_values.items() if k in known})

    def reset(self, world):
        o = self.options
        self.world = world
        self.detector = GroundTruthDetector(o.detector_miss_rate, o.detector_jitter_px,
                                            o.detector_false_positive_rate, seed=o.seed)
        self.tracker = PersonTracker()
        self.identifier_params, self.identification = identification_from_config(self.identifier_params)
        self.online = online_predictor_from_config(self.predictor_params, model=o.model)
        occupancy = load_map(world.scenario.map_path)
        self.online.set_map(occupancy)
        self.controller = FollowerController(self.controller_config)
        self.navigator = build_navigator(occupancy, self.navigation_params)
        cam = world.camera
        self.intrinsics = CameraIntrinsics(cam.fx, cam.fy, cam.cx, cam.cy, width=cam.width, height=cam.height)
        self.record = EpisodeRecord(world.scenario.name, o.strategy, o.model, o.seed)
        region = world.scenario.success
        if region is not None:
            self.record.success_center, self.record.success_radius_m = region.center, region.radius_m
        self.people_frame = None
        self.scan = None
        self.command = (0.0, 0.0)
        self.nav_goal_id = -1
        self.last_nav_s = -math.inf
        self.nav_command = (0.0, 0.0)
        self.frame_count = 0
        self.last_output = None
        self.predictions = []

    # -- helpers -------------------------------------------------------------------------
    def robot_pose(self, observation):
        mx, my, myaw = observation.map_to_odom
        ox, oy, oyaw = observation.odom_pose
        c, s = math.cos(myaw), math.sin(myaw)
        return mx + c * ox - s * oy, my + s * ox + c * oy, math.atan2(math.sin(myaw + oyaw), math.cos(myaw + oyaw))

    def camera_to_map(self, pose):
        cam = self.world.camera
        x, y, yaw = pose
        translation = (x + cam.x_offset_m * math.cos(yaw), y + cam.x_offset_m * math.sin(yaw), cam.height_m)
        yaw_q = (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))
        return translation, quaternion_multiply(yaw_q, OPTICAL_IN_CAMERA_LINK)

    def expected_gates(self):
        """The controller's gates for the identifier while the target is lost (as nodes/target_identifier)."""
        out = self.last_output
        if out is None or out.target_visible:
            return ()
        p = self.identifier_params
        return controller_gates(out.last_observed_xy, out.last_predicted_xy, out.time_lost_s,
                                p['state_gate_radius_m'], p['max_target_speed_mps'])

    def perceive(self, observation, pose):
        """One camera frame through detection, tracking and identification; fills the records."""
        t = observation.time_s
        self.detector.set_ground_truth(observation.truth_boxes)
        detections = self.tracker.update(self.detector.detect(observation.image), t)
        people, target_index = self.identification.process(
            observation.image, observation.depth, detections, self.intrinsics, self.camera_to_map(pose), t,
            self.expected_gates())
        target = None
        correct = True
        if target_index >= 0:
            person = people[target_index]
            det = person.detection
            xy = None if person.position_map is None else (float(person.position_map[0]),
                                                           float(person.position_map[1]))
            distance = person.estimate.distance_m if person.estimate is not None else float('nan')
            target = TargetObservation(det.center[0], float(det.area_px), xy, distance)
            true_xy = self.world.target.position
            correct = xy is not None and math.dist(xy, true_xy) <= CORRECT_TARGET_RADIUS_M
            if xy is None:   # without depth, judge by the true target's box
                correct = any(b.is_target and b.u_min <= det.center[0] <= b.u_max for b in observation.truth_boxes)
        self.people_frame = PeopleFrame(t, target, self.intrinsics.width, self.intrinsics.height)
        self.online.observe(t, t, target.position_xy if target is not None else None)
        self.record.frames.append(Frame(t, target is not None, correct))

    def predict(self, now_s):
        result = self.online.predict()
        prediction = to_control_prediction(result, now_s)
        if prediction.success:
            self.record.predictions.append((now_s, list(prediction.path_xy), prediction.goal_xy))
        return prediction

    def update_costmap(self, pose):
        """The latest scan into the navigator's obstacle layer (map frame)."""
        points = self.scan.points_xy()
        c, s = math.cos(pose[2]), math.sin(pose[2])
        world_points = np.column_stack((pose[0] + c * points[:, 0] - s * points[:, 1],
                                        pose[1] + s * points[:, 0] + c * points[:, 1]))
        offset = self.world.lidar.x_offset_m
        self.navigator.update_obstacles(world_points, (pose[0] + offset * c, pose[1] + offset * s))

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

    # -- the policy ----------------------------------------------------------------------
    def act(self, observation):
        t = observation.time_s
        pose = self.robot_pose(observation)
        if observation.scan is not None:
            lidar = self.world.lidar
            self.scan = Scan(t, observation.scan, float(lidar.angles()[0]), 2.0 * math.pi / lidar.beams,
                             lidar.range_min_m, lidar.range_max_m, lidar.x_offset_m)
            if self.navigator.state not in NavState.TERMINAL:
                self.update_costmap(pose)
        new_frame = observation.image is not None
        if new_frame:
            self.perceive(observation, pose)
            self.frame_count += 1
        target = self.world.target
        self.record.add_sample(t, pose[:2], target.position if target else None)

        if new_frame and self.frame_count % self.options.control_every_frames == 0:
            robot = RobotPose(t, *pose)
            out = self.controller.update(t, robot, self.people_frame, self.predict, self.nav_feedback(), self.scan)
            self.last_output = out
            for change in out.transitions:
                self.record.add_transition(change.stamp_s, change.previous.name, change.current.name, change.reason)
                if self.options.on_transition is not None:
                    self.options.on_transition(change)
            if out.cancel_nav:
                self.navigator.cancel()
            if out.nav_goal is not None:
                # The obstacle layer is kept only while navigating (it is most of the runner's
                # cost): a new goal starts from the latest scan, as after move_base's clear_costmaps.
                if self.navigator.state in NavState.TERMINAL:
                    self.navigator.costmap.clear_obstacle_layer()
                    if self.scan is not None:
                        self.update_costmap(pose)
                goal = out.nav_goal
                self.navigator.set_goal((goal.x_m, goal.y_m, goal.yaw_rad), t)
                self.nav_goal_id = goal.goal_id
            self.command = (out.cmd_v_mps, out.cmd_w_radps) if out.publish_cmd else None

        if self.command is None:            # LPP: navigation drives
            if t - self.last_nav_s >= self.options.nav_period_s - 1e-9:
                dt = t - self.last_nav_s if math.isfinite(self.last_nav_s) else self.options.nav_period_s
                self.last_nav_s = t
                cmd = self.navigator.step(pose, observation.odom_velocity, t, dt)
                self.nav_command = (cmd.v_mps, cmd.w_radps)
            return self.nav_command
        return self.command


def run_episode(scenario, options, camera_rate_hz=25.0, physics_dt_s=0.02, config=None, duration_s=None):
    """Run one closed-loop episode; returns (EpisodeRecord, metrics dict)."""
    pipeline = FollowerPipeline(options)
    runner = LockstepRunner(scenario, pipeline, seed=options.seed, config=config, physics_dt_s=physics_dt_s,
                            camera_rate_hz=camera_rate_hz)
    start = time.perf_counter()

    def succeeded(world):  # the robot at the destination, tracking the target that is there too
        return world.in_success_region() and success_time(pipeline.record) is not None
    log = runner.run(duration_s=duration_s, stop_when_successful=False, stop_when=succeeded)
    record = pipeline.record
    record.collisions = len(log.collisions)
    record.wall_time_s = time.perf_counter() - start
    target = runner.world.target
    record.target_final_xy = target.position if target else None
    return record, compute_metrics(record)
