"""The ray caster's skip-ahead through free space changes no range: same ranges and faces as the
caster without it (skip_steps=0: every crossing from the origin), on every shipped map, from
random free and blocked points, in random directions, and on a map with no wall at all."""
import glob
import os

import numpy as np
import pytest

from follower_nav.map_io import load_map
from person_follower.simulation.raycast import GridRayCaster

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def assert_same_casts(blocked, resolution, origin, points, rng, max_range_m=12.0):
    fast = GridRayCaster(blocked, resolution, origin, max_range_m)
    slow = GridRayCaster(blocked, resolution, origin, max_range_m, skip_steps=0)
    for xy in points:
        angles = rng.uniform(-np.pi, np.pi, 320)
        angles[:4] = (0.0, np.pi / 2, np.pi, -np.pi / 2)               # along the grid lines
        for reach in (max_range_m, 3.0):
            ranges, vertical = fast.cast(xy, angles, reach)
            ref_ranges, ref_vertical = slow.cast(xy, angles, reach)
            assert np.array_equal(ranges, ref_ranges)
            assert np.array_equal(vertical, ref_vertical)


@pytest.mark.parametrize('map_yaml', sorted(glob.glob(os.path.join(ROOT, 'maps', '*.yaml'))))
def test_skipping_free_space_changes_no_range(map_yaml):
    grid = load_map(map_yaml)
    blocked = grid.occupied_mask()
    rng = np.random.default_rng(3)
    cells = np.column_stack([rng.integers(0, blocked.shape[1], 12), rng.integers(0, blocked.shape[0], 12)])
    points = [(grid.origin_x + (c + rng.random()) * grid.resolution, grid.origin_y + (r + rng.random()) *
               grid.resolution) for c, r in cells]
    points.append((grid.origin_x - 1.0, grid.origin_y - 1.0))          # off the map
    assert_same_casts(blocked, grid.resolution, (grid.origin_x, grid.origin_y), points, rng)


def test_a_map_without_walls_gives_inf_everywhere():
    rng = np.random.default_rng(4)
    blocked = np.zeros((50, 60), bool)
    assert_same_casts(blocked, 0.05, (0.0, 0.0), [(1.0, 1.2), (0.01, 2.49)], rng)
    ranges, _ = GridRayCaster(blocked, 0.05, (0.0, 0.0), 12.0).cast((1.0, 1.2), np.zeros(3), 12.0)
    assert np.all(np.isinf(ranges))
