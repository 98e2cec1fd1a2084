"""Eq. 9 and eq. 10 with numbers computed by hand, and the searching behaviours."""
import math

import pytest

from person_follower.control.control_laws import (LopGains, RandomSearch, RotateSearch, TrackingGains,
                                                  lop_command, tracking_command)
from follower_nav.geometry import wrap_angle
from person_follower.control.interfaces import RobotPose


def test_eq9_forward_speed_from_box_area():
    # 0.5 A = 0.5 * 640 * 480 = 153600 px^2; a = 53600 -> V = 85e-7 * 100000 = 0.85 m/s.
    v, _ = tracking_command(320.0, 53600.0, 640, 480)
    assert v == pytest.approx(0.85)
    # a larger than 0.5 A: backwards, V = 85e-7 * (153600 - 203600) = -0.425 m/s.
    v, _ = tracking_command(320.0, 203600.0, 640, 480)
    assert v == pytest.approx(-0.425)


def test_eq9_a_target_left_of_centre_turns_the_robot_left_rep103():
    # c_u = 220 < 320: the target is on the left of the image; REP 103 positive w is CCW (left).
    # w = 258.8e-7 * (320 - 220)^2 = 258.8e-7 * 10000 = 0.2588 rad/s.
    _, w = tracking_command(220.0, 153600.0, 640, 480)
    assert w == pytest.approx(0.2588)
    # The mirror image turns right by the same amount: the sign the printed square loses.
    _, w = tracking_command(420.0, 153600.0, 640, 480)
    assert w == pytest.approx(-0.2588)
    _, w = tracking_command(320.0, 153600.0, 640, 480)
    assert w == 0.0


def test_eq9_uses_the_image_size_of_the_message():
    # 320 x 240: A/2 = 38400, centre u = 160; a = 38400 -> V = 0; c_u = 60 -> w = k_tw * 100^2.
    v, w = tracking_command(60.0, 38400.0, 320, 240, TrackingGains())
    assert v == pytest.approx(0.0)
    assert w == pytest.approx(0.2588)


def test_eq10_by_hand():
    # Robot at (1, 1) facing 0.5 rad, LOP at (4, 5): distance 5 m, bearing atan2(4, 3) = 0.92730 rad.
    v, w = lop_command(RobotPose(0.0, 1.0, 1.0, 0.5), (4.0, 5.0))
    assert v == pytest.approx(5.0)
    assert w == pytest.approx(math.atan2(4.0, 3.0) - 0.5)
    assert w == pytest.approx(0.42730, abs=1e-5)
    gains = LopGains(k_lv=0.5, k_lw=2.0, turn_in_place_rad=0.6)
    v, w = lop_command(RobotPose(0.0, 1.0, 1.0, 0.5), (4.0, 5.0), gains)
    assert (v, w) == pytest.approx((2.5, 0.85459), abs=1e-5)


def test_eq10_turns_first_when_the_lop_is_far_off_the_heading():
    # LOP straight behind-left: heading error pi/2 > 0.6 rad -> turn in place, w = +pi/2 (left).
    v, w = lop_command(RobotPose(0.0, 0.0, 0.0, 0.0), (0.0, 2.0))
    assert v == 0.0
    assert w == pytest.approx(math.pi / 2)


def test_eq10_wraps_the_heading_error():
    # Robot facing 3.0 rad, LOP at bearing -3.0 rad: -6.0 wraps to 2*pi - 6 = +0.28319 (a small left turn).
    robot = RobotPose(0.0, 0.0, 0.0, 3.0)
    goal = (math.cos(-3.0), math.sin(-3.0))
    v, w = lop_command(robot, goal)
    assert w == pytest.approx(2 * math.pi - 6.0)
    assert v == pytest.approx(1.0)
    assert wrap_angle(math.pi) == pytest.approx(-math.pi)
    assert wrap_angle(-7.0) == pytest.approx(-7.0 + 2 * math.pi)


def test_rotate_search_turns_towards_the_side_last_seen():
    search = RotateSearch(0.6)
    search.start(0.0, turn_left=True)
    assert search.command(1.0, math.inf) == (0.0, 0.6)
    search.start(0.0, turn_left=False)
    assert search.command(1.0, math.inf) == (0.0, -0.6)


def test_random_search_turns_then_drives_and_is_deterministic():
    def run(seed):
        search = RandomSearch(1.0, 0.3, 1.0, 2.0, 1.0, seed=seed)
        search.start(0.0, turn_left=True)
        return [search.command(0.1 * k, 5.0) for k in range(100)]
    commands = run(3)
    assert commands == run(3)
    assert commands != run(4)
    # It starts by turning left, and spends some cycles driving straight at 0.3 m/s.
    assert commands[0] == (0.0, 1.0)
    assert (0.3, 0.0) in commands
    assert all(c in ((0.0, 1.0), (0.0, -1.0), (0.3, 0.0)) for c in commands)


def test_random_search_does_not_drive_into_a_close_obstacle():
    search = RandomSearch(1.0, 0.3, 1.0, 2.0, min_clearance_m=1.0, seed=0)
    search.start(0.0, turn_left=True)
    commands = [search.command(0.1 * k, 0.5) for k in range(100)]
    assert all(v == 0.0 for v, _ in commands)
