"""Navigator (move_base's state machine): success, failure reasons, pre-emption, recovery."""
import math

import numpy as np
import pytest

from follower_nav.costmap import Costmap, CostmapParams
from follower_nav.global_planner import CostmapPlanner, GlobalPlannerParams
from follower_nav.local_planner import DWAPlanner, LocalPlannerParams
from follower_nav.map_io import OccupancyMap
from follower_nav.navigator import NavState, Navigator, NavigatorParams, scan_in_map

DT = 0.1


def room_map():
    """6 m x 3 m room of 0.05 m cells; a wall from the bottom at x = 3 m leaves a 1.2 m gap at the top;
    a closed 1 m box in the lower-right corner is unreachable."""
    data = np.zeros((60, 120), dtype=np.int8)
    data[:2, :] = data[-2:, :] = data[:, :2] = data[:, -2:] = 100
    data[:36, 59:61] = 100                         # the wall, up to y = 1.8 m
    data[2:22, 98:100] = 100                       # box x [4.9, 6], y [0, 1.1]: west side
    data[20:22, 98:118] = 100                      # and its top
    return OccupancyMap(data, 0.05)


def make_navigator(**nav):
    costmap = Costmap(room_map(), CostmapParams(robot_radius_m=0.25))
    planner = CostmapPlanner(costmap, GlobalPlannerParams(goal_tolerance_m=0.3))
    # Every obstacle point here is a wall (unknown_padding_m off, as before it existed): these
    # tests are about planning, recoveries and aborts, not the room kept round unknown obstacles
    # (test_nav_local_planner), which would add escape turns to the rings below.
    local = DWAPlanner(LocalPlannerParams(robot_radius_m=0.2, collision_padding_m=0.03, unknown_padding_m=0.03),
                       costmap)
    params = NavigatorParams(**nav)
    return Navigator(costmap, planner, local, params)


def integrate(pose, v, w, dt=DT):
    x, y, yaw = pose
    return (x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw + w * dt)


def run(navigator, pose, t0=0.0, duration_s=60.0, obstacles=None):
    """Kinematic loop; returns (final pose, last command, time, commands)."""
    velocity = (0.0, 0.0)
    t = t0
    commands = []
    while t < t0 + duration_s:
        if obstacles is not None:
            navigator.update_obstacles(obstacles, pose[:2])
        command = navigator.step(pose, velocity, t, DT)
        commands.append(command)
        if command.state in NavState.TERMINAL:
            break
        pose = integrate(pose, command.v_mps, command.w_radps)
        velocity = (command.v_mps, command.w_radps)
        t += DT
    return pose, commands[-1], t, commands


def test_reaches_a_goal_behind_the_wall_within_tolerance():
    navigator = make_navigator()
    navigator.set_goal((4.2, 1.5, -math.pi / 2), 0.0)
    pose, last, t, commands = run(navigator, (1.0, 0.6, 0.0))
    assert last.state == NavState.SUCCEEDED and last.reason == 'goal reached'
    assert math.dist(pose[:2], (4.2, 1.5)) <= 0.2 + 1e-6
    assert abs(math.remainder(pose[2] + math.pi / 2, 2 * math.pi)) <= 0.2 + 1e-6
    assert (last.v_mps, last.w_radps) == (0.0, 0.0)
    assert max(c.v_mps for c in commands) > 0.4                 # it drove, not crept


def test_goal_outside_the_map_aborts_at_once_with_the_reason():
    navigator = make_navigator()
    navigator.set_goal((20.0, 1.0), 0.0)
    command = navigator.step((1.0, 1.0, 0.0), (0.0, 0.0), 0.0, DT)
    assert command.state == NavState.ABORTED and command.reason.startswith('goal_outside_map')
    assert (command.v_mps, command.w_radps) == (0.0, 0.0)


def test_goal_inside_a_wall_beyond_the_tolerance_aborts_at_once():
    navigator = make_navigator()
    navigator.set_goal((3.0, 0.5), 0.0)                  # inside the 0.1 m wall, 0.35 m+ from free space
    command = navigator.step((1.0, 1.0, 0.0), (0.0, 0.0), 0.0, DT)
    assert command.state == NavState.ABORTED and command.reason.startswith('goal_in_obstacle')


def test_goal_near_a_wall_is_moved_within_tolerance_and_reached():
    navigator = make_navigator()
    navigator.set_goal((1.0, 0.15), 0.0)                  # 0.05 m from the bottom wall: inscribed
    pose, last, _, _ = run(navigator, (1.0, 1.2, -math.pi / 2))
    assert last.state == NavState.SUCCEEDED
    assert math.dist(pose[:2], (1.0, 0.15)) <= 0.3 + 0.2


def test_unreachable_goal_aborts_after_the_planner_patience_and_the_recoveries():
    navigator = make_navigator(planner_patience_s=2.0)
    navigator.set_goal((5.5, 0.5), 0.0)                   # inside the closed box
    commands = []
    for k in range(600):
        command = navigator.step((1.0, 1.0, 0.0), (0.0, 0.0), k * DT, DT)
        commands.append((k * DT, command))
        if command.state == NavState.ABORTED:
            break
    assert command.state == NavState.ABORTED and command.reason.startswith('no_path')
    # Planning is retried for the patience (2 s) before the first recovery, as in move_base.
    first_recovery = next(t for t, c in commands if c.reason.startswith('recovery:'))
    assert first_recovery == pytest.approx(2.0)
    assert all(c.state == NavState.ACTIVE and c.reason.startswith('no_path') for t, c in commands if t < 2.0)
    navigator = make_navigator(planner_patience_s=2.0, recovery_behavior_enabled=False)
    navigator.set_goal((5.5, 0.5), 0.0)
    for k in range(30):
        command = navigator.step((1.0, 1.0, 0.0), (0.0, 0.0), k * DT, DT)
        if command.state == NavState.ABORTED:
            break
    assert k * DT == pytest.approx(2.0) and 'recovery is disabled' in command.reason


def test_a_new_goal_preempts_without_stopping():
    navigator = make_navigator()
    navigator.set_goal((2.5, 0.6, 0.0), 0.0)
    pose, last, t, _ = run(navigator, (0.5, 0.6, 0.0), duration_s=2.5)
    assert last.state == NavState.ACTIVE and last.v_mps > 0.2
    navigator.set_goal((2.0, 2.3, math.pi / 2), t)
    velocity = (last.v_mps, last.w_radps)
    for _ in range(10):                                    # the first second after the new goal
        command = navigator.step(pose, velocity, t, DT)
        assert command.state == NavState.ACTIVE
        assert command.v_mps > 0.0                         # never a stop in between
        pose = integrate(pose, command.v_mps, command.w_radps)
        velocity = (command.v_mps, command.w_radps)
        t += DT
    pose, last, _, _ = run(navigator, pose, t0=t)
    assert last.state == NavState.SUCCEEDED and math.dist(pose[:2], (2.0, 2.3)) <= 0.2 + 1e-6


def ring(center, radius_m, n=90):
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.stack([center[0] + radius_m * np.cos(a), center[1] + radius_m * np.sin(a)], axis=1)


def test_a_robot_boxed_in_by_unseen_obstacles_recovers_then_aborts_stuck():
    # Points only the local planner sees (no sensor origin: not marked in the costmap),
    # 0.3 m around a 0.2 m robot: it can turn on the spot but never leave.
    navigator = make_navigator(oscillation_timeout_s=3.0)
    navigator.set_goal((5.0, 2.3), 0.0)
    points = ring((1.0, 1.0), 0.3)
    velocity, pose, t, commands = (0.0, 0.0), (1.0, 1.0, 0.0), 0.0, []
    while t < 120.0:
        navigator.update_obstacles(points)
        command = navigator.step(pose, velocity, t, DT)
        commands.append(command)
        if command.state in NavState.TERMINAL:
            break
        pose = integrate(pose, command.v_mps, command.w_radps)
        velocity, t = (command.v_mps, command.w_radps), t + DT
    reasons = [c.reason for c in commands]
    assert command.state == NavState.ABORTED and command.reason.startswith('stuck: no progress')
    # The default behaviours, each once, in order: clear the obstacle layer, back up, rotate.
    started = [r for previous, r in zip([''] + reasons, reasons) if r.startswith('recovery:') and r != previous]
    assert started == ['recovery: clear_costmap', 'recovery: back_up', 'recovery: rotate']
    assert math.dist(pose[:2], (1.0, 1.0)) < 0.3 - 0.2      # it never drove into the ring


def test_recovery_behaviours_follow_the_configured_order():
    navigator = make_navigator(oscillation_timeout_s=3.0,
                               recovery_behaviors=('conservative_reset', 'rotate', 'clear_costmap', 'back_up'))
    navigator.set_goal((5.0, 2.3), 0.0)
    points = ring((1.0, 1.0), 0.3)
    velocity, pose, t, reasons = (0.0, 0.0), (1.0, 1.0, 0.0), 0.0, []
    first_s = None
    while t < 120.0:
        navigator.update_obstacles(points)
        command = navigator.step(pose, velocity, t, DT)
        if command.reason.startswith('recovery:') and first_s is None:
            first_s = t
        reasons.append(command.reason)
        if command.state in NavState.TERMINAL:
            break
        pose = integrate(pose, command.v_mps, command.w_radps)
        velocity, t = (command.v_mps, command.w_radps), t + DT
    started = [r for previous, r in zip([''] + reasons, reasons) if r.startswith('recovery:') and r != previous]
    assert started == ['recovery: conservative_reset', 'recovery: rotate', 'recovery: clear_costmap',
                       'recovery: back_up']
    # The first one starts once the robot has made no progress for oscillation_timeout_s.
    assert first_s == pytest.approx(3.0 + DT, abs=DT + 1e-9)
    with pytest.raises(ValueError, match='recovery_behaviors: unknown spin'):
        NavigatorParams(recovery_behaviors=('clear_costmap', 'spin')).validate()


def test_start_inside_an_obstacle_ring_runs_the_recoveries_then_aborts_with_the_planning_reason():
    navigator = make_navigator(planner_patience_s=1.0)
    navigator.set_goal((5.0, 2.3), 0.0)
    _, last, _, commands = run(navigator, (1.0, 1.0, 0.0), duration_s=120.0, obstacles=ring((1.0, 1.0), 0.3))
    assert last.state == NavState.ABORTED and last.reason.startswith('start_in_obstacle')
    assert 'after the recovery behaviours' in last.reason
    assert any(c.reason == 'recovery: rotate' for c in commands)


def test_cancel_stops_and_ends():
    navigator = make_navigator()
    navigator.set_goal((4.0, 1.0), 0.0)
    navigator.step((1.0, 1.0, 0.0), (0.0, 0.0), 0.0, DT)
    navigator.cancel()
    command = navigator.step((1.0, 1.0, 0.0), (0.3, 0.0), 0.1, DT)
    assert command.state == NavState.CANCELLED and (command.v_mps, command.w_radps) == (0.0, 0.0)


def test_back_up_leaves_a_door_frame_it_touches_but_not_into_a_wall_behind():
    from follower_nav.recovery import BackUpRecovery
    frame = np.array([[0.03, 0.24]])                   # beside the robot, a little ahead: touching
    recovery = BackUpRecovery(distance_m=0.3, speed_mps=0.1, robot_radius_m=0.25)
    recovery.start((0.0, 0.0, 0.0), 0.0, None)
    assert recovery.step((0.0, 0.0, 0.0), 0.1, frame) == (-0.1, 0.0, False)
    wall_behind = np.array([[-0.45, 0.0]])             # reversing 0.3 m would leave 0.15 m
    recovery.start((0.0, 0.0, 0.0), 0.0, None)
    assert recovery.step((0.0, 0.0, 0.0), 0.1, wall_behind) == (0.0, 0.0, True)
    beside_behind = np.array([[-0.03, 0.24]])          # touching, a little behind: it would graze it
    recovery.start((0.0, 0.0, 0.0), 0.0, None)
    assert recovery.step((0.0, 0.0, 0.0), 0.1, beside_behind) == (0.0, 0.0, True)


def test_scan_in_map_marks_returns_and_clears_along_max_range_beams():
    # A laser at (1, 2) facing +y; 4 beams at -90, 0, 90, 180 deg from its heading (+x, +y, -x, -y).
    ranges = [2.0, math.inf, 0.01, 9.0]          # a return, nothing, too near, beyond range_max
    points, free = scan_in_map((1.0, 2.0, math.pi / 2), ranges, -math.pi / 2, math.pi / 2, 0.05, 8.0, 3.0)
    assert points == pytest.approx(np.array([[3.0, 2.0]]))              # 2 m along +x
    assert free == pytest.approx(np.array([[1.0, 5.0], [1.0, -1.0]]))  # 3 m along +y and along -y
    points, free = scan_in_map((0.0, 0.0, 0.0), [math.nan, 1.0], 0.0, 1.0, 0.05, 8.0, 3.0)
    assert points == pytest.approx(np.array([[math.cos(1.0), math.sin(1.0)]])) and free.shape == (0, 2)
