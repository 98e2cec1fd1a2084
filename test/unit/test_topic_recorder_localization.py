"""The demo's recorder judges the localizer's amcl_pose against the simulator's truth."""
import math
from types import SimpleNamespace

import pytest
import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry

from person_follower.evaluation.judge import localization_error
from person_follower.evaluation.topic_recorder import TopicRecorder


def truth(t, x, y):
    msg = Odometry()
    msg.header.stamp = rospy.Time.from_sec(t)
    msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
    return msg


def estimate(t, x, y):
    msg = PoseWithCovarianceStamped()
    msg.header.stamp = rospy.Time.from_sec(t)
    msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
    return msg


def test_amcl_pose_is_judged_against_the_truth_at_its_stamp():
    recorder = TopicRecorder(SimpleNamespace(name='hand', success=None))
    for k in range(10):
        recorder.robot(truth(0.1 * k, float(k), 0.0))
    # The filter 0.01 .. 0.10 m off at the truth's stamps; a NaN estimate and one at a stamp
    # the truth never had (0.55 s) are not judged.
    for k in range(10):
        recorder.pose_estimate(estimate(0.1 * k, float(k), 0.01 * (k + 1)))
    recorder.pose_estimate(estimate(0.3, math.nan, 0.0))
    recorder.pose_estimate(estimate(0.55, 0.0, 9.0))
    error = localization_error(recorder.snapshot())
    assert error['samples'] == 10
    assert error['p50_m'] == pytest.approx(0.05)      # nearest rank: the 5th of 10
    assert error['p95_m'] == pytest.approx(0.10)      # the 10th
    assert error['max_m'] == pytest.approx(0.10)


def test_without_a_localizer_there_is_no_error():
    recorder = TopicRecorder(SimpleNamespace(name='hand', success=None))
    recorder.robot(truth(0.0, 0.0, 0.0))
    assert localization_error(recorder.snapshot()) is None
