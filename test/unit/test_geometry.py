"""The one wrap_angle, yaw <-> quaternion pair and box IoU, on numbers checkable by hand."""
import math

import numpy as np
import pytest

from follower_nav.geometry import quaternion_from_yaw, wrap_angle, yaw_from_quaternion
from person_follower.geometry import box_area_px, intersection_px, iou, match_detections


def test_wrap_angle_numbers():
    assert wrap_angle(0.0) == 0.0
    assert wrap_angle(3.0 * math.pi / 2.0) == pytest.approx(-math.pi / 2.0)
    assert wrap_angle(-3.0 * math.pi / 2.0) == pytest.approx(math.pi / 2.0)
    assert wrap_angle(7.0) == pytest.approx(7.0 - 2.0 * math.pi)
    assert wrap_angle(math.pi) == pytest.approx(-math.pi)          # [-pi, pi): pi wraps to -pi
    assert wrap_angle(-math.pi) == pytest.approx(-math.pi)
    assert type(wrap_angle(1)) is float and type(wrap_angle(np.float64(1.0))) is float


def test_wrap_angle_arrays_elementwise():
    wrapped = wrap_angle(np.array([0.5, 2.0 * math.pi + 0.5, -2.0 * math.pi + 0.5, 4.0]))
    assert isinstance(wrapped, np.ndarray)
    assert wrapped == pytest.approx([0.5, 0.5, 0.5, 4.0 - 2.0 * math.pi])


def test_quaternion_of_a_yaw_by_hand():
    # A quarter turn about z: (0, 0, sin(pi/4), cos(pi/4)).
    assert quaternion_from_yaw(math.pi / 2.0) == pytest.approx((0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)))
    assert quaternion_from_yaw(0.0) == (0.0, 0.0, 0.0, 1.0)
    assert quaternion_from_yaw(math.pi) == pytest.approx((0.0, 0.0, 1.0, 0.0))


def test_yaw_of_a_quaternion_by_hand():
    assert yaw_from_quaternion(0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)) == pytest.approx(math.pi / 2.0)
    assert yaw_from_quaternion(0.0, 0.0, 0.0, 2.0) == 0.0                     # not unit: normalised first
    assert yaw_from_quaternion(0.0, 0.0, -3.0, 3.0) == pytest.approx(-math.pi / 2.0)
    assert math.isnan(yaw_from_quaternion(0.0, 0.0, 0.0, 0.0))               # no rotation
    assert math.isnan(yaw_from_quaternion(0.0, 0.0, math.nan, 1.0))


def test_yaw_quaternion_round_trip():
    for yaw in np.linspace(-math.pi + 1e-9, math.pi - 1e-9, 25):
        assert yaw_from_quaternion(*quaternion_from_yaw(yaw)) == pytest.approx(yaw, abs=1e-12)


def test_ros_messages_use_the_same_pair():
    ros_msgs = pytest.importorskip('follower_nav.ros_msgs')
    q = ros_msgs.yaw_to_quaternion(math.pi / 2.0)
    assert (q.x, q.y, q.z, q.w) == quaternion_from_yaw(math.pi / 2.0)
    assert ros_msgs.quaternion_to_yaw(q) == pytest.approx(math.pi / 2.0)


def test_iou_by_hand():
    # Inclusive pixel boxes: (0, 0, 9, 9) is 10 x 10 = 100 px.
    assert iou((0, 0, 9, 9), (0, 0, 9, 9)) == 1.0
    assert iou((0, 0, 9, 9), (5, 0, 14, 9)) == pytest.approx(50.0 / 150.0)   # overlap 5 x 10
    assert iou((0, 0, 9, 9), (5, 5, 14, 14)) == pytest.approx(25.0 / 175.0)  # overlap 5 x 5
    assert iou((0, 0, 9, 9), (10, 0, 19, 9)) == 0.0                          # touching, no shared pixel
    assert iou((0, 0, 9, 9), (9, 9, 18, 18)) == pytest.approx(1.0 / 199.0)   # one shared pixel
    assert iou((0, 0, 9, 9), (2, 2, 3, 3)) == pytest.approx(4.0 / 100.0)     # inside


def test_box_area_and_intersection_by_hand():
    assert box_area_px((0, 0, 9, 9)) == 100 and box_area_px((3, 4, 3, 4)) == 1
    assert intersection_px((0, 0, 9, 9), (5, 5, 14, 14)) == 25
    assert intersection_px((0, 0, 9, 9), (10, 0, 19, 9)) == 0 and intersection_px((0, 0, 9, 9), (20, 20, 29, 29)) == 0
    assert intersection_px((0, 0, 9, 9), (2, 2, 3, 3)) == 4


def test_match_detections_highest_confidence_first():
    truths = [(0, 0, 9, 9), (100, 0, 109, 9)]
    # The 0.9 detection takes the first truth (IoU 1/3 would also pass 0.3); the 0.8 one overlaps
    # only the first, already found: it matches nobody. The second truth is missed.
    found, unmatched = match_detections([(0.8, (5, 0, 14, 9)), (0.9, (0, 0, 9, 9))], truths, 0.3)
    assert found == [True, False] and unmatched == 1
    # With the order of confidence reversed, the 0.9 one at IoU 1/3 takes it first.
    found, unmatched = match_detections([(0.9, (5, 0, 14, 9)), (0.8, (0, 0, 9, 9))], truths, 0.3)
    assert found == [True, False] and unmatched == 1
    # Below the IoU threshold nothing matches.
    assert match_detections([(0.9, (5, 0, 14, 9))], truths, 0.5) == ([False, False], 1)
    assert match_detections([], truths, 0.5) == ([False, False], 0)
