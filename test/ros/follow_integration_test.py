#!/usr/bin/python3
"""rostest: the whole follower on the simulator, judged against ground truth.

Parameters (~name, all optional):
  scenario (str)                the scenario being run (success region, duration)
  expect_success (bool)         the robot follows the target into the destination region
  min_recoveries (int)          at least this many losses, each recovered
  expect_secondary_goal (bool)  an LPP outside the known map was replaced by the secondary goal
  expect_direct_search (bool)   a loss within 1 m goes from LOP to SEARCHING at once
  forbid_wrong_target (bool)    no non-target is ever flagged as the target: the flagged box is matched
                                to the simulator's true boxes of the same frame (best IoU)
  max_wrong_target_run (int)    with forbid_wrong_target: the longest run of consecutive frames in
                                which a non-target may be flagged (0, the default: never)
  camera_cut_after_s (float)    > 0: switch the camera off this long after the first TRACKING;
                                /cmd_vel must be zero within 0.5 s, and the robot standing still
                                once it has braked from its speed at the base's deceleration limit
"""
import math
import os
import unittest

import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, UInt32

from person_follower.evaluation.metrics import EpisodeRecord, Frame, compute_metrics, success_time
from person_follower.msg import FollowerState, GroundTruthBoxArray, PersonArray
from person_follower.simulation.scenario import load_scenario, resolve_scenario_path

MIN_MATCH_IOU = 0.3               # a flagged box overlapping a true box this much shows that person


def iou(a, b):
    """Intersection over union of two inclusive pixel boxes (u_min, v_min, u_max, v_max)."""
    w = min(a[2], b[2]) - max(a[0], b[0]) + 1
    h = min(a[3], b[3]) - max(a[1], b[1]) + 1
    if w <= 0 or h <= 0:
        return 0.0
    area = (a[2] - a[0] + 1) * (a[3] - a[1] + 1) + (b[2] - b[0] + 1) * (b[3] - b[1] + 1)
    return w * h / float(area - w * h)


class FollowIntegrationTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node('follow_integration_test')
        package = rospkg.RosPack().get_path('person_follower')
        name = rospy.get_param('~scenario')
        self.scenario = load_scenario(resolve_scenario_path(name, [os.path.join(package, 'scenarios')]))
        self.record = EpisodeRecord(self.scenario.name)
        if self.scenario.success is not None:
            self.record.success_center = self.scenario.success.center
            self.record.success_radius_m = self.scenario.success.radius_m
        self.robot_xy = self.target_xy = None
        self.robot_speed = (0.0, 0.0)
        self.state = None
        self.reasons = []
        self.wrong_targets = []
        self.first_tracking_s = None
        rospy.Subscriber('/sim/ground_truth/robot', Odometry, self.on_robot, queue_size=20)
        rospy.Subscriber('/sim/ground_truth/people', PersonArray, self.on_truth, queue_size=20)
        rospy.Subscriber('/sim/collisions', UInt32, self.on_collisions, queue_size=5)
        self.truth_boxes = {}
        self.position_outliers = []
        self.wrong_run = self.longest_wrong_run = 0
        rospy.Subscriber('/sim/ground_truth/boxes', GroundTruthBoxArray, self.on_boxes, queue_size=50)
        rospy.Subscriber('/target_identifier/people', PersonArray, self.on_people, queue_size=50)
        rospy.Subscriber('/follower_controller/state', FollowerState, self.on_state, queue_size=100)
        self.camera_pub = rospy.Publisher('/sim/camera_enabled', Bool, queue_size=1, latch=True)
        self.last_moving_cmd_s = None
        rospy.Subscriber('/cmd_vel', Twist, self.on_cmd_vel, queue_size=50)

    def on_cmd_vel(self, msg):
        if msg.linear.x != 0.0 or msg.angular.z != 0.0:
            self.last_moving_cmd_s = rospy.get_time()

    def on_robot(self, msg):
        self.robot_xy = (msg.pose.pose.position.x, msg.pose.pose.position.y)
        self.robot_speed = (msg.twist.twist.linear.x, msg.twist.twist.angular.z)
        if self.target_xy is not None:
            self.record.add_sample(msg.header.stamp.to_sec(), self.robot_xy, self.target_xy)

    def on_truth(self, msg):
        if 0 <= msg.target_index < len(msg.people):
            p = msg.people[msg.target_index].position
            self.target_xy = (p.x, p.y)

    def on_collisions(self, msg):
        self.record.collisions = msg.data

    def on_boxes(self, msg):
        stamp = msg.header.stamp.to_sec()
        self.truth_boxes[stamp] = msg.boxes
        for old in [s for s in self.truth_boxes if s < stamp - 3.0]:
            del self.truth_boxes[old]

    def on_people(self, msg):
        stamp = msg.header.stamp.to_sec()
        seen = 0 <= msg.target_index < len(msg.people)
        if seen and stamp in self.truth_boxes:
            flagged = msg.people[msg.target_index]
            box = (flagged.u_min, flagged.v_min, flagged.u_max, flagged.v_max)
            overlaps = [(iou(box, (b.u_min, b.v_min, b.u_max, b.v_max)), b) for b in self.truth_boxes[stamp]]
            best_iou, best = max(overlaps, key=lambda o: o[0], default=(0.0, None))
            wrong = best is not None and best_iou >= MIN_MATCH_IOU and not best.is_target
            if wrong:
                self.wrong_targets.append((stamp, best.person_id, round(best_iou, 2)))
            self.wrong_run = self.wrong_run + 1 if wrong else 0
            self.longest_wrong_run = max(self.longest_wrong_run, self.wrong_run)
            if flagged.has_position and self.target_xy is not None:
                off = math.dist((flagged.position.x, flagged.position.y), self.target_xy)
                if off > 0.8:     # reported, not asserted: a depth glitch, not a wrong person
                    self.position_outliers.append((round(stamp, 2), round(off, 2)))
        self.record.frames.append(Frame(stamp, seen))

    def on_state(self, msg):
        if msg.state_name != self.state:
            t = msg.header.stamp.to_sec()
            self.record.add_transition(t, self.state or 'INIT', msg.state_name, msg.reason)
            self.reasons.append(msg.reason)
            if msg.state_name == 'TRACKING' and self.first_tracking_s is None:
                self.first_tracking_s = t
            self.state = msg.state_name

    def wait_for_end(self, expect_success):
        deadline = self.scenario.duration_s
        while not rospy.is_shutdown() and rospy.get_time() < deadline:
            if expect_success and self.record.samples and success_time(self.record) is not None:
                return
            rospy.sleep(0.25)

    def test_follow(self):
        expect_success = rospy.get_param('~expect_success', False)
        cut_after = rospy.get_param('~camera_cut_after_s', 0.0)
        if cut_after > 0:
            self.check_camera_cut(cut_after)
            return
        self.wait_for_end(expect_success)
        metrics = compute_metrics(self.record)
        summary = '; '.join('%.1f %s->%s (%s)' % (c['time_s'], c['from'], c['to'], c['reason'])
                            for c in metrics['transitions'])
        self.assertEqual(metrics['collisions'], 0, 'collisions: %d' % metrics['collisions'])
        if expect_success:
            self.assertTrue(metrics['success'], 'did not reach the destination following the target: ' + summary)
        losses = metrics['recoveries']
        min_recoveries = rospy.get_param('~min_recoveries', 0)
        recovered = [loss for loss in losses if loss['recovered']]
        self.assertGreaterEqual(len(recovered), min_recoveries, summary)
        if rospy.get_param('~expect_secondary_goal', False):
            self.assertTrue(any('secondary goal' in r for r in self.reasons), summary)
        if rospy.get_param('~expect_direct_search', False):
            direct = [c for c in self.record.transitions if c.current == 'SEARCHING' and c.previous == 'LOP'
                      and any(p.current == 'LOP' and abs(p.time_s - c.time_s) < 0.2 for p in self.record.transitions)]
            self.assertTrue(direct, 'no LOP -> SEARCHING at once: ' + summary)
            self.assertFalse(any(c.current == 'LPP' for c in self.record.transitions), summary)
        if self.position_outliers:
            rospy.logwarn('target positions more than 0.8 m off the truth in %d frames: %s',
                          len(self.position_outliers), self.position_outliers[:10])
        if rospy.get_param('~forbid_wrong_target', False):
            if self.wrong_targets:
                rospy.logwarn('non-target flagged in %d frames: %s', len(self.wrong_targets), self.wrong_targets[:10])
            allowed = rospy.get_param('~max_wrong_target_run', 0)
            self.assertLessEqual(self.longest_wrong_run, allowed,
                                 'a non-target was taken for the target: %s' % self.wrong_targets[:10])

    def check_camera_cut(self, after_s):
        while not rospy.is_shutdown() and (self.first_tracking_s is None
                                           or rospy.get_time() < self.first_tracking_s + after_s):
            rospy.sleep(0.05)
        self.assertEqual(self.state, 'TRACKING')
        self.assertGreater(abs(self.robot_speed[0]) + abs(self.robot_speed[1]), 0.01, 'robot should be moving')
        cut = rospy.get_time()
        speed = abs(self.robot_speed[0])
        self.camera_pub.publish(Bool(False))
        while not rospy.is_shutdown() and rospy.get_time() < cut + 3.0:
            if self.robot_speed == (0.0, 0.0):
                break
            rospy.sleep(0.01)
        stopped_after = rospy.get_time() - cut
        self.assertEqual(self.robot_speed, (0.0, 0.0))
        self.assertEqual(self.state, 'STOPPED')
        last_cmd_after = self.last_moving_cmd_s - cut
        self.assertLess(last_cmd_after, 0.5, 'a moving /cmd_vel %.2f s after the camera stopped' % last_cmd_after)
        braking_s = speed / self.scenario.robot.max_linear_accel_mps2
        self.assertLess(stopped_after, 0.5 + braking_s + 0.05,
                        'standing still %.2f s after the camera stopped (braking from %.2f m/s takes %.2f s)'
                        % (stopped_after, speed, braking_s))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'follow_integration', FollowIntegrationTest)
