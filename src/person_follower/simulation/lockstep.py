"""Lockstep runner: a SimulationWorld and a policy stepped in fixed ticks, without ROS.

The truth boundary is here. The policy (the robot's software) gets, at their rates
on the simulated clock, only what a robot's sensors give it (``Observation``): odometry,
scans, colour and depth images, the localizer's map -> odom (exact for now), and for
the ground_truth detector backend the visible people's image boxes in random order,
with no identity, target flag or position. Before the episode it gets what a robot
knows of itself (``RobotSetup``: sensor calibration, its base, its map). Everything
else the simulator knows goes to an ``observer`` (the judge's recorder) only.

Everything random comes from one seed, so the same seed gives the same episode bit
for bit. The evaluation runs many episodes this way; the ROS simulator node drives the
same SimulationWorld with wall-clock pacing instead.
"""
import math
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from person_follower.perception.detector import GroundTruthBoxInput
from person_follower.simulation.camera import CameraModel
from person_follower.simulation.scenario import RobotSpec
from person_follower.simulation.sensor_schedule import period_ticks
from person_follower.simulation.world import LidarModel, SimulationWorld

BOX_ORDER_SEED_SALT = 0x5EED0B0C      # the box shuffle has its own random stream


@dataclass(frozen=True)
class RobotSetup:
    """What the robot knows before an episode: its sensors' calibration (camera intrinsics
    and mounting, laser geometry), its base (footprint, limits) and the map file it uses."""
    camera: CameraModel
    lidar: LidarModel
    base: RobotSpec
    map_path: str


@dataclass
class Observation:
    """What the robot's sensors give the policy at one tick (None when not due)."""
    time_s: float
    odom_pose: tuple                 # (x, y, yaw) in the odom frame
    odom_velocity: tuple             # (v, w)
    map_to_odom: tuple               # (x, y, yaw): the localizer's answer, exact in simulation
    scan: Optional[np.ndarray] = None
    image: Optional[np.ndarray] = None
    depth: Optional[np.ndarray] = None
    boxes: Optional[List[GroundTruthBoxInput]] = None   # anonymous, shuffled: the ground_truth backend's input


def anonymous_boxes(truth_boxes, rng):
    """The detector's view of the truth boxes: corners and visibility only, in random order."""
    boxes = [GroundTruthBoxInput(b.u_min, b.v_min, b.u_max, b.v_max, b.visible_fraction) for b in truth_boxes]
    order = rng.permutation(len(boxes)) if boxes else []
    return [boxes[i] for i in order]


@dataclass
class EpisodeLog:
    scenario: str
    seed: int
    ticks: int = 0
    collisions: list = None
    frames: int = 0
    reached_success_region: bool = False
    duration_s: float = 0.0
    stopped_early: bool = False


class Policy:
    """What the runner drives: one call per tick with the sensors' data, returning (v, w)."""

    def reset(self, setup):
        """A new episode starts; ``setup`` is the RobotSetup."""

    def act(self, observation):
        raise NotImplementedError

    @property
    def learning_target(self):
        """True while the policy is still learning its target (INIT): the world's target then
        stays at its start (SimulationWorld.hold_target), as the ROS simulator does."""
        return False


class ReferencePolicy(Policy):
    """A policy that cheats: it is handed the world itself. For simulator tests and
    benchmarks only (simulation/policies.py); never used to score a method."""

    def attach(self, world):
        self.world = world


class LockstepRunner:
    """Steps world and policy; ``observer(world, observation, truth_boxes)`` (optional) is called
    every tick before the policy acts, with the frame's labelled truth boxes (or None)."""

    def __init__(self, scenario, policy, seed=0, config=None, physics_dt_s=0.02,
                 camera_rate_hz=25.0, scan_rate_hz=10.0, render_camera=True, observer=None):
        self.camera_period_ticks = period_ticks(1.0 / physics_dt_s, camera_rate_hz, 'camera_rate_hz')
        self.scan_period_ticks = period_ticks(1.0 / physics_dt_s, scan_rate_hz, 'scan_rate_hz')
        self.world = SimulationWorld(scenario, seed=seed, config=config)
        self.policy = policy
        self.seed = seed
        self.physics_dt_s = physics_dt_s
        self.render_camera = render_camera
        self.observer = observer
        self.box_rng = np.random.default_rng([seed, BOX_ORDER_SEED_SALT])

    def setup(self):
        world = self.world
        return RobotSetup(world.camera, world.lidar, world.scenario.robot, world.scenario.map_path)

    def run(self, duration_s=None, stop_when_successful=True, stop_when=None):
        """Run the episode; returns an EpisodeLog.

        It ends after ``duration_s`` (the scenario's by default), or once the robot
        is in the success region with the target at the end of its path
        (``stop_when_successful``), or when ``stop_when(world)`` returns True.
        """
        world = self.world
        duration_s = duration_s or world.scenario.duration_s
        log = EpisodeLog(world.scenario.name, self.seed)
        if isinstance(self.policy, ReferencePolicy):
            self.policy.attach(world)
        self.policy.reset(self.setup())
        ticks = int(math.ceil(duration_s / self.physics_dt_s - 1e-9))
        for tick in range(ticks):
            observation = Observation(world.time_s, world.robot.odom_pose, world.robot.odom_velocity,
                                      world.map_to_odom())
            if self.scan_period_ticks and tick % self.scan_period_ticks == 0:
                observation.scan = world.scan()
            truth_boxes = None
            if self.render_camera and self.camera_period_ticks and tick % self.camera_period_ticks == 0:
                observation.image, observation.depth, truth_boxes = world.render_camera()
                observation.boxes = anonymous_boxes(truth_boxes, self.box_rng)
                log.frames += 1
            if self.observer is not None:
                self.observer(world, observation, truth_boxes)
            v, w = self.policy.act(observation)
            world.hold_target = self.policy.learning_target
            world.step(self.physics_dt_s, v, w)
            log.ticks += 1
            target = world.target
            if world.in_success_region():
                log.reached_success_region = True
                if stop_when_successful and (target is None or target.finished):
                    break
            if stop_when is not None and stop_when(world):
                log.stopped_early = True
                break
        log.collisions = list(world.collisions)
        log.duration_s = world.time_s
        return log
