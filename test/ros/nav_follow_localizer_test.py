#!/usr/bin/python3
"""rostest: follow_integration_test's checks, plus progress and localization error.

Extra parameters (~name):
  max_stall_s (float)                   no stretch longer than this, between the first TRACKING and the
                                        end, in which the robot travelled under STALL_TRAVEL_M while the
                                        target was farther than NEAR_TARGET_M (standing close behind a
                                        standing target is no stall)
  max_localization_error_p95_m (float)  95th percentile of |tf map -> base_link - truth|, sampled at
                                        10 Hz (sim time) once the robot has driven STALL_TRAVEL_M
"""
import math
import os
import sys

import numpy as np
import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from follow_integration_test import FollowIntegrationTest  # noqa: E402

STALL_TRAVEL_M = 0.2
NEAR_TARGET_M = 2.0


def longest_stall_s(samples, start_s, min_travel_m=STALL_TRAVEL_M, near_target_m=NEAR_TARGET_M):
    """(duration, start time) of the longest stretch after start_s in which the robot moved less
    than min_travel_m from where the stretch began while the target was farther than near_target_m."""
    longest, longest_start = 0.0, None
    anchor = None                     # (time, xy) where the current stretch began
    for s in samples:
        if s.time_s < start_s or s.target_xy is None:
            continue
        near = math.dist(s.robot_xy, s.target_xy) <= near_target_m
        if anchor is None or near or math.dist(s.robot_xy, anchor[1]) >= min_travel_m:
            anchor = None if near else (s.time_s, s.robot_xy)
            continue
        if s.time_s - anchor[0] > longest:
            longest, longest_start = s.time_s - anchor[0], anchor[0]
    return longest, longest_start


class FollowWithLocalizer(FollowIntegrationTest):
    def setUp(self):
        super().setUp()
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.errors = []
        self.truth_pose = None
        self.driven_m, self.last_xy = 0.0, None
        rospy.Subscriber('/sim/ground_truth/robot', Odometry, self.on_truth_robot, queue_size=50)
        self.sampler = rospy.Timer(rospy.Duration(0.1), self.sample_error)

    def on_truth_robot(self, msg):
        self.truth_pose = (msg.header.stamp, msg.pose.pose.position.x, msg.pose.pose.position.y)
        xy = self.truth_pose[1:]
        if self.last_xy is not None:
            self.driven_m += math.dist(xy, self.last_xy)
        self.last_xy = xy

    def sample_error(self, _event):
        if self.truth_pose is None or self.driven_m < STALL_TRAVEL_M:
            return
        stamp, x, y = self.truth_pose
        try:
            t = self.tf_buffer.lookup_transform('map', 'base_link', stamp, rospy.Duration(0.05))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return
        self.errors.append(math.hypot(t.transform.translation.x - x, t.transform.translation.y - y))

    def test_follow(self):
        super().test_follow()
        self.sampler.shutdown()
        record = self.recorder.snapshot()     # callbacks still run on rospy's threads
        start_s = next((c.time_s for c in record.transitions if c.current == 'TRACKING'), 0.0)
        stall_s, stall_start = longest_stall_s(record.samples, start_s)
        p95 = float(np.percentile(self.errors, 95)) if self.errors else float('nan')
        rospy.loginfo('nav_follow_localizer: longest stall %.1f s (from %s), localization error p95 %.3f m, '
                      'max %.3f m over %d samples', stall_s, stall_start, p95,
                      max(self.errors) if self.errors else float('nan'), len(self.errors))
        self.assertLessEqual(stall_s, rospy.get_param('~max_stall_s'),
                             'no progress for %.1f s from t = %.1f s' % (stall_s, stall_start or -1))
        self.assertGreater(len(self.errors), 100, 'too few localization samples')
        self.assertLessEqual(p95, rospy.get_param('~max_localization_error_p95_m'))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'nav_follow_localizer', FollowWithLocalizer)
