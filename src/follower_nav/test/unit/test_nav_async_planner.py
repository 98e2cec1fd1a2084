"""The global planner beside the control loop (planner_worker.AsyncPlanner, Navigator.async_planner):
the same plans as inline, a cycle that never waits for a search, pre-emption without a stop."""
import math
import time

import numpy as np

from follower_nav.costmap import Costmap
from follower_nav.global_planner import CostmapPlanner
from follower_nav.local_planner import DWAPlanner
from follower_nav.map_io import OccupancyMap
from follower_nav.navigator import NavState, Navigator
from follower_nav.planner_worker import AsyncPlanner


def corridor_map(width=400, height=300, resolution=0.05):
    grid = np.zeros((height, width), dtype=np.int8)
    grid[0, :] = grid[-1, :] = 100
    grid[:, 0] = grid[:, -1] = 100
    grid[:200, 200] = 100           # a wall with a gap at the top: plans go round it
    return OccupancyMap(grid, resolution)


def navigator(async_planner=False):
    costmap = Costmap(corridor_map())
    nav = Navigator(costmap, CostmapPlanner(costmap), DWAPlanner(costmap=costmap))
    if async_planner:
        nav.async_planner = AsyncPlanner(costmap, nav.global_planner.params)
    return nav


def wait_for(planner, limit_s=30.0):
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        result = planner.take()
        if result is not None:
            return result
        time.sleep(0.01)
    raise AssertionError('no plan within %.0f s' % limit_s)


def test_the_child_plans_as_inline():
    costmap = Costmap(corridor_map())
    inline = CostmapPlanner(costmap).make_plan((2.0, 2.0), (18.0, 2.0))
    planner = AsyncPlanner(costmap, CostmapPlanner(costmap).params)
    try:
        planner.request(1, (2.0, 2.0), (18.0, 2.0), costmap.cost, 5.0)
        assert planner.pending(1)
        result = wait_for(planner)
        assert (result.goal_id, result.requested_s, result.error) == (1, 5.0, None)
        np.testing.assert_allclose(result.path, inline)
        assert max(result.path[:, 1]) > 10.0        # round the wall, through the gap
        assert not planner.pending(1)
        planner.request(2, (2.0, 2.0), (50.0, 2.0), costmap.cost, 6.0)   # outside the map
        result = wait_for(planner)
        assert result.path is None and result.error[0] == 'goal_outside_map' and result.error[2]
    finally:
        planner.close()
    assert not planner.alive


def test_step_never_waits_for_a_search_and_drives_on_the_plan():
    nav = navigator(async_planner=True)
    try:
        nav.set_goal((18.0, 2.0), 0.0)
        pose, now = (2.0, 2.0, 0.0), 0.0
        command = nav.step(pose, (0.0, 0.0), now, 0.1)
        # The cycle asked and returned: no search in it (a wall-clock bound would fail under load).
        assert command.reason == 'waiting for a plan' and command.v_mps == 0.0
        assert len(nav.plan) == 0          # inline, the same step would have made the plan
        wait = time.monotonic()
        while len(nav.plan) == 0:
            now += 0.1
            nav.step(pose, (0.0, 0.0), now, 0.1)
            assert time.monotonic() - wait < 60.0
            time.sleep(0.02)
        assert nav.plan_goal == nav.goal_count and nav.state == NavState.ACTIVE
        # A new goal pre-empts: the old plan is driven on until the new one comes.
        old_plan = nav.plan
        nav.set_goal((18.0, 12.0), now)
        command = nav.step(pose, (0.3, 0.0), now + 0.1, 0.1)
        assert nav.plan is old_plan and command.reason != 'waiting for a plan'
        assert nav.async_planner.pending(nav.goal_count)
        result = wait_for(nav.async_planner)
        assert result.goal_id == nav.goal_count
    finally:
        nav.async_planner.close()


def test_a_dead_child_falls_back_to_inline_planning():
    nav = navigator(async_planner=True)
    nav.async_planner.close()
    nav.set_goal((18.0, 2.0), 0.0)
    nav.step((2.0, 2.0, 0.0), (0.0, 0.0), 0.0, 0.1)
    assert len(nav.plan) and nav.plan_goal == nav.goal_count
    assert math.hypot(*(nav.plan[-1, :2] - (18.0, 2.0))) < 0.05


def test_a_finished_goal_plan_is_not_driven_on_for_the_next():
    nav = navigator()
    nav.set_goal((18.0, 2.0), 0.0)
    nav.step((2.0, 2.0, 0.0), (0.0, 0.0), 0.0, 0.1)
    nav.cancel()
    nav.async_planner = AsyncPlanner(nav.costmap, nav.global_planner.params)
    try:
        nav.set_goal((18.0, 12.0), 1.0)
        assert len(nav.plan) == 0
        assert nav.step((2.0, 2.0, 0.0), (0.0, 0.0), 1.0, 0.1).reason == 'waiting for a plan'
    finally:
        nav.async_planner.close()
