"""Costmap: inflation costs checked by hand, footprint radii, obstacle marking and clearing."""
import math

import numpy as np
import pytest

from follower_nav.costmap import (INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE, NO_INFORMATION, Costmap,
                                  CostmapParams, footprint_radii, inflation_cost)
from follower_nav.map_io import OccupancyMap


def tiny_costmap(**overrides):
    """7 x 7 free cells of 0.1 m with one obstacle at cell (3, 3)."""
    data = np.zeros((7, 7), dtype=np.int8)
    data[3, 3] = 100
    params = CostmapParams(robot_radius_m=0.15, inflation_radius_m=0.35, cost_scaling_factor=10.0)
    for key, value in overrides.items():
        setattr(params, key, value)
    return Costmap(OccupancyMap(data, 0.1, (0.0, 0.0, 0.0)), params)


def test_inflation_costs_on_a_tiny_grid_match_the_hand_computation():
    cost = tiny_costmap().cost
    # cost[iy, ix]; distances from cell (3, 3) in metres, 252 exp(-10 (d - 0.15)) floored:
    assert cost[3, 3] == LETHAL_OBSTACLE                       # d = 0
    assert cost[4, 3] == INSCRIBED_INFLATED_OBSTACLE           # d = 0.1 <= 0.15
    assert cost[4, 4] == INSCRIBED_INFLATED_OBSTACLE           # d = 0.141
    assert cost[5, 3] == 152                                   # d = 0.2:   252 e^-0.5   = 152.8
    assert cost[5, 4] == 120                                   # d = 0.224: 252 e^-0.736 = 120.7
    assert cost[5, 5] == 66                                    # d = 0.283: 252 e^-1.328 = 66.8
    assert cost[6, 3] == 56                                    # d = 0.3:   252 e^-1.5   = 56.2
    assert cost[6, 4] == 47                                    # d = 0.316: 252 e^-1.662 = 47.8
    assert cost[6, 5] == 0                                     # d = 0.361 > 0.35
    assert cost[6, 6] == 0
    # Symmetric about the obstacle.
    assert cost[0, 3] == 56 and cost[3, 0] == 56 and cost[3, 6] == 56


def test_inflation_cost_function_edges():
    c = inflation_cost(np.array([0.0, 0.15, 0.150001, 0.55, 0.5500001 + 1e-6]), 0.15, 0.55, 10.0)
    assert list(c[:2]) == [254, 253]
    assert c[2] == 251                # just outside inscribed: floor(252 * 0.99999)
    assert c[3] == math.floor(252 * math.exp(-4.0))
    assert c[4] == 0


def test_footprint_radii_of_circle_and_rectangle():
    assert footprint_radii([], 0.3) == (0.3, 0.3)
    inscribed, circumscribed = footprint_radii([[0.3, 0.2], [0.3, -0.2], [-0.3, -0.2], [-0.3, 0.2]])
    assert inscribed == pytest.approx(0.2)
    assert circumscribed == pytest.approx(math.hypot(0.3, 0.2))
    with pytest.raises(ValueError):
        footprint_radii([[0, 0], [1, 1]])
    with pytest.raises(ValueError):
        footprint_radii([], 0.0)


def test_polygon_footprint_sets_the_inscribed_radius():
    data = np.zeros((7, 7), dtype=np.int8)
    data[3, 3] = 100
    costmap = Costmap(OccupancyMap(data, 0.1), CostmapParams(
        footprint=[[0.25, 0.15], [0.25, -0.15], [-0.25, -0.15], [-0.25, 0.15]], inflation_radius_m=0.35))
    assert costmap.inscribed_radius_m == pytest.approx(0.15)
    assert costmap.cost[5, 3] == 152


def test_unknown_cells_keep_no_information_unless_inscribed():
    data = np.full((5, 9), -1, dtype=np.int8)
    data[:, :4] = 0
    data[2, 0] = 100
    costmap = Costmap(OccupancyMap(data, 0.1), CostmapParams(robot_radius_m=0.15, inflation_radius_m=0.35))
    assert costmap.cost[2, 8] == NO_INFORMATION
    assert costmap.cost[2, 1] == INSCRIBED_INFLATED_OBSTACLE
    free_unknown = Costmap(OccupancyMap(data, 0.1), CostmapParams(track_unknown_space=False))
    assert free_unknown.cost[2, 8] == 0


def test_obstacle_layer_marks_and_clears_along_the_ray():
    data = np.zeros((20, 40), dtype=np.int8)              # 4 m x 2 m, free
    costmap = Costmap(OccupancyMap(data, 0.1), CostmapParams(robot_radius_m=0.15, inflation_radius_m=0.3,
                                                             obstacle_range_m=2.5, raytrace_range_m=3.0))
    sensor = (0.05, 1.05)
    costmap.update_obstacles([[2.05, 1.05]], sensor)      # a point 2 m ahead
    assert costmap.obstacles[10, 20]
    assert costmap.cost[10, 20] == LETHAL_OBSTACLE
    assert costmap.cost[10, 21] == INSCRIBED_INFLATED_OBSTACLE
    # The obstacle moved further: the new ray clears the old cell and marks the new one.
    costmap.update_obstacles([[2.55, 1.05]], sensor)
    assert not costmap.obstacles[10, 20] and costmap.cost[10, 20] == 0
    assert costmap.obstacles[10, 25]                       # 2.5 m: at obstacle_range, still marked
    costmap.update_obstacles([[1.55, 1.05]], sensor)
    assert costmap.obstacles[10, 15]
    # Too far to mark: 2.9 m > obstacle_range 2.5 m, but it still clears up to it.
    costmap.update_obstacles([[2.95, 1.05]], sensor)
    assert not costmap.obstacles[10, 15]
    assert not costmap.obstacles.any()
    # NaN points are ignored; clear_obstacle_layer forgets everything.
    costmap.update_obstacles([[1.05, 0.55], [np.nan, 1.0]], sensor)
    assert costmap.obstacles.sum() == 1
    costmap.clear_obstacle_layer()
    assert not costmap.obstacles.any() and costmap.cost.max() == 0


def test_static_obstacles_are_never_cleared():
    costmap = tiny_costmap()
    costmap.update_obstacles([[0.65, 0.35]], (0.05, 0.35))   # ray through the static cell (3, 3)
    assert costmap.cost[3, 3] == LETHAL_OBSTACLE


def test_conservative_reset_keeps_near_obstacles():
    data = np.zeros((20, 40), dtype=np.int8)
    costmap = Costmap(OccupancyMap(data, 0.1), CostmapParams(robot_radius_m=0.15, inflation_radius_m=0.3))
    costmap.update_obstacles([[0.55, 1.05], [3.55, 1.05]], (0.05, 1.05))
    costmap.clear_obstacle_layer(keep_within_m=1.0, center_xy=(0.05, 1.05))
    assert costmap.obstacles[10, 5] and not costmap.obstacles[10, 35]


def test_occupancy_values_translation():
    values = tiny_costmap().to_occupancy_values()
    assert values[3, 3] == 100 and values[4, 3] == 99 and values[6, 6] == 0
    assert values[5, 3] == 1 + (97 * 151) // 251
    assert values.dtype == np.int8
