"""Global planner: optimal costs against a brute-force Dijkstra, tolerance and failure reasons."""
import heapq
import math

import numpy as np
import pytest

from follower_nav.costmap import Costmap, CostmapParams
from follower_nav.global_planner import CostmapPlanner, GlobalPlannerParams, PlanningError, _corridor_search
from follower_nav.map_io import OccupancyMap


def brute_force_dijkstra(weight, start, goal):
    """Plain heapq Dijkstra, 8-connected, step cost = length * (w_a + w_b) / 2; cells (ix, iy)."""
    h, w = weight.shape
    best = {start: 0.0}
    queue = [(0.0, start)]
    while queue:
        d, (x, y) = heapq.heappop(queue)
        if (x, y) == goal:
            return d
        if d > best.get((x, y), math.inf):
            continue
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                nx, ny = x + dx, y + dy
                if (dx, dy) == (0, 0) or not (0 <= nx < w and 0 <= ny < h) or not np.isfinite(weight[ny, nx]):
                    continue
                nd = d + math.hypot(dx, dy) * 0.5 * (weight[y, x] + weight[ny, nx])
                if nd < best.get((nx, ny), math.inf):
                    best[(nx, ny)] = nd
                    heapq.heappush(queue, (nd, (nx, ny)))
    return math.inf


def random_costmap(rng, size=24, fill=0.25, resolution=0.1):
    data = np.where(rng.random((size, size)) < fill, 100, 0).astype(np.int8)
    data[:2, :2] = 0
    data[-2:, -2:] = 0
    params = CostmapParams(robot_radius_m=0.05, inflation_radius_m=0.3, cost_scaling_factor=5.0)
    return Costmap(OccupancyMap(data, resolution), params)


def path_cost(cells, weight):
    steps = np.diff(cells, axis=0)
    lengths = np.hypot(steps[:, 0], steps[:, 1])
    w = weight[cells[:, 1], cells[:, 0]]
    return float(np.sum(lengths * 0.5 * (w[:-1] + w[1:])))


@pytest.mark.parametrize('seed', range(8))
def test_path_cost_equals_brute_force_dijkstra(seed):
    rng = np.random.default_rng(seed)
    costmap = random_costmap(rng)
    planner = CostmapPlanner(costmap, GlobalPlannerParams(goal_tolerance_m=0.0))
    weight = planner.weights()
    start, goal = (0, 0), (23, 23)
    expected = brute_force_dijkstra(weight, start, goal)
    cells, cost = planner.search(weight, start, goal)
    if not np.isfinite(expected):
        assert cells is None
        return
    assert cost == pytest.approx(expected, rel=1e-9)
    # The returned cells are a connected path whose own cost is that optimum.
    assert np.all(np.abs(np.diff(cells, axis=0)) <= 1)
    assert path_cost(cells, weight) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize('seed', range(4))
def test_coarse_to_fine_search_is_near_optimal_and_complete(seed):
    rng = np.random.default_rng(100 + seed)
    costmap = random_costmap(rng, size=60, fill=0.2)
    params = GlobalPlannerParams(hierarchical_min_cells=1, coarse_target_cells=100)
    planner = CostmapPlanner(costmap, params)
    weight = planner.weights()
    expected = brute_force_dijkstra(weight, (0, 0), (59, 59))
    # The coarse-to-fine search itself, without the full-grid fallback of search().
    cells, cost = planner._search_coarse_to_fine(weight, (0, 0), (59, 59))
    if not np.isfinite(expected):
        assert cells is None
        return
    assert expected - 1e-9 <= cost <= 1.05 * expected
    assert path_cost(cells, weight) == pytest.approx(cost, rel=1e-9)


@pytest.mark.parametrize('seed, f', [(0, 4), (1, 7), (2, 5)])
def test_corridor_search_over_every_block_is_the_exact_optimum(seed, f):
    # The fine stage alone (no fallback), with every block in the corridor; 7 does not
    # divide 30, so partial blocks at the border are exercised too.
    rng = np.random.default_rng(200 + seed)
    costmap = random_costmap(rng, size=30, fill=0.2)
    weight = CostmapPlanner(costmap).weights()
    band = np.ones((-(-30 // f), -(-30 // f)), dtype=bool)
    expected = brute_force_dijkstra(weight, (0, 0), (29, 29))
    cells, cost = _corridor_search(weight, band, f, (0, 0), (29, 29))
    if not np.isfinite(expected):
        assert cells is None
        return
    assert cost == pytest.approx(expected, rel=1e-9)
    assert path_cost(cells, weight) == pytest.approx(expected, rel=1e-9)
    assert tuple(cells[0]) == (0, 0) and tuple(cells[-1]) == (29, 29)


def test_corridor_search_stays_in_the_corridor():
    costmap = random_costmap(np.random.default_rng(5), size=30, fill=0.0)
    weight = CostmapPlanner(costmap).weights()
    band = np.zeros((6, 6), dtype=bool)
    band[0, :] = True                     # blocks of 5 cells: the bottom row of blocks only
    cells, _ = _corridor_search(weight, band, 5, (0, 0), (0, 29))     # (row, col) start and goal
    assert cells is not None and cells[:, 1].max() < 5
    assert _corridor_search(weight, band, 5, (0, 0), (29, 29))[0] is None   # goal outside the band


def corridor_costmap():
    """A 3 m x 1 m free room of 0.1 m cells with walls around and a wall block in the middle."""
    data = np.zeros((12, 32), dtype=np.int8)
    data[0, :] = data[-1, :] = data[:, 0] = data[:, -1] = 100
    data[1:7, 15:17] = 100                       # a wall from the bottom, gap above y = 0.7 m
    return Costmap(OccupancyMap(data, 0.1), CostmapParams(robot_radius_m=0.1, inflation_radius_m=0.3))


def test_plan_goes_around_the_wall_and_stays_in_passable_cells():
    costmap = corridor_costmap()
    planner = CostmapPlanner(costmap)
    path = planner.make_plan((0.35, 0.35), (2.85, 0.35))
    assert np.allclose(path[0], (0.35, 0.35)) and np.allclose(path[-1], (2.85, 0.35))
    assert path[:, 1].max() > 0.75                # over the wall, which ends at y = 0.7 m
    assert np.all(costmap.cost_at(path) < 253)
    assert np.all(np.hypot(*np.diff(path, axis=0).T) < 0.2)


def test_goal_in_obstacle_moves_to_the_nearest_free_cell_within_tolerance():
    costmap = corridor_costmap()
    planner = CostmapPlanner(costmap, GlobalPlannerParams(goal_tolerance_m=0.4))
    goal = (1.55, 0.35)                           # inside the middle wall
    path = planner.make_plan((0.35, 0.35), goal)
    assert planner.last_goal_moved
    assert costmap.cost_at(path[-1]) < 253
    assert math.dist(path[-1], goal) <= 0.4 + 1e-9
    strict = CostmapPlanner(costmap, GlobalPlannerParams(goal_tolerance_m=0.1))
    with pytest.raises(PlanningError) as err:
        strict.make_plan((0.35, 0.35), goal)
    assert err.value.code == PlanningError.GOAL_IN_OBSTACLE and err.value.permanent


def test_goal_outside_map_and_unreachable_goal_are_errors_with_reasons():
    costmap = corridor_costmap()
    planner = CostmapPlanner(costmap)
    with pytest.raises(PlanningError) as err:
        planner.make_plan((0.35, 0.35), (10.0, 0.5))
    assert err.value.code == PlanningError.GOAL_OUTSIDE_MAP and err.value.permanent
    assert 'outside the map' in str(err.value)
    data = corridor_costmap().map.data.copy()
    data[:, 15:17] = 100                          # close the gap: the right half is unreachable
    closed = Costmap(OccupancyMap(data, 0.1), CostmapParams(robot_radius_m=0.1, inflation_radius_m=0.3))
    with pytest.raises(PlanningError) as err:
        CostmapPlanner(closed).make_plan((0.35, 0.35), (2.85, 0.35))
    assert err.value.code == PlanningError.NO_PATH and not err.value.permanent


def test_dynamic_obstacle_on_goal_is_not_permanent():
    costmap = corridor_costmap()
    costmap.update_obstacles([[2.85, 0.45]], (0.35, 0.45))
    planner = CostmapPlanner(costmap, GlobalPlannerParams(goal_tolerance_m=0.0))
    with pytest.raises(PlanningError) as err:
        planner.make_plan((0.35, 0.35), (2.85, 0.45))
    assert err.value.code == PlanningError.GOAL_IN_OBSTACLE and not err.value.permanent


def test_unknown_space_is_used_only_when_allowed():
    data = np.full((10, 30), -1, dtype=np.int8)
    data[:, :5] = 0
    data[:, 25:] = 0
    costmap = Costmap(OccupancyMap(data, 0.1), CostmapParams(robot_radius_m=0.05, inflation_radius_m=0.1))
    planner = CostmapPlanner(costmap, GlobalPlannerParams(allow_unknown=True))
    assert len(planner.make_plan((0.2, 0.5), (2.8, 0.5)))
    with pytest.raises(PlanningError):
        CostmapPlanner(costmap, GlobalPlannerParams(allow_unknown=False)).make_plan((0.2, 0.5), (2.8, 0.5))


def test_start_inside_inflation_escapes_to_a_free_cell():
    costmap = corridor_costmap()
    path = CostmapPlanner(costmap).make_plan((0.15, 0.35), (2.85, 0.35))   # 0.05 m from the wall
    assert np.allclose(path[0], (0.15, 0.35))
    assert np.all(costmap.cost_at(path[1:]) < 253)
