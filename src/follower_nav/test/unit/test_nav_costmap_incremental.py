"""The incremental costmap update (only near the cells a scan changed) equals a from-scratch
recompute, bit for bit, after long random sequences of scans, clears and resets."""
import math

import numpy as np
import pytest
from scipy import ndimage

from follower_nav.costmap import LETHAL_OBSTACLE, NO_INFORMATION, Costmap, CostmapParams
from follower_nav.map_io import OccupancyMap


def room_with_unknown(seed):
    """8 m x 6 m at 0.05 m: walls, random boxes and an unknown region (track_unknown_space)."""
    rng = np.random.default_rng(seed)
    data = np.zeros((120, 160), dtype=np.int8)
    data[0, :] = data[-1, :] = data[:, 0] = data[:, -1] = 100
    for _ in range(8):
        x, y, s = rng.integers(5, 150), rng.integers(5, 110), rng.integers(1, 6)
        data[y:y + s, x:x + s] = 100
    data[70:110, 100:150] = -1
    data[20:30, 10:40] = -1
    return OccupancyMap(data, 0.05, (-1.0, -2.0, 0.0))


def brute_force_clear(costmap, obstacles, points, sensor, include_end):
    """Every sample of every ray (a third of a cell apart), as the costmap did before."""
    offsets = points - sensor
    lengths = np.hypot(offsets[:, 0], offsets[:, 1])
    scale = np.minimum(1.0, costmap.params.raytrace_range_m / np.maximum(lengths, 1e-9))
    ends = sensor + offsets * scale[:, None]
    clear_lengths = lengths * scale
    step = costmap.resolution / 3.0
    n = int(math.ceil(clear_lengths.max() / step)) + 1
    t = np.arange(n) * step
    unit = offsets / np.maximum(lengths, 1e-9)[:, None]
    cells = costmap.world_to_cell(sensor + unit[:, None, :] * t[None, :, None])
    valid = t[None, :] <= clear_lengths[:, None]
    if not include_end:
        valid &= ~np.all(cells == costmap.world_to_cell(ends)[:, None, :], axis=-1)
    valid &= costmap.in_bounds(cells)
    sel = cells[valid]
    obstacles[sel[:, 1], sel[:, 0]] = False


def from_scratch(costmap, obstacles):
    """(lethal, distance_m, cost) of the layers, computed on the full grid."""
    lethal = costmap.static_lethal | obstacles
    if obstacles.any():
        obstacle_distance = ndimage.distance_transform_edt(~obstacles) * costmap.resolution
        obstacle_distance[obstacle_distance > (costmap._inflation_cells + 1) * costmap.resolution] = np.inf
    else:
        obstacle_distance = np.full(obstacles.shape, np.inf)
    distance = np.minimum(costmap._static_distance_m, obstacle_distance)
    return lethal, distance, costmap._compose(distance, lethal)


def random_scan(rng, sensor, people):
    """360 beams: the walls of a 2.8 m-radius room, some people, some beams without a return."""
    angles = np.arange(360) * (2 * math.pi / 360) + rng.uniform(-0.01, 0.01)
    ranges = rng.uniform(0.5, 4.0) + rng.normal(0.0, 0.02, 360) + 0.8 * np.sin(3 * angles)
    for px, py in people:
        bearing = math.atan2(py - sensor[1], px - sensor[0])
        distance = math.hypot(px - sensor[0], py - sensor[1])
        width = math.atan2(0.25, max(distance, 0.3))
        off = np.abs((angles - bearing + math.pi) % (2 * math.pi) - math.pi) < width
        ranges[off] = np.minimum(ranges[off], distance - 0.2)
    points = sensor + np.stack([np.cos(angles), np.sin(angles)], -1) * ranges[:, None]
    free = rng.random(360) < 0.08
    points[rng.random(360) < 0.02] = np.nan
    return points[~free], points[free]


@pytest.mark.parametrize('seed,params', [
    (1, {}),
    (2, dict(inflate_unknown=True, obstacle_range_m=3.5, raytrace_range_m=4.0)),
    (3, dict(footprint=[[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2], [-0.3, 0.2]], inflation_radius_m=0.8,
             min_obstacle_distance_m=0.3)),
])
def test_incremental_update_equals_a_from_scratch_recompute(seed, params):
    rng = np.random.default_rng(seed)
    settings = dict(dict(robot_radius_m=0.3, inflation_radius_m=0.55, cost_scaling_factor=10.0), **params)
    costmap = Costmap(room_with_unknown(seed), CostmapParams(**settings))
    reference = costmap.obstacles.copy()
    sensor = np.array([1.0, 0.5])
    heading = 0.0
    people = [rng.uniform([-1.0, -2.0], [7.0, 4.0]) for _ in range(3)]
    checked_unknown = most_marked = 0
    for k in range(300):
        heading += rng.normal(0.0, 0.3)
        sensor = np.clip(sensor + 0.08 * np.array([math.cos(heading), math.sin(heading)]), [-0.8, -1.8], [6.8, 3.8])
        people = [p + rng.normal(0.0, 0.1, 2) for p in people]
        points, free = random_scan(rng, sensor, people)
        if len(free):
            costmap.clear_points(free, sensor, update=bool(k % 2))
            finite = free[np.all(np.isfinite(free), axis=1)]
            if len(finite):
                brute_force_clear(costmap, reference, finite, sensor, include_end=True)
        costmap.update_obstacles(points, sensor)
        finite = points[np.all(np.isfinite(points), axis=1)]
        brute_force_clear(costmap, reference, finite, sensor, include_end=False)
        distance = np.hypot(*(finite - sensor).T)
        keep = (distance <= costmap.params.obstacle_range_m) & (distance >= costmap.params.min_obstacle_distance_m)
        cells = costmap.world_to_cell(finite[keep])
        cells = cells[costmap.in_bounds(cells)]
        reference[cells[:, 1], cells[:, 0]] = True
        if k % 97 == 50:
            costmap.clear_obstacle_layer(keep_within_m=1.0, center_xy=sensor)   # conservative reset
            c = costmap.world_to_cell(sensor)
            kept = np.zeros_like(reference)
            kept[max(c[1] - 20, 0):max(c[1] + 21, 0), max(c[0] - 20, 0):max(c[0] + 21, 0)] = True
            reference &= kept
        if k % 131 == 130:
            costmap.clear_obstacle_layer()
            reference[:] = False
        assert np.array_equal(costmap.obstacles, reference), k
        lethal, distance_m, cost = from_scratch(costmap, reference)
        assert np.array_equal(costmap.lethal, lethal), k
        assert np.array_equal(costmap.distance_m, distance_m), k
        assert np.array_equal(costmap.cost, cost), k
        most_marked = max(most_marked, int(np.count_nonzero(reference)))
        checked_unknown += int(np.count_nonzero((cost == NO_INFORMATION) & costmap.unknown))
    assert most_marked > 100 and checked_unknown > 0


def test_a_scan_that_changes_nothing_keeps_the_arrays():
    costmap = Costmap(room_with_unknown(4), CostmapParams(robot_radius_m=0.3))
    points = np.array([[2.0, 0.5], [1.0, 1.6]])
    costmap.update_obstacles(points, (1.0, 0.5))
    cost, lethal = costmap.cost, costmap.lethal
    costmap.update_obstacles(points, (1.0, 0.5))
    assert costmap.cost is cost and costmap.lethal is lethal
    costmap.update_obstacles([[2.5, 0.5]], (1.0, 0.5))      # clears (2.0, 0.5), marks (2.5, 0.5)
    ix, iy = costmap.world_to_cell(np.array([2.0, 0.5]))
    assert costmap.cost is not cost and costmap.lethal is not lethal
    # The planner may still hold the old grid: it is not changed in place.
    assert cost[iy, ix] == LETHAL_OBSTACLE and costmap.cost[iy, ix] != LETHAL_OBSTACLE
