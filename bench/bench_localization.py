#!/usr/bin/python3
"""Particle-filter speed and accuracy of follower_nav's localizer core.

particles_N: median wall (and process CPU) time of one ParticleFilter.update (motion
model, likelihood field on 120 of 360 beams, low-variance resampling, clustering)
with a fixed count of N particles (min = max = N), over scans simulated with the
simulator's ray caster along a drive through the lab of maps/lab_corridor.yaml,
a filter update every 0.21 m step (update_min_d 0.2).

error_m, error_deg: the worst error, over 4 runs (simulator seeds 1-4), of map ->
base_link (the filter's estimate carried forward by the odometry between updates, as
the tf chain does) against the true pose, sampled every 0.1 s after the first 5 s, in
a lockstep run of the simulator (person_follower.simulation.world) with 5 % odometry
noise: the robot drives with follower_nav's navigator from the lab start through the
door and up the corridor to (5.7, 8), then back to (5.7, -8); the filter starts 0.36 m
/ 0.1 rad off, with config/localizer.yaml parameters (adaptive 500..2000 particles). error_mean_m is
the mean over the same samples (averaged over the runs); accuracy_runs has each run.
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package

from follower_nav.config_files import config_path as nav_config_path  # noqa: E402
from follower_nav.geometry import wrap_angle  # noqa: E402
from follower_nav.localization import LocalizationParams, ParticleFilter, compose, map_to_odom  # noqa: E402
from follower_nav.map_io import load_map  # noqa: E402
from follower_nav.navigator import build_navigator  # noqa: E402
from person_follower.simulation.raycast import GridRayCaster  # noqa: E402
from person_follower.simulation.scenario import load_scenario  # noqa: E402
from person_follower.simulation.world import SimulationConfig, SimulationWorld  # noqa: E402

BEAMS = -math.pi + np.arange(360) * (2.0 * math.pi / 360)
ACCURACY_SEEDS = (1, 2, 3, 4)


def localizer_params(**overrides):
    with open(nav_config_path('localizer')) as f:
        values = yaml.safe_load(f)
    fields = LocalizationParams.__dataclass_fields__
    values = {k: v for k, v in values.items() if k in fields}
    values.update(overrides)
    return LocalizationParams(**values)


def bench_speed(count, updates=25, seed=0):
    occupancy = load_map(os.path.join(ROOT, 'maps', 'lab_corridor.yaml'))
    caster = GridRayCaster(occupancy.occupied_mask(), occupancy.resolution,
                           (occupancy.origin_x, occupancy.origin_y))
    rng = np.random.default_rng(seed)
    pf = ParticleFilter(occupancy, localizer_params(min_particles=count, max_particles=count),
                        rng=np.random.default_rng(seed))
    start = (-1.5, 0.5, 0.0)
    pf.set_initial_pose(start, np.diag([0.05, 0.05, 0.01]))
    wall, cpu = [], []
    pose, odom = start, (0.0, 0.0, 0.0)
    for k in range(updates + 1):
        step = (0.21, 0.0, 0.03 * math.sin(k / 5.0))
        pose, odom = compose(pose, step), compose(odom, step)
        ranges, _ = caster.cast(pose[:2], pose[2] + BEAMS, 8.0)
        ranges = ranges + rng.normal(0.0, 0.01, ranges.shape)
        t0, c0 = time.perf_counter(), time.process_time()
        updated = pf.update(odom, ranges, BEAMS, range_min=0.15, range_max=8.0)
        if k > 0 and updated:
            wall.append((time.perf_counter() - t0) * 1000.0)
            cpu.append((time.process_time() - c0) * 1000.0)
    return {'median_ms': statistics.median(wall), 'median_cpu_ms': statistics.median(cpu),
            'updates': len(wall)}


def bench_accuracy(seed=1, odom_noise=0.05):
    scenario = load_scenario(os.path.join(ROOT, 'test', 'ros', 'scenarios', 'nav_corridor.yaml'))
    world = SimulationWorld(scenario, seed=seed, config=SimulationConfig(odom_noise=(odom_noise, odom_noise)))
    with open(nav_config_path('move_base')) as f:
        navigator = build_navigator(world.map, yaml.safe_load(f))
    pf = ParticleFilter(world.map, localizer_params(), rng=np.random.default_rng(seed))
    x0, y0, yaw0 = world.robot.pose
    pf.set_initial_pose((x0 + 0.3, y0 - 0.2, yaw0 + 0.1), np.diag([0.25, 0.25, 0.0685]))
    correction = map_to_odom(pf.pose, world.robot.odom_pose)
    goals = [(5.7, 0.0, math.pi / 2), (5.7, 8.0, math.pi / 2), (5.7, -8.0, -math.pi / 2)]
    navigator.set_goal(goals.pop(0), 0.0)
    errors, dt = [], 0.1
    lidar = world.lidar
    while world.time_s < 240.0:
        ranges = world.scan()
        if pf.update(world.robot.odom_pose, ranges, lidar.angles(), range_min=lidar.range_min_m,
                     range_max=lidar.range_max_m):
            correction = map_to_odom(pf.pose, world.robot.odom_pose)
        estimate = compose(correction, world.robot.odom_pose)
        truth = world.robot.pose
        if world.time_s >= 5.0:
            yaw_error = abs(float(wrap_angle(estimate[2] - truth[2])))
            errors.append((math.dist(estimate[:2], truth[:2]), yaw_error))
        ok = np.isfinite(ranges)
        angles = estimate[2] + lidar.angles()[ok]
        points = np.stack([estimate[0] + ranges[ok] * np.cos(angles),
                           estimate[1] + ranges[ok] * np.sin(angles)], -1)
        navigator.update_obstacles(points, estimate[:2])
        command = navigator.step(estimate, world.robot.odom_velocity, world.time_s, dt)
        if command.state not in ('active', 'recovering'):
            if command.state != 'succeeded' or not goals:
                break
            navigator.set_goal(goals.pop(0), world.time_s)
        world.step(dt, command.v_mps, command.w_radps)
    errors = np.array(errors)
    return {'error_m': float(errors[:, 0].max()), 'error_deg': float(math.degrees(errors[:, 1].max())),
            'error_mean_m': float(errors[:, 0].mean()),
            'error_mean_deg': float(math.degrees(errors[:, 1].mean())),
            'samples': int(len(errors)), 'distance_m': world.robot_distance_m, 'goals_left': len(goals),
            'last_state': command.state, 'odom_noise': odom_noise}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'localization.json'))
    args = parser.parse_args()
    results = {}
    for count in (500, 1000, 2000):
        results['particles_%d' % count] = bench_speed(count)
        print('particles_%d: %.2f ms' % (count, results['particles_%d' % count]['median_ms']), flush=True)
    runs = [bench_accuracy(seed=seed) for seed in ACCURACY_SEEDS]
    results['error_m'] = max(r['error_m'] for r in runs)
    results['error_deg'] = max(r['error_deg'] for r in runs)
    results['error_mean_m'] = float(np.mean([r['error_mean_m'] for r in runs]))
    results['error_mean_deg'] = float(np.mean([r['error_mean_deg'] for r in runs]))
    results['accuracy_runs'] = runs
    results['goals'] = {'particles_1000_ms': 20.0, 'error_m': 0.10, 'error_deg': 5.0}
    results['load_average_1min'] = os.getloadavg()[0]
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(results, f, indent=2)
    print(json.dumps(results, indent=2))


if __name__ == '__main__':
    main()
