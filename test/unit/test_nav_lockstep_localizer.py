"""The particle filter in the lockstep pipeline (evaluate --localizer pf) and the judge's
localization error against the truth."""
import math
import os

import numpy as np
import pytest

from person_follower.evaluation.closed_loop import FollowerPipeline, PipelineOptions
from person_follower.evaluation.judge import localization_error
from person_follower.evaluation.metrics import EpisodeRecord
from person_follower.simulation.lockstep import LockstepRunner, Observation
from person_follower.simulation.scenario import load_scenario
from person_follower.simulation.world import SimulationConfig

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NAV_CORRIDOR = os.path.join(ROOT, 'test', 'ros', 'scenarios', 'nav_corridor.yaml')


def test_localization_error_against_the_truth_at_the_same_ticks():
    record = EpisodeRecord('hand')
    for k in range(20):
        record.add_sample(0.02 * k, (float(k), 0.0), None)
    # Estimates 0.01 m .. 0.20 m off at every tick, and one at a time the truth never had.
    for k in range(20):
        record.add_pose_estimate(0.02 * k, (float(k), 0.01 * (k + 1), 0.0))
    record.add_pose_estimate(5.0, (0.0, 9.0, 0.0))
    error = localization_error(record)
    assert error['samples'] == 20
    assert error['p50_m'] == pytest.approx(0.10)          # nearest rank: the 10th of 20
    assert error['p95_m'] == pytest.approx(0.19)          # the 19th
    assert error['max_m'] == pytest.approx(0.20)
    assert localization_error(EpisodeRecord('exact')) is None


def test_the_pipeline_localizes_itself_and_ignores_the_simulators_map_to_odom():
    scenario = load_scenario(NAV_CORRIDOR)
    runner = LockstepRunner(scenario, FollowerPipeline(PipelineOptions(localizer='pf')), seed=1,
                            config=SimulationConfig(odom_noise=(0.05, 0.05)))
    setup = runner.setup()
    record = EpisodeRecord('pf')
    pipeline = FollowerPipeline(PipelineOptions(localizer='pf'), sink=record)
    pipeline.reset(setup)
    world = runner.world
    scan = world.scan()
    # A map -> odom 100 m off: with the particle filter the pipeline must not use it.
    observation = Observation(0.0, world.robot.odom_pose, (0.0, 0.0), (100.0, 100.0, 1.0), scan=scan)
    pose = pipeline.robot_pose(observation)
    assert math.dist(pose[:2], scenario.robot.start[:2]) < 0.5
    assert record.pose_estimates and record.pose_estimates[-1][1:] == pytest.approx(pose[:2])
    exact = FollowerPipeline(PipelineOptions(), sink=EpisodeRecord('exact'))
    exact.reset(setup)
    assert exact.robot_pose(observation)[:2] == pytest.approx((100.0, 100.0))   # exact: the runner's answer


def test_an_unknown_localizer_is_refused():
    with pytest.raises(ValueError, match='localizer must be one of exact, pf'):
        FollowerPipeline(PipelineOptions(localizer='amcl'))


def test_the_filter_follows_the_robot_through_noisy_odometry():
    # Drive the empty lab straight ahead for 3 m with 5 % odometry noise: the filter's
    # estimate stays within 0.1 m of the truth once it has had a few updates.
    scenario = load_scenario(NAV_CORRIDOR)
    record = EpisodeRecord('drive')
    pipeline = FollowerPipeline(PipelineOptions(localizer='pf', seed=3), sink=record)
    runner = LockstepRunner(scenario, pipeline, seed=3, config=SimulationConfig(odom_noise=(0.05, 0.05)),
                            render_camera=False)
    pipeline.reset(runner.setup())
    world = runner.world
    errors = []
    for tick in range(400):                          # 8 s at 0.4 m/s
        observation = Observation(world.time_s, world.robot.odom_pose, world.robot.odom_velocity,
                                  world.map_to_odom(), scan=world.scan() if tick % 5 == 0 else None)
        pose = pipeline.robot_pose(observation)
        if tick > 100:
            errors.append(math.dist(pose[:2], world.robot.pose[:2]))
        world.step(0.02, 0.4, 0.0)
    assert world.robot.pose[0] > 2.0
    assert max(errors) < 0.10, max(errors)
    assert np.percentile(errors, 95) < 0.08
