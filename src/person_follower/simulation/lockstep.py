"""Lockstep runner: a SimulationWorld and a policy stepped in fixed ticks, without ROS.

Sensor data reach the policy at their rates on the simulated clock; everything
random comes from one seed, so the same seed gives the same episode bit for bit.
The evaluation tools run many episodes this way; the ROS simulator node drives the
same SimulationWorld with wall-clock pacing instead.
"""
import math
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

from person_follower.simulation.world import SimulationWorld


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
    truth_boxes: Optional[list] = None


@dataclass
class TickRecord:
    time_s: float
    robot_pose: tuple
    target_position: Optional[tuple]
    command: tuple


@dataclass
class EpisodeLog:
    scenario: str
    seed: int
    ticks: List[TickRecord] = field(default_factory=list)
    collisions: list = field(default_factory=list)
    frames: int = 0
    reached_success_region: bool = False
    duration_s: float = 0.0


class Policy:
    """What the runner drives: one call per tick, returning the (v, w) command."""

    def reset(self, world):
        pass

    def act(self, observation):
        raise NotImplementedError


class LockstepRunner:
    def __init__(self, scenario, policy, seed=0, config=None, physics_dt_s=0.02,
                 camera_rate_hz=30.0, scan_rate_hz=10.0, render_camera=True):
        self.world = SimulationWorld(scenario, seed=seed, config=config)
        self.policy = policy
        self.seed = seed
        self.physics_dt_s = physics_dt_s
        self.camera_period_ticks = max(1, int(round(1.0 / (camera_rate_hz * physics_dt_s))))
        self.scan_period_ticks = max(1, int(round(1.0 / (scan_rate_hz * physics_dt_s))))
        self.render_camera = render_camera

    def run(self, duration_s=None, stop_when_successful=True, stop_when=None):
        """Run the episode; returns an EpisodeLog.

        It ends after ``duration_s`` (the scenario's by default), or once the robot
        is in the success region with the target at the end of its path
        (``stop_when_successful``), or when ``stop_when(world)`` returns True.
        """
        world = self.world
        duration_s = duration_s or world.scenario.duration_s
        log = EpisodeLog(world.scenario.name, self.seed)
        self.policy.reset(world)
        ticks = int(math.ceil(duration_s / self.physics_dt_s))
        for tick in range(ticks):
            observation = Observation(world.time_s, world.robot.odom_pose, world.robot.odom_velocity,
                                      world.map_to_odom())
            if tick % self.scan_period_ticks == 0:
                observation.scan = world.scan()
            if self.render_camera and tick % self.camera_period_ticks == 0:
                observation.image, observation.depth, observation.truth_boxes = world.render_camera()
                log.frames += 1
            v, w = self.policy.act(observation)
            target = world.target
            log.ticks.append(TickRecord(world.time_s, world.robot.pose,
                                        target.position if target else None, (v, w)))
            world.step(self.physics_dt_s, v, w)
            if world.in_success_region():
                log.reached_success_region = True
                if stop_when_successful and (target is None or target.finished):
                    break
            if stop_when is not None and stop_when(world):
                break
        log.collisions = list(world.collisions)
        log.duration_s = world.time_s
        return log
