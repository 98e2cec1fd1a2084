#!/usr/bin/python3
"""rostest: the whole follower on the simulator, judged by the one judge (evaluation/judge.py).

The simulator's truth and the stack's outputs are recorded by evaluation.topic_recorder
and measured by judge_episode, exactly as a lockstep episode is.

Parameters (~name, all optional):
  scenario (str)                the scenario being run (success region, duration)
  expect_success (bool)         the judge's success: the robot follows the true target into the
                                destination region, without collision and without following a
                                wrong person for 0.5 s or more
  min_recoveries (int)          at least this many losses, each recovered onto the true target
  min_losses (int)              at least this many losses (recovered or not)
  expect_secondary_goal (bool)  an LPP outside the known map was replaced by the secondary goal
  expect_prediction_goal (bool) a recovery drove LOP -> LPP to a goal of the prediction (the LPP
                                or the secondary goal that replaced it)
  expect_direct_search (bool)   a loss within 1 m goes from LOP to SEARCHING at once
  forbid_wrong_target (bool)    strict: no frame in which the identifier's choice is not the true
                                target: neither another person (the true box it overlaps best)
                                nor a false detection (a box overlapping nobody); both are listed
  forbid_false_recovery (bool)  no re-entry into TRACKING onto someone else
  camera_cut_after_s (float)    > 0: switch the camera off this long after the first TRACKING;
                                /cmd_vel must be zero within 0.5 s, and the robot standing still
                                once it has braked from its speed at the base's deceleration limit
"""
import json
import os
import unittest

import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, UInt32

from follower_nav.map_io import load_map
from person_follower.evaluation.judge import NOBODY, judge_episode, success_time, verdicts
from person_follower.evaluation.report import write_episode_report
from person_follower.evaluation.topic_recorder import TopicRecorder
from person_follower.msg import FollowerState, PersonArray, TruthBoxArray, TruthPeople
from person_follower.simulation.scenario import load_scenario, resolve_scenario_path


class FollowIntegrationTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node('follow_integration_test')
        self.package = package = rospkg.RosPack().get_path('person_follower')
        name = rospy.get_param('~scenario')
        self.scenario = load_scenario(resolve_scenario_path(name, [os.path.join(package, 'scenarios')]))
        self.recorder = rec = TopicRecorder(self.scenario)
        rospy.Subscriber('/sim/ground_truth/robot', Odometry, rec.robot, queue_size=50)
        rospy.Subscriber('/sim/ground_truth/people', TruthPeople, rec.people, queue_size=50)
        rospy.Subscriber('/sim/ground_truth/labelled_boxes', TruthBoxArray, rec.labelled_boxes, queue_size=50)
        rospy.Subscriber('/sim/collisions', UInt32, rec.collisions, queue_size=5)
        rospy.Subscriber('/target_identifier/people', PersonArray, rec.choice, queue_size=50)
        rospy.Subscriber('/follower_controller/state', FollowerState, rec.state, queue_size=100)
        self.camera_pub = rospy.Publisher('/sim/camera_enabled', Bool, queue_size=1, latch=True)
        self.last_moving_cmd_s = None
        rospy.Subscriber('/cmd_vel', Twist, self.on_cmd_vel, queue_size=50)

    def on_cmd_vel(self, msg):
        if msg.linear.x != 0.0 or msg.angular.z != 0.0:
            self.last_moving_cmd_s = rospy.get_time()

    def wait_for_end(self, expect_success):
        deadline = self.scenario.duration_s
        while not rospy.is_shutdown() and rospy.get_time() < deadline:
            if expect_success and self.recorder.record.samples and success_time(self.recorder.snapshot()) is not None:
                return
            rospy.sleep(0.5)

    def test_follow(self):
        expect_success = rospy.get_param('~expect_success', False)
        cut_after = rospy.get_param('~camera_cut_after_s', 0.0)
        if cut_after > 0:
            self.check_camera_cut(cut_after)
            return
        self.wait_for_end(expect_success)
        record = self.recorder.snapshot()
        metrics = judge_episode(record)
        summary = '; '.join('%.1f %s->%s (%s)' % (c['time_s'], c['from'], c['to'], c['reason'])
                            for c in metrics['transitions'])
        judged = {k: metrics[k] for k in ('success', 'reached_destination', 'strict_success', 'collisions',
                                          'travel_time_s', 'tracking_rate', 'wrong_target_frames',
                                          'unmatched_choice_frames', 'unjudged_frames', 'identity_switches',
                                          'false_recoveries', 'longest_wrong_follow_s', 'goals', 'goal_hits_2m')}
        judged['losses'] = [{k: loss[k] for k in ('lost_at_s', 'recovered_at_s', 'censored_time_s', 'states')}
                            for loss in metrics['recoveries']]
        print('judge: ' + json.dumps(judged, default=str), flush=True)
        rospy.loginfo('judge: %s', judged)
        # Every run leaves its metrics, report and trajectory plot behind, so that a failure in
        # CI (one run on a machine we do not see) can be read afterwards, not only re-run.
        # rostest names the test node after its test-name (follow_two_corners_test): the folder is
        # the .test file's name, where make rostest-repeat looks for a failed run's report.
        test_name = rospy.get_name().lstrip('/')
        test_name = test_name[:-len('_test')] if test_name.endswith('_test') else test_name
        write_episode_report(record, metrics, load_map(self.scenario.map_path),
                             os.path.join(self.package, 'results', 'tests', test_name),
                             '%s: %s (ROS)' % (test_name, self.scenario.name))
        self.assertEqual(metrics['collisions'], 0, 'collisions: %d' % metrics['collisions'])
        not_target = [(round(v.time_s, 2), v.identity) for v in verdicts(record) if v.correct is False]
        if rospy.get_param('~forbid_wrong_target', False):
            others = [f for f in not_target if f[1] != NOBODY]
            self.assertEqual(not_target, [], 'the identifier chose someone else than the target in %d frames (%s) '
                             'and a box overlapping nobody in %d frames: %s'
                             % (len(others), others[:10], len(not_target) - len(others), not_target[:10]))
        if rospy.get_param('~forbid_false_recovery', False):
            self.assertEqual(metrics['false_recoveries'], 0, summary)
        if expect_success:
            self.assertTrue(metrics['success'], '%s: the judge says no success; transitions: %s; judge: %s'
                            % (self.scenario.name, summary, judged))
        losses = metrics['recoveries']
        self.assertGreaterEqual(len(losses), rospy.get_param('~min_losses', 0), summary)
        recovered = [loss for loss in losses if loss['recovered']]
        self.assertGreaterEqual(len(recovered), rospy.get_param('~min_recoveries', 0), summary)
        reasons = self.recorder.reasons
        if rospy.get_param('~expect_secondary_goal', False):
            self.assertTrue(any('secondary goal' in r for r in reasons), summary)
        if rospy.get_param('~expect_prediction_goal', False):
            changes = record.transitions
            self.assertTrue(any(c.previous == 'LOP' and c.current == 'LPP'
                                and ('LPP (' in c.reason or 'secondary goal (' in c.reason) for c in changes),
                            'no LOP -> LPP to a predicted goal: ' + summary)
        if rospy.get_param('~expect_direct_search', False):
            changes = record.transitions
            direct = [c for c in changes if c.current == 'SEARCHING' and c.previous == 'LOP'
                      and any(p.current == 'LOP' and abs(p.time_s - c.time_s) < 0.2 for p in changes)]
            self.assertTrue(direct, 'no LOP -> SEARCHING at once: ' + summary)
            self.assertFalse(any(c.current == 'LPP' for c in changes), summary)

    def check_camera_cut(self, after_s):
        rec = self.recorder
        while not rospy.is_shutdown() and (rec.first_tracking_s is None
                                           or rospy.get_time() < rec.first_tracking_s + after_s):
            rospy.sleep(0.05)
        # Cut while tracking on the move (a watchdog pause on a loaded machine resumes by itself).
        deadline = rospy.get_time() + 30.0
        while not rospy.is_shutdown() and rospy.get_time() < deadline and not (
                rec.state_name == 'TRACKING' and abs(rec.robot_velocity[0]) > 0.2):
            rospy.sleep(0.02)
        self.assertEqual(rec.state_name, 'TRACKING')
        self.assertGreater(abs(rec.robot_velocity[0]) + abs(rec.robot_velocity[1]), 0.01, 'robot should be moving')
        cut = rospy.get_time()
        speed = abs(rec.robot_velocity[0])
        self.camera_pub.publish(Bool(False))
        while not rospy.is_shutdown() and rospy.get_time() < cut + 3.0:
            if rec.robot_velocity == (0.0, 0.0):
                break
            rospy.sleep(0.01)
        stopped_after = rospy.get_time() - cut
        self.assertEqual(rec.robot_velocity, (0.0, 0.0))
        self.assertEqual(rec.state_name, 'STOPPED')
        last_cmd_after = self.last_moving_cmd_s - cut
        self.assertLess(last_cmd_after, 0.5, 'a moving /cmd_vel %.2f s after the camera stopped' % last_cmd_after)
        braking_s = speed / self.scenario.robot.max_linear_accel_mps2
        self.assertLess(stopped_after, 0.5 + braking_s + 0.05,
                        'standing still %.2f s after the camera stopped (braking from %.2f m/s takes %.2f s)'
                        % (stopped_after, speed, braking_s))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'follow_integration', FollowIntegrationTest)
