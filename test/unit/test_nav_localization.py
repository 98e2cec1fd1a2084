"""Particle filter: convergence on maps/lab_corridor from a rough initial pose, and its models."""
import math
import os

import numpy as np
import pytest

from follower_nav.geometry import wrap_angle
from follower_nav.localization import (LocalizationParams, ParticleFilter, compose, inverse, kld_sample_count,
                                       map_to_odom)
from follower_nav.map_io import OccupancyMap, load_map
from person_follower.simulation.raycast import GridRayCaster

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BEAMS = -math.pi + np.arange(360) * (2.0 * math.pi / 360)


@pytest.fixture(scope='module')
def lab():
    occupancy = load_map(os.path.join(ROOT, 'maps', 'lab_corridor.yaml'))
    caster = GridRayCaster(occupancy.occupied_mask(), occupancy.resolution,
                           (occupancy.origin_x, occupancy.origin_y))
    return occupancy, caster


def scan(caster, pose, rng):
    ranges, _ = caster.cast(pose[:2], pose[2] + BEAMS, 8.0)
    ranges = ranges + rng.normal(0.0, 0.01, ranges.shape)
    ranges[(ranges > 8.0) | (ranges < 0.15)] = np.inf
    return ranges


def drive(pf, caster, poses, rng, odom_noise=0.02):
    """Feed the filter scans along true ``poses`` with noisy odometry; returns errors."""
    odom = (0.0, 0.0, 0.0)
    correction = map_to_odom(pf.pose, odom)
    errors = []
    for previous, current in zip(poses[:-1], poses[1:]):
        # Odometry: the true motion in the robot frame with proportional noise.
        step = compose(inverse(previous), current)
        noise = 1.0 + rng.normal(0.0, odom_noise, 2)
        noisy = (step[0] * noise[0], step[1], step[2] * noise[1])
        odom = compose(odom, noisy)
        if pf.update(odom, scan(caster, current, rng), BEAMS, range_min=0.15, range_max=8.0):
            correction = map_to_odom(pf.pose, odom)
        # Between filter updates the estimate follows the odometry, as map -> odom -> base_link does.
        estimate = compose(correction, odom)
        yaw_error = abs(float(wrap_angle(estimate[2] - current[2])))
        errors.append((math.dist(estimate[:2], current[:2]), yaw_error))
    return np.array(errors)


def lab_tour(n=120):
    """A loop in the lab: east along y = 0, then north-west."""
    t = np.linspace(0.0, 1.0, n)
    xs = -0.5 + 3.5 * t
    ys = 1.0 * np.sin(math.pi * t)
    yaw = np.arctan2(np.gradient(ys), np.gradient(xs))
    return list(zip(xs, ys, yaw))


def test_converges_from_a_rough_initial_pose(lab):
    occupancy, caster = lab
    rng = np.random.default_rng(3)
    # An update every 0.1 m (half amcl's default) so that 3.5 m of driving gives 35 updates.
    params = LocalizationParams(max_particles=1500, min_particles=300, update_min_d=0.1)
    pf = ParticleFilter(occupancy, params,
                        rng=np.random.default_rng(0))
    poses = lab_tour()
    start = poses[0]
    pf.set_initial_pose((start[0] + 0.4, start[1] - 0.3, start[2] + 0.25), np.diag([0.25, 0.25, 0.07]))
    initial_error = math.hypot(0.4, 0.3)
    errors = drive(pf, caster, poses, rng)
    assert initial_error == pytest.approx(0.5)
    settled = errors[40:]                           # after 40 updates (1.2 m of driving)
    assert settled[:, 0].max() < 0.10
    assert settled[:, 1].max() < math.radians(5.0)
    assert pf.covariance[0, 0] < 0.05 and pf.covariance[1, 1] < 0.05
    assert pf.particle_count < 1500                 # KLD shrank the set once converged


def test_global_localization_spreads_particles_over_free_space(lab):
    occupancy, _ = lab
    pf = ParticleFilter(occupancy, LocalizationParams(max_particles=1000), rng=np.random.default_rng(1))
    pf.global_localization()
    assert pf.particle_count == 1000
    assert np.all(occupancy.is_free(pf.particles[:, :2]))


def test_motion_model_without_noise_moves_every_particle_by_the_odometry():
    occupancy = OccupancyMap(np.zeros((40, 40), dtype=np.int8), 0.1)
    params = LocalizationParams(odom_alpha1=0.0, odom_alpha2=0.0, odom_alpha3=0.0, odom_alpha4=0.0,
                                min_particles=10, max_particles=10)
    pf = ParticleFilter(occupancy, params, rng=np.random.default_rng(0))
    pf.set_initial_pose((1.0, 1.0, math.pi / 2), np.diag([0.01, 0.01, 0.01]))
    before = pf.particles.copy()
    pf.apply_motion((0.0, 0.0, 0.0), (1.0, 0.0, 0.5))     # 1 m ahead, then turned by 0.5 rad
    # In each particle's frame: 1 m along its heading, yaw + 0.5.
    assert pf.particles[:, 0] == pytest.approx(before[:, 0] + np.cos(before[:, 2]))
    assert pf.particles[:, 1] == pytest.approx(before[:, 1] + np.sin(before[:, 2]))
    assert wrap_angle(pf.particles[:, 2] - before[:, 2]) == pytest.approx(np.full(10, 0.5))


def test_motion_noise_grows_with_alpha3():
    occupancy = OccupancyMap(np.zeros((40, 40), dtype=np.int8), 0.1)
    params = LocalizationParams(odom_alpha1=0.0, odom_alpha2=0.0, odom_alpha3=0.04, odom_alpha4=0.0,
                                min_particles=4000, max_particles=4000)
    pf = ParticleFilter(occupancy, params, rng=np.random.default_rng(0))
    pf.set_initial_pose((1.0, 1.0, 0.0), np.diag([1e-12, 1e-12, 1e-12]))
    pf.apply_motion((0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    # Translation std = sqrt(alpha3) * 1 m = 0.2 m, along x only.
    assert np.std(pf.particles[:, 0]) == pytest.approx(0.2, rel=0.05)
    assert np.std(pf.particles[:, 1]) < 1e-4


def test_update_waits_for_update_min_d():
    occupancy = OccupancyMap(np.zeros((40, 40), dtype=np.int8), 0.1)
    pf = ParticleFilter(occupancy, LocalizationParams(update_min_d=0.2, update_min_a=0.5),
                        rng=np.random.default_rng(0))
    pf.set_initial_pose((2.0, 2.0, 0.0), np.diag([0.01, 0.01, 0.01]))
    ranges = np.full(8, np.inf)
    angles = np.linspace(-3, 3, 8)
    assert pf.update((0.0, 0.0, 0.0), ranges, angles)          # first scan after the initial pose
    assert not pf.update((0.1, 0.0, 0.0), ranges, angles)
    assert pf.update((0.25, 0.0, 0.0), ranges, angles)
    assert not pf.update((0.25, 0.0, 0.4), ranges, angles)
    assert pf.update((0.25, 0.0, 0.6), ranges, angles)


def test_kld_sample_count_and_transforms():
    # Fox's bound for k = 2 bins, err 0.01, z(0.99) = 2.3263:
    # (1 / 0.02) * (1 - 2/9 + sqrt(2/9) * 2.3263)^3 = 50 * 1.8744^3 = 329.3 -> 330
    assert kld_sample_count(np.array([2]), 0.01, 0.99)[0] == 330
    assert kld_sample_count(np.array([1]), 0.01, 0.99)[0] == 1
    m2o = map_to_odom((2.0, 1.0, math.pi / 2), (1.0, 0.0, 0.0))
    assert compose(m2o, (1.0, 0.0, 0.0)) == pytest.approx((2.0, 1.0, math.pi / 2))
