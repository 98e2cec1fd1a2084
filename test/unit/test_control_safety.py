"""The safety layer: clamping, acceleration smoothing, obstacle slow-down and stop, watchdog."""
import math

import numpy as np
import pytest

from person_follower.control.interfaces import Scan
from follower_nav.map_io import OccupancyMap
from person_follower.control.safety import (MapExplainer, SafetyLayer, SafetyLimits, Watchdog, arc_blocked, arc_free_m,
                                            clearances_m,
                                            line_blocked, nearest_ahead, obstacle_speed_limit_mps)

LIMITS = SafetyLimits(max_linear_mps=0.6, max_reverse_mps=0.3, max_angular_radps=1.0,
                      max_linear_accel_mps2=0.8, max_linear_decel_mps2=1.5, max_angular_accel_radps2=2.0,
                      stop_distance_m=0.45, slow_distance_m=1.0, robot_half_width_m=0.25)


def scan_with_wall(distance_m, bearing_rad=0.0, free_m=8.0, beams=360):
    """360 beams from -pi; a single return at `distance_m` on the beam nearest `bearing_rad`."""
    increment = 2 * math.pi / beams
    ranges = [free_m] * beams
    ranges[int(round((bearing_rad + math.pi) / increment)) % beams] = distance_m
    return Scan(0.0, ranges, -math.pi, increment, range_max_m=10.0)


def settled_layer(v=0.0, w=0.0):
    layer = SafetyLayer(LIMITS)
    layer.last_v_mps, layer.last_w_radps, layer.last_s = v, w, 0.0
    return layer


def test_clamp_to_limits():
    layer = settled_layer(0.6, 1.0)
    assert layer.filter(0.1, 5.0, 3.0, None)[:2] == (0.6, 1.0)
    layer = settled_layer(-0.3, -1.0)
    assert layer.filter(0.1, -5.0, -3.0, None)[:2] == (-0.3, -1.0)


def test_acceleration_is_smoothed_and_braking_is_faster():
    layer = settled_layer()
    # 0.8 m/s^2 * 0.1 s = 0.08 m/s per cycle up; 2.0 rad/s^2 * 0.1 s = 0.2 rad/s.
    v, w, _ = layer.filter(0.1, 0.6, 1.0, None)
    assert (v, w) == pytest.approx((0.08, 0.2))
    v, w, _ = layer.filter(0.2, 0.6, 1.0, None)
    assert (v, w) == pytest.approx((0.16, 0.4))
    layer = settled_layer(0.6)
    # 1.5 m/s^2 * 0.1 s = 0.15 m/s per cycle down.
    assert layer.filter(0.1, 0.0, 0.0, None)[0] == pytest.approx(0.45)
    # Reversing from +0.1 brakes through zero at the braking rate.
    layer = settled_layer(0.1)
    assert layer.filter(0.1, -0.3, 0.0, None)[0] == pytest.approx(-0.05)


def test_non_finite_command_stops():
    layer = settled_layer(0.5, 0.5)
    assert layer.filter(0.1, float('nan'), 0.0, None) == (0.0, 0.0, 'non-finite command')


def test_clearance_only_counts_the_swept_corridor():
    # 2 m straight ahead counts; 1 m at 90 deg (y = 1 m > 0.25 m) does not.
    front, rear = clearances_m(scan_with_wall(2.0), 0.25)
    assert front == pytest.approx(2.0, abs=1e-9)
    assert rear == pytest.approx(8.0, abs=0.01)   # 8 m * cos(1 deg) beside the -pi beam
    front, _ = clearances_m(scan_with_wall(1.0, bearing_rad=math.pi / 2), 0.25)
    assert front == pytest.approx(8.0, abs=0.01)
    front, rear = clearances_m(scan_with_wall(0.3, bearing_rad=math.pi), 0.25)
    assert rear == pytest.approx(0.3)


def test_obstacle_speed_limit_is_linear_between_stop_and_slow_distance():
    assert obstacle_speed_limit_mps(0.40, LIMITS) == 0.0
    assert obstacle_speed_limit_mps(0.725, LIMITS) == pytest.approx(0.3)   # halfway: half of 0.6
    assert obstacle_speed_limit_mps(2.0, LIMITS) == 0.6


def test_obstacle_inside_stop_distance_stops_at_once_but_allows_turning():
    layer = settled_layer(0.6, 0.0)
    v, w, note = layer.filter(0.1, 0.6, 0.5, scan_with_wall(0.4))
    assert v == 0.0 and w == pytest.approx(0.2)
    assert note.startswith('obstacle stop')
    # Backing away from it is allowed (nothing behind).
    layer = settled_layer(-0.1, 0.0)
    v, _, _ = layer.filter(0.1, -0.2, 0.0, scan_with_wall(0.4))
    assert v == pytest.approx(-0.18)


def test_obstacle_in_the_slow_zone_limits_speed():
    layer = settled_layer(0.6, 0.0)
    v, _, note = layer.filter(0.1, 0.6, 0.0, scan_with_wall(0.725))
    # Limited to 0.3 m/s; braking from 0.6 at 1.5 m/s^2 gives 0.45 this cycle.
    assert v == pytest.approx(0.45)
    assert note.startswith('obstacle slow-down')


def test_watchdog_names_stale_and_missing_inputs():
    dog = Watchdog({'people': 0.4, 'pose': 0.4, 'scan': 0.5})
    assert dog.stale(10.0, {'people': 9.7, 'pose': 9.9, 'scan': 9.6}) == ''
    assert dog.stale(10.0, {'people': 9.5, 'pose': 9.9, 'scan': 9.6}) == 'people stale (0.50 s > 0.40 s)'
    assert dog.stale(10.0, {'people': 9.9, 'pose': None, 'scan': float('nan')}) == 'no pose, no scan'


def test_an_obstacle_ahead_on_the_left_turns_the_robot_right():
    # A door-frame corner 0.6 m ahead, 0.1 m to the left: closeness (1.0 - 0.6) / (1.0 - 0.45) = 0.7273,
    # so w = 0 - 0.5 * 0.7273 = -0.3636 rad/s (right, away from it), within one cycle's 0.2 rad/s ramp.
    increment = 2 * math.pi / 360
    ranges = [8.0] * 360
    bearing = math.atan2(0.1, 0.6)
    ranges[int(round((bearing + math.pi) / increment))] = math.hypot(0.6, 0.1)
    scan = Scan(0.0, ranges, -math.pi, increment, range_max_m=10.0)
    ahead_m, lateral_m = nearest_ahead(scan, 0.25)
    layer = settled_layer(0.3, -0.3)
    v, w, note = layer.filter(0.1, 0.3, 0.0, scan)
    assert w == pytest.approx(-0.5 * (1.0 - ahead_m) / 0.55)
    assert w < 0.0 and lateral_m > 0.0 and note.startswith('obstacle slow-down')
    # The mirror image turns left; with avoidance off the command is untouched.
    mirrored = Scan(0.0, ranges[::-1][1:] + ranges[::-1][:1], -math.pi, increment, range_max_m=10.0)
    assert nearest_ahead(mirrored, 0.25)[1] < 0.0
    assert settled_layer(0.3, 0.3).filter(0.1, 0.3, 0.0, mirrored)[1] > 0.0
    off = SafetyLayer(SafetyLimits(**dict(LIMITS.__dict__, avoid_turn_radps=0.0)))
    off.last_s = 0.0
    assert off.filter(0.1, 0.3, 0.0, scan)[1] == 0.0


def test_an_arc_that_clips_a_point_beside_the_corridor_is_blocked():
    # A door-frame corner 0.3 m ahead and 0.28 m right: outside the straight corridor (|y| > 0.25),
    # but a right-turning arc (v 0.3, w -1.0) sweeps the 0.30 m robot-plus-margin circle over it.
    corner = np.array([[0.3, -0.28]])
    assert arc_blocked(corner, 0.3, -1.0, 0.30, 0.2)
    assert not arc_blocked(corner, 0.3, 0.0, 0.30, 0.05)    # straight and short: stays 0.28+ m away
    assert not arc_blocked(corner, 0.3, 1.0, 0.30, 0.2)     # turning left moves away from it
    # Already touching a point behind-left: driving away from it is allowed.
    assert not arc_blocked(np.array([[-0.1, 0.2]]), 0.3, 0.0, 0.30, 0.2)


def test_arc_free_length_is_where_the_robot_first_comes_too_close():
    # Straight ahead, a corner at (0.6, 0.28): the 0.30 m circle at (x, 0) reaches it once
    # (0.6 - x)^2 + 0.28^2 < 0.30^2, i.e. x > 0.4923. Samples every 0.8 / 16 = 0.05 m: the first
    # blocked one is 0.50, so 0.45 m is free; nothing within 0.45 m: all of it is free.
    corner = np.array([[0.6, 0.28]])
    assert arc_free_m(corner, 1.3, 0.0, 0.30, 0.8) == pytest.approx(0.45)
    assert arc_free_m(corner, 1.3, 0.0, 0.30, 0.45) == pytest.approx(0.45)
    # Turning right (radius 1.3 m about (0, -1.3)): the corner stays 1.69 - 1.3 = 0.39 m away.
    assert arc_free_m(corner, 1.3, -1.0, 0.30, 0.8) == pytest.approx(0.8)


def test_a_fast_robot_brakes_for_a_corner_beside_its_path_beyond_the_stop_margin():
    # Natural-profile speeds: 1.3 m/s needs 1.3^2 / (2 * 1.5) = 0.563 m to brake, more than the
    # 0.45 - 0.25 = 0.20 m stop margin. A corner 0.28 m beside the path (outside the straight
    # corridor, so no corridor slow-down) blocks the straight arc at 0.4923 m (see above); within
    # the 0.763 m looked at (16 samples of 0.0477 m) the last free sample is 10 * 0.0477 = 0.4771 m,
    # so the robot may go no faster than sqrt(2 * 1.5 * (0.4771 - 0.20)) = 0.912 m/s.
    limits = SafetyLimits(**dict(LIMITS.__dict__, max_linear_mps=1.4, max_linear_accel_mps2=1.0,
                                 slow_distance_m=1.4, avoid_turn_radps=0.0))
    points = np.array([[0.6, 0.28], [0.6, 3.0]])
    bearings, ranges = np.arctan2(points[:, 1], points[:, 0]), np.hypot(points[:, 0], points[:, 1])
    scan = Scan(0.0, list(ranges), float(bearings[0]), float(bearings[1] - bearings[0]), range_max_m=10.0)
    assert np.allclose(scan.points_xy(), points)
    layer = SafetyLayer(limits)
    layer.last_v_mps, layer.last_w_radps, layer.last_s = 0.95, 0.0, 0.0   # within one 0.15 m/s braking step
    v, w, note = layer.filter(0.1, 1.3, 0.0, scan)
    assert v == pytest.approx(math.sqrt(2 * 1.5 * (10 * 0.7633 / 16 - 0.20)), abs=1e-3)
    # From 1.3 m/s it brakes at the full 1.5 m/s^2: 0.15 m/s in the 0.1 s cycle.
    fast = SafetyLayer(limits)
    fast.last_v_mps, fast.last_w_radps, fast.last_s = 1.3, 0.0, 0.0
    assert fast.filter(0.1, 1.3, 0.0, scan)[0] == pytest.approx(1.15)
    assert v == pytest.approx(0.912, abs=1e-3) and w == 0.0
    assert note.startswith('obstacle slow-down on the arc')
    # The old margin alone (0.20 m) saw nothing: without the braking look-ahead it would drive on at 1.3.
    assert not arc_blocked(points, 1.3, 0.0, 0.30, 0.20)


def test_line_blocked_checks_the_straight_corridor_to_the_goal():
    # Goal 3 m ahead; a wall point 1.5 m ahead, 0.28 m to the side is inside 0.30, one 0.35 m is not.
    assert line_blocked(scan_with_wall(math.hypot(1.5, 0.28), math.atan2(0.28, 1.5)), (3.0, 0.0), 0.30)
    assert not line_blocked(scan_with_wall(math.hypot(1.5, 0.35), math.atan2(0.35, 1.5)), (3.0, 0.0), 0.30)
    # A point beyond the goal does not block it.
    assert not line_blocked(scan_with_wall(4.0), (3.0, 0.0), 0.30)


def test_blocked_going_forward_turns_away_whatever_the_law_asks():
    # A corner 0.17 m ahead, 0.2 m to the right (inside the corridor: stop). Eq. 9 asks to turn
    # right (w = -0.44, towards a target behind the corner): the layer turns left at 0.5 rad/s.
    increment = 2 * math.pi / 360
    ranges = [8.0] * 360
    ranges[int(round((math.atan2(-0.2, 0.17) + math.pi) / increment))] = math.hypot(0.17, 0.2)
    scan = Scan(0.0, ranges, -math.pi, increment, range_max_m=10.0)
    layer = settled_layer(0.0, 0.5)
    v, w, note = layer.filter(0.1, 0.6, -0.44, scan)
    assert v == 0.0 and w == pytest.approx(0.5)
    assert note.startswith('obstacle stop') and note.endswith('turning away')


def scan_at(points):
    """A scan whose returns are exactly `points` (robot frame), one beam each, in bearing order."""
    points = np.asarray(points, dtype=float)
    bearings = np.arctan2(points[:, 1], points[:, 0])
    order = np.argsort(bearings)
    beams = 3600
    increment = 2 * math.pi / beams
    ranges = [math.inf] * beams
    for k in order:
        ranges[int(round((bearings[k] + math.pi) / increment)) % beams] = float(np.hypot(*points[k]))
    return Scan(0.0, ranges, -math.pi, increment, range_max_m=10.0)


def test_the_map_explains_returns_near_its_walls_only():
    # 10 x 10 cells of 0.1 m from (0, 0); the column ix = 5 (x in [0.5, 0.6)) is a wall.
    data = np.zeros((10, 10), dtype=np.int8)
    data[:, 5] = 100
    explainer = MapExplainer(OccupancyMap(data, 0.1), match_distance_m=0.2)
    # Robot at (0, 0.25) facing +x: (0.55, 0) is in the wall's cell (0 m from it); (0.35, 0) in
    # cell ix 3, whose centre is 0.2 m from the wall's centres: explained (not farther than 0.2);
    # (0.25, 0) in cell ix 2, 0.3 m: unknown; (-0.5, 0) is off the map: unknown.
    unmapped = explainer.unmapped(np.array([[0.55, 0.0], [0.35, 0.0], [0.25, 0.0], [-0.5, 0.0]]), (0.0, 0.25, 0.0))
    assert unmapped.tolist() == [False, False, True, True]
    # Facing +y from (0.55, 0.1): the point 0.3 m ahead is (0.55, 0.4), in the wall.
    assert explainer.unmapped(np.array([[0.3, 0.0]]), (0.55, 0.1, math.pi / 2)).tolist() == [False]
    # A map without walls explains nothing.
    assert MapExplainer(OccupancyMap(np.zeros((4, 4), dtype=np.int8), 0.1), 0.2).unmapped(
        np.array([[0.1, 0.1]]), (0.0, 0.0, 0.0)).tolist() == [True]


def test_an_unknown_obstacle_beside_the_path_is_kept_further_away_than_a_wall():
    # A return 0.35 m left of the straight path (a person standing 60 degrees off the heading,
    # unseen by the camera): outside the straight corridor (|y| > 0.25) and outside the wall
    # circle (0.25 + 0.05 = 0.30 m), so as a wall it is passed at 0.35 - 0.25 = 0.10 m.
    layer = settled_layer(v=0.35)
    far = scan_at([[0.4, 0.35]])
    v, _, note = layer.filter(0.1, 0.6, 0.0, far, unmapped=np.array([False]))
    assert v == pytest.approx(0.35 + 0.8 * 0.1) and note == ''          # accelerating, as before
    # Unknown, it must stay 0.25 + 0.25 = 0.50 m from the centre: the straight path reaches that
    # at x > 0.4 - sqrt(0.5^2 - 0.35^2) = 0.0429 m. From 0.6 m/s the look-ahead is the braking
    # distance 0.6^2 / (2 * 1.5) = 0.12 m in 0.04 m samples: 0.04 is free, 0.08 is not, so the
    # speed is at most sqrt(2 * 1.5 * 0.04) = 0.346 m/s.
    layer = settled_layer(v=0.35)
    v, _, note = layer.filter(0.1, 0.6, 0.0, far, unmapped=np.array([True]))
    assert v == pytest.approx(math.sqrt(2 * 1.5 * 0.04), abs=1e-6)
    assert note.startswith('unknown obstacle slow-down on the arc')
    # 0.1 m closer the first sample is already inside 0.50 m and nearing: stop, and turn away from
    # it (right, at avoid_turn_radps 0.5 rad/s; the slide for an unknown obstacle in the 0.45 m
    # corridor asked as much: 0.3 m ahead is inside the 0.45 m stop distance), ramped at
    # 2.0 rad/s^2: -0.2 rad/s in the 0.1 s cycle.
    v, w, note = settled_layer(v=0.35).filter(0.1, 0.6, 0.0, scan_at([[0.3, 0.35]]), unmapped=np.array([True]))
    assert v == 0.0 and w == pytest.approx(-0.2)
    assert note == 'unknown obstacle on the arc (v 0.60, w -0.50), turning away'
    # Turning away from the unknown obstacle, not from a nearer wall return on the other side.
    both = scan_at([[0.3, 0.35], [0.15, -0.4]])      # the wall return is the nearer (0.43 m, 0.46 m)
    v, w, note = settled_layer(v=0.35).filter(0.1, 0.6, 0.0, both, unmapped=np.array([False, True]))
    assert v == 0.0 and w < 0.0 and note.endswith('turning away')
    # As a wall the return 0.35 m to the side is outside the 0.25 m corridor: no slide, no stop.
    assert settled_layer(v=0.35).filter(0.1, 0.6, 0.0, scan_at([[0.3, 0.35]]), unmapped=np.array([False]))[:2] \
        == (pytest.approx(0.43), 0.0)
    # Driving away from it is allowed, once it is beyond arm's length (arm_length_m, 0.2 m; within
    # it, no translation at all: test_someone_at_arm_length_behind_or_beside_stops_any_translation).
    v, _, _ = settled_layer(v=0.3).filter(0.1, 0.3, 0.0, scan_at([[-0.1, 0.5]]), unmapped=np.array([True]))
    assert v == pytest.approx(0.3)


def test_a_door_of_mapped_frames_still_passes():
    # A 0.8 m door: frames 0.4 m either side, 0.3 m ahead. As the map's walls (0.30 m circle) the
    # centred robot passes at full speed; taken as unknown (0.50 m) the door would be shut.
    door = scan_at([[0.3, 0.4], [0.3, -0.4]])
    v, _, note = settled_layer(v=0.6).filter(0.1, 0.6, 0.0, door, unmapped=np.array([False, False]))
    assert v == pytest.approx(0.6) and note == ''
    v, _, note = settled_layer(v=0.6).filter(0.1, 0.6, 0.0, door, unmapped=np.array([True, True]))
    assert v == 0.0 and 'unknown obstacle' in note


def test_the_controller_leaves_the_returns_of_predicted_people_to_the_crossing_check():
    from person_follower.control import ControllerConfig, FollowerController, RobotPose
    # A 4 x 4 m free map with a wall along x = 3.9 m; the robot at (1, 2) facing +x.
    data = np.zeros((40, 40), dtype=np.int8)
    data[:, 39] = 100
    controller = FollowerController(ControllerConfig())
    scan = scan_at([[0.8, -0.1], [2.9, 0.3], [0.8, 1.0]])          # in bearing order
    robot = RobotPose(0.0, 1.0, 2.0, 0.0)
    assert controller._unmapped(robot, scan) is None                # no map: every return a wall
    controller.set_map(OccupancyMap(data, 0.1))
    # (2.9, 0.3) is at x = 3.9, in the wall; the other two are in free space: unknown.
    assert controller._unmapped(robot, scan).tolist() == [True, False, True]
    # A predicted person at (1.0, -0.1) (radius 0.25): the return 0.2 m off is theirs (within
    # 0.25 + 0.15 m), kept person_clearance_m away by the crossing check; the other stays unknown.
    people = np.array([[1.0, -0.1, 0.0, 0.0, 0.25]])
    assert controller._unmapped(robot, scan, people).tolist() == [False, False, True]


def test_someone_at_arm_length_behind_or_beside_stops_any_translation():
    # corner_occluder episode 29 (paper/lr, seed 1): the robot stood after its goal, a walker
    # waited 0.03 m behind it, and the controller drove off, heading away, at 0.03-0.15 m/s while
    # turning: moving with a person within 0.2 m. Unknown returns (not the map's walls: maybe a
    # person) at arm's length all round stop the translation; the turn stays (a round base).
    behind = scan_with_wall(0.25 + 0.05, bearing_rad=math.pi)          # 0.05 m behind the footprint
    unknown = np.ones(len(behind.points_xy()), dtype=bool)
    layer = settled_layer()
    v, w, note = layer.filter(0.1, 0.15, 0.6, behind, unmapped=unknown)
    assert v == 0.0 and w == pytest.approx(0.2) and note.startswith('standing: someone 0.05 m away')
    # A wall there (the map explains it) does not: the robot drives away from it.
    v, _, _ = settled_layer().filter(0.1, 0.15, 0.6, behind, unmapped=~unknown)
    assert v > 0.0
    # Nor someone 0.3 m away (beyond arm_length_m, 0.2 m).
    far = scan_with_wall(0.25 + 0.3, bearing_rad=math.pi)
    v, _, _ = settled_layer().filter(0.1, 0.15, 0.6, far, unmapped=np.ones(len(far.points_xy()), dtype=bool))
    assert v > 0.0
    # Reversing away from someone in front, too.
    ahead = scan_with_wall(0.25 + 0.1, bearing_rad=0.0)
    v, _, _ = settled_layer(-0.1).filter(0.1, -0.2, 0.0, ahead, unmapped=np.ones(len(ahead.points_xy()), dtype=bool))
    assert v == 0.0


def test_a_predicted_person_at_arm_length_beside_the_robot_stops_any_translation():
    # A tracked person (x, y, vx, vy, radius) 0.1 m off the footprint on the left, standing: the
    # robot does not drive past them; 0.4 m off, it does.
    free = scan_with_wall(8.0)
    for gap_m, moves in ((0.1, False), (0.4, True)):
        people = np.array([[0.0, 0.25 + 0.25 + gap_m, 0.0, 0.0, 0.25]])
        v, _, _ = settled_layer(0.3).filter(0.1, 0.3, 0.0, free, people=people)
        assert (v > 0.0) == moves, gap_m


def test_scan_points_are_computed_once_and_read_only():
    scan = Scan(1.0, [1.0, float('nan'), 2.0, 50.0, 0.01, 3.0], -math.pi, math.pi / 3, origin_x_m=0.1)
    points = scan.points_xy()
    assert points is scan.points_xy()                 # one computation per scan (several uses per cycle)
    assert not points.flags.writeable
    ranges, angles = np.array([1.0, 2.0, 3.0]), -math.pi + math.pi / 3 * np.array([0, 2, 5])
    assert np.array_equal(points, np.column_stack((ranges * np.cos(angles) + 0.1, ranges * np.sin(angles))))
    used = Scan(1.0, [1.0, 2.0], 0.0, 0.1)
    used.points_xy()
    assert used == Scan(1.0, [1.0, 2.0], 0.0, 0.1) and 'points' not in repr(used)   # the cache is no field


def test_speed_profile_is_np_clip_bit_for_bit():
    from person_follower.control.crossing import speed_profile
    rng = np.random.default_rng(3)
    t = 0.1 * np.arange(1, 21)
    for _ in range(1000):
        v0, target = rng.uniform(-1.0, 1.5, 2)
        accel, decel = rng.uniform(0.1, 3.0, 2)
        rising = abs(target) > abs(v0) and v0 * target >= 0.0
        rate = accel if rising else decel
        expected = v0 + np.clip(target - v0, -rate * t, rate * t)
        assert np.array_equal(speed_profile(v0, target, t, accel, decel), expected)
