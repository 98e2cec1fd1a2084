"""DWA local planner: never a colliding command in random obstacle fields, limits, goal handling."""
import json
import math
import os
from dataclasses import replace

import numpy as np
import pytest
import yaml
from scipy.spatial import cKDTree

from follower_nav.costmap import Costmap, CostmapParams
from follower_nav.local_planner import (DWAPlanner, LocalPlannerParams, LocalStatus, OscillationDetector,
                                        points_in_convex_polygon, rollout, rollout_accelerating)
from follower_nav.map_io import OccupancyMap

DT = 0.1
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def straight_plan(start_xy, goal_xy, spacing=0.05):
    n = max(2, int(math.dist(start_xy, goal_xy) / spacing) + 1)
    return np.linspace(start_xy, goal_xy, n)


def random_field(rng, robot_xy, keep_out_m):
    """Clusters of points (people, boxes) around the robot, none within keep_out_m of it."""
    centres = rng.uniform(-2.5, 2.5, (rng.integers(3, 12), 2)) + robot_xy
    points = np.vstack([c + rng.normal(0.0, 0.12, (25, 2)) for c in centres])
    return points[np.hypot(*(points - robot_xy).T) > keep_out_m]


def test_rollout_is_the_exact_arc():
    poses = rollout((0.0, 0.0, 0.0), np.array([1.0, 1.0]), np.array([1.0, 0.0]), math.pi / 2, 1)
    assert poses[0, 0] == pytest.approx([1.0, 1.0, math.pi / 2])      # quarter circle of radius 1
    assert poses[1, 0] == pytest.approx([math.pi / 2, 0.0, 0.0])      # straight line


@pytest.mark.parametrize('seed', range(4))
def test_never_picks_a_colliding_trajectory_in_random_obstacle_fields(seed):
    rng = np.random.default_rng(seed)
    params = LocalPlannerParams(robot_radius_m=0.25, collision_padding_m=0.05)
    planner = DWAPlanner(params)
    radius = params.robot_radius_m + params.collision_padding_m
    steps = int(round(params.sim_time_s / params.sim_dt_s))
    moving = 0
    for _ in range(60):
        planner.reset()
        pose = (0.0, 0.0, rng.uniform(-math.pi, math.pi))
        velocity = (rng.uniform(0.0, params.max_vel_x), rng.uniform(-1.0, 1.0))
        obstacles = random_field(rng, np.zeros(2), radius + 0.02)
        heading = rng.uniform(-math.pi, math.pi)
        plan = straight_plan((0.0, 0.0), (3.0 * math.cos(heading), 3.0 * math.sin(heading)))
        v, w, status = planner.compute_velocity(pose, velocity, plan, obstacles, DT)
        if status == LocalStatus.NO_TRAJECTORY:
            assert (v, w) == (0.0, 0.0)
            continue
        assert status == LocalStatus.OK
        # Within the dynamic window and the limits.
        assert abs(v - velocity[0]) <= params.acc_lim_x * DT + 1e-9
        assert abs(w - velocity[1]) <= params.acc_lim_theta * DT + 1e-9
        assert params.min_vel_x - 1e-9 <= v <= params.max_vel_x + 1e-9
        assert abs(w) <= params.max_vel_theta + 1e-9
        # The chosen arc keeps the footprint clear of every point over the horizon.
        arc = rollout(pose, [v], [w], params.sim_dt_s, steps)[0]
        gaps = arc[:, None, :2] - obstacles[None, :, :]
        clearance = np.min(np.hypot(gaps[..., 0], gaps[..., 1]))
        assert clearance >= radius
        moving += v > 0.05
    assert moving >= 20          # the test is not satisfied by a planner that never moves


def test_polygon_footprint_never_collides():
    rng = np.random.default_rng(7)
    rectangle = [[0.35, 0.2], [0.35, -0.2], [-0.25, -0.2], [-0.25, 0.2]]
    params = LocalPlannerParams(footprint=rectangle, collision_padding_m=0.03)
    planner = DWAPlanner(params)
    steps = int(round(params.sim_time_s / params.sim_dt_s))
    polygon = np.array(rectangle)
    checked = 0
    for _ in range(40):
        planner.reset()
        pose = (0.0, 0.0, rng.uniform(-math.pi, math.pi))
        obstacles = random_field(rng, np.zeros(2), 0.5)
        plan = straight_plan((0.0, 0.0), tuple(rng.uniform(-3, 3, 2)))
        v, w, status = planner.compute_velocity(pose, (0.2, 0.0), plan, obstacles, DT)
        if status != LocalStatus.OK:
            continue
        for x, y, yaw in rollout(pose, [v], [w], params.sim_dt_s, steps)[0]:
            rel = obstacles - (x, y)
            c, s = math.cos(yaw), math.sin(yaw)
            local = np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=-1)
            assert not points_in_convex_polygon(local, polygon, params.collision_padding_m).any()
        checked += 1
    assert checked >= 20


def test_points_in_convex_polygon():
    square = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]], dtype=float)      # clockwise
    inside = points_in_convex_polygon(np.array([[0, 0], [0.9, 0.9], [1.1, 0], [0, -1.05]]), square, 0.0)
    assert list(inside) == [True, True, False, False]
    assert points_in_convex_polygon(np.array([[1.04, 0.0]]), square[::-1], 0.05)[0]   # padded, CCW


def test_drives_straight_at_a_goal_ahead_and_accelerates_within_limits():
    planner = DWAPlanner(LocalPlannerParams())
    plan = straight_plan((0, 0), (3, 0))
    v, w, status = planner.compute_velocity((0.0, 0.0, 0.0), (0.0, 0.0), plan, [], DT)
    assert status == LocalStatus.OK
    assert v == pytest.approx(0.1)                 # acc_lim_x 1.0 m/s^2 over 0.1 s
    assert abs(w) < 0.05


def cruise_speed(planner, start_v, periods=40):
    """The speed a planner settles at on a straight 30 m plan, driving its own commands."""
    plan = straight_plan((0, 0), (30, 0))
    x, v = 0.0, start_v
    for _ in range(periods):
        v, _, status = planner.compute_velocity((x, 0.0, 0.0), (v, 0.0), plan, [], DT)
        assert status == LocalStatus.OK
        x += v * DT
    return v


def test_a_fast_profile_reaches_its_top_speed_on_a_straight_plan():
    # The natural-walker profile: 1.4 m/s top speed, 1.6 s rollouts, the local goal 2.3 m ahead.
    fast = LocalPlannerParams(max_vel_x=1.4, acc_lim_x=1.2, lookahead_m=2.3)
    assert cruise_speed(DWAPlanner(fast), 1.0) >= 1.3
    # With the local goal 1.0 m ahead the best rollout ends there: 1.0 m / 1.6 s = 0.62 m/s is
    # as fast as it drives, whatever max_vel_x says (what the natural profile did before); validate
    # refuses that configuration.
    capped = DWAPlanner(fast)
    capped.params = LocalPlannerParams(max_vel_x=1.4, acc_lim_x=1.2, lookahead_m=1.0)   # past validate
    assert cruise_speed(capped, 1.0) < 0.75
    with pytest.raises(ValueError, match='lookahead_m'):
        DWAPlanner(capped.params)


def test_wall_ahead_is_avoided_using_the_costmap():
    data = np.zeros((40, 40), dtype=np.int8)
    data[:, 20] = 100                              # a wall at x = 1.0 m across the whole map
    costmap = Costmap(OccupancyMap(data, 0.05), CostmapParams(robot_radius_m=0.25))
    planner = DWAPlanner(LocalPlannerParams(), costmap)
    plan = straight_plan((0.3, 1.0), (1.8, 1.0))   # a plan (wrongly) through the wall
    v, w, status = planner.compute_velocity((0.3, 1.0, 0.0), (0.5, 0.0), plan, None, DT)
    # 0.7 m from the wall at 0.5 m/s: only braking and turning arcs stay clear.
    arc = rollout((0.3, 1.0, 0.0), [v], [w], 0.1, 16)[0]
    assert status == LocalStatus.NO_TRAJECTORY or arc[:, 0].max() < 1.0 - 0.25 - 0.05 + 0.025


def test_goal_reached_and_rotation_to_the_goal_yaw():
    params = LocalPlannerParams(xy_goal_tolerance_m=0.2, yaw_goal_tolerance_rad=0.1)
    planner = DWAPlanner(params)
    plan = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, math.pi / 2]])
    v, w, status = planner.compute_velocity((0.9, 0.05, math.pi / 2 - 0.05), (0.0, 0.0), plan, [], DT)
    assert (v, w, status) == (0.0, 0.0, LocalStatus.GOAL_REACHED)
    planner.reset()
    v, w, status = planner.compute_velocity((0.9, 0.05, 0.0), (0.0, 0.0), plan, [], DT)
    assert status == LocalStatus.OK and v == 0.0
    assert w == pytest.approx(params.acc_lim_theta * DT)       # turning left (+), acceleration-limited
    no_yaw = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, np.nan]])
    _, _, status = planner.compute_velocity((0.9, 0.05, 3.0), (0.0, 0.0), no_yaw, [], DT)
    assert status == LocalStatus.GOAL_REACHED


def test_oscillation_detector():
    detector = OscillationDetector(timeout_s=5.0, distance_m=0.3)
    assert not detector.update((0.0, 0.0, 0.0), 0.0)
    assert not detector.update((0.2, 0.0, 0.0), 4.0)
    assert detector.update((0.1, 0.0, 0.0), 5.5)               # only 0.2 m in 5.5 s
    assert not detector.update((0.4, 0.0, 0.0), 6.0)           # progress resets the timer
    assert not detector.update((0.4, 0.0, 0.0), 10.9)
    assert detector.update((0.4, 0.0, 0.0), 11.1)
    assert not OscillationDetector(0.0, 0.3).update((0, 0, 0), 100.0)   # disabled


def test_bad_plan_gives_no_trajectory():
    planner = DWAPlanner()
    assert planner.compute_velocity((0, 0, 0), (0, 0), np.zeros((0, 2)), [], DT) == \
        (0.0, 0.0, LocalStatus.NO_TRAJECTORY)
    assert planner.compute_velocity((0, 0, 0), (0, 0), [[np.nan, 0.0], [1.0, 0.0]], [], DT)[2] == \
        LocalStatus.NO_TRAJECTORY


def door_frame():
    """The end of a wall along y = 0.6 m from x = -1 to the frame's corner at (0.0, 0.6)."""
    xs = np.arange(-1.0, 0.001, 0.02)
    return np.column_stack([xs, np.full_like(xs, 0.6)])


def test_inside_the_padding_it_turns_to_face_away_then_drives_out():
    # The robot 0.26 m from the frame's corner (inside 0.25 + 0.05 padding), heading 30 deg
    # left: every forward arc comes closer to the corner, the goal is ahead-left beyond it.
    params = LocalPlannerParams(robot_radius_m=0.25, collision_padding_m=0.05)
    planner = DWAPlanner(params)
    pose = (0.03, 0.34, math.radians(30.0))
    plan = straight_plan(pose[:2], (2.0, 1.5))
    v, w, status = planner.compute_velocity(pose, (0.0, 0.0), plan, door_frame(), DT)
    # Away from the corner is straight down (-90 deg): turn right, on the spot.
    assert status == LocalStatus.OK and v == 0.0 and w < -0.2
    # Facing away (-80 deg): the best forward arc, which moves away from the corner.
    pose = (0.03, 0.34, math.radians(-80.0))
    v, w, status = planner.compute_velocity(pose, (0.0, 0.0), plan, door_frame(), DT)
    assert status == LocalStatus.OK and v > 0.0
    end = rollout(pose, np.array([v]), np.array([w]), params.sim_dt_s, 16)[0, -1]
    assert math.dist(end[:2], (0.0, 0.6)) > math.dist(pose[:2], (0.0, 0.6))


def move_base_local_planner_params():
    with open(os.path.join(ROOT, 'config', 'move_base.yaml')) as f:
        return LocalPlannerParams(**yaml.safe_load(f)['local_planner'])


def test_from_rest_in_the_lab_door_it_drives_instead_of_standing():
    # Recorded (test/unit/data/dwa_lab_door.json): the robot at rest in the lab door, 0.47 m
    # from the nearest obstacle point, its local goal (1 m along the plan) 1.6 deg left of
    # its heading. Every rollout
    # is collision-free, yet arcs at the only speed reachable in one period from rest
    # (0.1 m/s for the whole horizon) gained less than they lost to the door frame's
    # proximity and the plan's distance, and the robot turned on the spot for 6 s.
    with open(os.path.join(ROOT, 'test', 'unit', 'data', 'dwa_lab_door.json')) as f:
        case = json.load(f)
    params = move_base_local_planner_params()
    planner = DWAPlanner(params)
    obstacles = np.array(case['obstacles'])
    v, w, status = planner.compute_velocity(case['pose'], case['velocity'], case['plan'], obstacles, case['dt'])
    assert status == LocalStatus.OK
    assert v == pytest.approx(params.acc_lim_x * case['dt'])       # accelerating, within the limit
    assert abs(w - case['velocity'][1]) <= params.acc_lim_theta * case['dt'] + 1e-9
    # The trajectory it scored (speeding up towards a faster target) and the command held
    # over the horizon both keep the footprint clear of every point.
    radius = params.robot_radius_m + params.collision_padding_m
    held = rollout(case['pose'], [v], [w], params.sim_dt_s, int(round(params.sim_time_s / params.sim_dt_s)))[0]
    for trajectory in (planner.last_trajectory, held):
        gaps = trajectory[:, None, :2] - obstacles[None, :, :]
        assert np.min(np.hypot(gaps[..., 0], gaps[..., 1])) >= radius
    # And it leaves the door: the scored trajectory ends farther along the plan than it starts.
    plan = np.array(case['plan'])[:, :2]
    assert math.dist(planner.last_trajectory[-1, :2], plan[-1]) < math.dist(case['pose'][:2], plan[-1]) - 0.3
    # Without the accelerating rollouts (the planner as it was) it stands, turning on the spot.
    params.accel_samples = 0
    v, w, status = DWAPlanner(params).compute_velocity(case['pose'], case['velocity'], case['plan'], obstacles,
                                                       case['dt'])
    assert status == LocalStatus.OK and v == 0.0


def door_jamb():
    """The recorded doorway (test/unit/data/dwa_door_jamb.json) and a planner with the natural-walker
    profile it ran with (move_base.yaml with its overlay): (case, params, planner, obstacles, plan)."""
    with open(os.path.join(ROOT, 'test', 'unit', 'data', 'dwa_door_jamb.json')) as f:
        case = json.load(f)
    params = replace(move_base_local_planner_params(), max_vel_x=1.4, max_vel_theta=2.0, acc_lim_x=1.2,
                     lookahead_m=2.3)
    return case, params, DWAPlanner(params), np.array(case['obstacles']), np.array(case['plan'])


def test_just_outside_the_padding_at_a_jamb_it_turns_away_and_drives_round_it():
    # Recorded (test/unit/data/dwa_door_jamb.json): at rest in a doorway, 0.309 m from the jamb's
    # corner (9 mm outside 0.25 + 0.05), facing the goal beyond the jamb (33 deg left). Every
    # forward arc comes closer to the jamb, and the robot, outside the padding, turned on the spot
    # to face the goal and stood there for 6 s until move_base's recovery.
    case, params, planner, obstacles, plan = door_jamb()
    pose, velocity = tuple(case['pose']), tuple(case['velocity'])
    start_to_goal = math.dist(pose[:2], plan[-1, :2])
    closest = np.inf
    for _ in range(60):                                    # 6 s, the base doing what it is told
        v, w, status = planner.compute_velocity(pose, velocity, plan, obstacles, case['dt'])
        assert status == LocalStatus.OK
        pose = tuple(rollout(pose, np.array([v]), np.array([w]), case['dt'], 1)[0, 0])
        velocity = (v, w)
        closest = min(closest, float(np.min(np.hypot(*(obstacles - np.array(pose[:2])).T))))
    assert closest >= params.robot_radius_m                # never touched the jamb
    assert math.dist(pose[:2], plan[-1, :2]) < start_to_goal - 1.0


def test_round_a_jamb_the_local_goal_is_the_farthest_plan_point_in_sight():
    # The same door (test/unit/data/dwa_door_jamb.json), the robot at rest 0.40 m from the jamb,
    # facing its goal beyond it (30 deg left), with the natural profile's 2.3 m lookahead: the plan
    # point 2.3 m ahead lies behind the jamb. Scored by the distance to that point, standing still
    # beat every forward arc and the robot stood 6 s (paper_two_corners, lop_search/lr, episode 4).
    case, params, planner, obstacles, plan = door_jamb()
    pose, velocity = (4.29, 0.22, math.radians(30.0)), (0.0, 0.0)
    _, local_goal = planner._local_path(plan[:, :2], pose[:2], cKDTree(obstacles))
    # The local goal is in sight: the footprint clears the jamb all along the way to it.
    way = np.linspace(pose[:2], local_goal, 50)
    assert np.min(cKDTree(obstacles).query(way)[0]) >= params.robot_radius_m + params.collision_padding_m
    planner.reset()
    closest = np.inf
    for _ in range(80):                                    # 8 s, the base doing what it is told
        v, w, status = planner.compute_velocity(pose, velocity, plan, obstacles, case['dt'])
        if status == LocalStatus.GOAL_REACHED:
            break
        assert status == LocalStatus.OK
        pose = tuple(rollout(pose, np.array([v]), np.array([w]), case['dt'], 1)[0, 0])
        velocity = (v, w)
        closest = min(closest, float(np.min(np.hypot(*(obstacles - np.array(pose[:2])).T))))
    assert closest >= params.robot_radius_m
    assert math.dist(pose[:2], plan[-1, :2]) <= params.xy_goal_tolerance_m + 0.05


def test_accelerating_rollout_distance_and_its_constant_limit():
    # 0.1 m/s held 0.1 s, then +1 m/s^2 to 0.5 m/s (0.4 s), then 0.5 m/s for 1.1 s:
    # 0.01 + (0.1 * 0.4 + 0.5 * 0.16) + 0.55 = 0.68 m straight ahead in 1.6 s.
    poses = rollout_accelerating((0.0, 0.0, 0.0), 0.1, [0.5], 1.0, [0.0], 0.1, 0.1, 16)
    assert poses[0, -1] == pytest.approx([0.68, 0.0, 0.0])
    assert poses[0, 0] == pytest.approx([0.01, 0.0, 0.0])
    # A target equal to the start speed is the constant arc.
    same = rollout_accelerating((1.0, 2.0, 0.3), 0.4, [0.4], 1.0, [0.8], 0.1, 0.1, 16)
    assert same == pytest.approx(rollout((1.0, 2.0, 0.3), [0.4], [0.8], 0.1, 16), abs=1e-9)


def test_a_return_the_map_does_not_explain_is_kept_unknown_padding_away():
    # 3 x 2 m at 0.05 m, walls along y = 0 and y = 2. The robot at (0.3, 1.0) at 0.5 m/s, its plan
    # straight on to (2.5, 1.0); a scan return at (1.2, 1.35), 0.35 m beside the plan (a person
    # standing out of the camera's view). As a wall it only needs 0.25 + 0.05 = 0.30 m: the robot
    # drives straight past at 0.35 m; unknown, no rollout may bring the centre within 0.25 + 0.25 =
    # 0.50 m of it while approaching it: the robot veers right.
    data = np.zeros((40, 60), dtype=np.int8)
    data[0, :] = data[39, :] = 100
    plan = straight_plan((0.3, 1.0), (2.5, 1.0))
    person = np.array([[1.2, 1.35]])

    def closest_approach(data, unknown_padding_m):
        costmap = Costmap(OccupancyMap(data, 0.05), CostmapParams(robot_radius_m=0.25))
        params = LocalPlannerParams(robot_radius_m=0.25, collision_padding_m=0.05, unknown_padding_m=unknown_padding_m)
        planner = DWAPlanner(params, costmap)
        v, w, status = planner.compute_velocity((0.3, 1.0, 0.0), (0.5, 0.0), plan, person, DT)
        assert status == LocalStatus.OK
        arc = rollout((0.3, 1.0, 0.0), [v], [w], params.sim_dt_s, 16)[0]
        return float(np.hypot(arc[:, 0] - 1.2, arc[:, 1] - 1.35).min()), w

    approach, w = closest_approach(data, 0.25)
    assert approach >= 0.50 - 1e-9 and w < 0.0
    approach, w = closest_approach(data, 0.05)       # the old margin: straight past at wall distance
    assert approach == pytest.approx(0.35, abs=0.01) and w == 0.0
    walled = data.copy()
    walled[26:, 24] = 100                            # a wall from (1.2, 1.3) up: the return is the map's
    assert closest_approach(walled, 0.25)[0] < 0.50


def test_inside_the_unknown_padding_it_may_slide_round_the_person_and_get_past():
    # A 2.2 m corridor (walls x = 0 and x = 2.2, 0.05 m cells); a person standing against its east
    # wall, centre (1.6, 2.0), 0.22 m radius: 16 scan returns on the near half of the circle, none in
    # the map. The robot (radius 0.25) already stands 0.43 m from the nearest return (inside
    # 0.25 + 0.25 = 0.50), at (1.05, 1.65) facing 110 deg, its plan straight north to (0.9, 5.0).
    # To pass it must go round: at y = 2.0 its centre must be at x <= 1.6 - 0.22 - 0.50 = 0.88, with
    # every step forward it nears some return on the person's north side while its nearest one
    # recedes. Judged point by point (no return may come closer), every forward arc was refused and
    # the robot turned to and fro on the spot (paper_distractors, natural walkers, belief episode
    # 18: 36 s, then a failure). Judged by the nearest return, it slides round at no less than the
    # 0.43 m it started at, and gets past.
    data = np.zeros((120, 44), dtype=np.int8)
    data[:, 0] = data[:, 43] = 100
    costmap = Costmap(OccupancyMap(data, 0.05), CostmapParams(robot_radius_m=0.25))
    params = replace(move_base_local_planner_params(), robot_radius_m=0.25, footprint=[],
                     collision_padding_m=0.05, unknown_padding_m=0.25)
    planner = DWAPlanner(params, costmap)
    angles = np.linspace(math.pi / 2, 3 * math.pi / 2, 16)
    person = np.c_[1.6 + 0.22 * np.cos(angles), 2.0 + 0.22 * np.sin(angles)]
    plan = straight_plan((1.05, 1.65), (0.9, 5.0))
    pose, velocity = (1.05, 1.65, math.radians(110.0)), (0.0, 0.0)
    start = float(np.min(np.hypot(*(person - np.array(pose[:2])).T)))
    assert start == pytest.approx(0.43, abs=0.01)
    closest = start
    for _ in range(100):                                   # 10 s, the base doing what it is told
        v, w, status = planner.compute_velocity(pose, velocity, plan, person, DT)
        if status == LocalStatus.GOAL_REACHED or pose[1] > 3.0:
            break
        pose = tuple(rollout(pose, np.array([v]), np.array([w]), DT, 1)[0, 0])
        velocity = (v, w)
        closest = min(closest, float(np.min(np.hypot(*(person - np.array(pose[:2])).T))))
    assert pose[1] > 3.0, 'stuck beside the person at (%.2f, %.2f)' % pose[:2]
    assert closest >= start - 0.01
