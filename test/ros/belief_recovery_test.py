#!/usr/bin/python3
"""rostest: recovery with the belief strategy on the simulator (issue 12, item 5).

Judged by the one judge (evaluation/judge.py) from the simulator's truth topics, as the
other follow_* tests: no collision, at least one loss, every loss recovered onto the true
target, the destination reached. And the belief shows itself: /trajectory_predictor/particles
(PoseArray, not empty) and /trajectory_predictor/viewpoint (PoseStamped in map) published
while the target was lost, and the controller's reasons name the viewpoints it drove to.

Parameters: ~scenario (str, a scenario file or a name under scenarios/). The episode's
metrics, report and trajectory plot are written to results/tests/follow_belief_door/ (what
a failure in CI is diagnosed from).
"""
import json
import math
import os
import unittest

import rospkg
import rospy
import rostest
from geometry_msgs.msg import PoseArray, PoseStamped
from nav_msgs.msg import Odometry, Path
from std_msgs.msg import UInt32

from follower_nav.map_io import load_map
from person_follower.evaluation.judge import judge_episode, success_time
from person_follower.evaluation.report import write_episode_report
from person_follower.evaluation.topic_recorder import TopicRecorder
from person_follower.msg import FollowerState, PersonArray, TruthBoxArray, TruthPeople
from person_follower.simulation.scenario import load_scenario, resolve_scenario_path


class BeliefRecoveryTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node('belief_recovery_test')
        package = rospkg.RosPack().get_path('person_follower')
        self.scenario = load_scenario(resolve_scenario_path(rospy.get_param('~scenario'),
                                                            [os.path.join(package, 'scenarios')]))
        self.recorder = rec = TopicRecorder(self.scenario)
        rospy.Subscriber('/sim/ground_truth/robot', Odometry, rec.robot, queue_size=50)
        rospy.Subscriber('/sim/ground_truth/people', TruthPeople, rec.people, queue_size=50)
        rospy.Subscriber('/sim/ground_truth/labelled_boxes', TruthBoxArray, rec.labelled_boxes, queue_size=50)
        rospy.Subscriber('/sim/collisions', UInt32, rec.collisions, queue_size=5)
        rospy.Subscriber('/target_identifier/people', PersonArray, rec.choice, queue_size=50)
        rospy.Subscriber('/follower_controller/state', FollowerState, rec.state, queue_size=100)
        rospy.Subscriber('/trajectory_predictor/predicted_path', Path, rec.prediction, queue_size=10)
        self.out_dir = os.path.join(package, 'results', 'tests', 'follow_belief_door')
        self.particles = []       # (time, count, all finite)
        self.viewpoints = []      # (time, frame, x, y, yaw)
        rospy.Subscriber('/trajectory_predictor/particles', PoseArray, self.on_particles, queue_size=5)
        rospy.Subscriber('/trajectory_predictor/viewpoint', PoseStamped, self.on_viewpoint, queue_size=5)

    def on_particles(self, msg):
        finite = all(math.isfinite(p.position.x) and math.isfinite(p.position.y) for p in msg.poses)
        self.particles.append((rospy.get_time(), len(msg.poses), finite, msg.header.frame_id))

    def on_viewpoint(self, msg):
        q = msg.pose.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        self.viewpoints.append((rospy.get_time(), msg.header.frame_id, msg.pose.position.x, msg.pose.position.y,
                                yaw))

    def test_door_after_corner(self):
        # The recorder's callbacks run on rospy's threads: judge a snapshot (taken under its lock).
        while not rospy.is_shutdown() and rospy.get_time() < self.scenario.duration_s:
            if self.recorder.record.samples and success_time(self.recorder.snapshot()) is not None:
                break
            rospy.sleep(0.5)
        record = self.recorder.snapshot()
        metrics = judge_episode(record)
        write_episode_report(record, metrics, load_map(self.scenario.map_path), self.out_dir,
                             'follow_belief_door (ROS)')
        summary = '; '.join('%.1f %s->%s (%s)' % (c['time_s'], c['from'], c['to'], c['reason'])
                            for c in metrics['transitions'])
        losses = [{k: loss[k] for k in ('lost_at_s', 'recovered_at_s', 'states')} for loss in metrics['recoveries']]
        # How often the viewpoint was re-chosen (published) while lost: sim-time gaps under 2 s
        # (longer ones are the target in view between losses).
        gaps = sorted(b[0] - a[0] for a, b in zip(self.viewpoints, self.viewpoints[1:]) if b[0] - a[0] < 2.0)
        print('judge: ' + json.dumps(dict(success=metrics['success'], collisions=metrics['collisions'],
                                          losses=losses, particle_messages=len(self.particles),
                                          viewpoints=len(self.viewpoints),
                                          viewpoint_gap_s_median=gaps[len(gaps) // 2] if gaps else None,
                                          viewpoint_gap_s_max=gaps[-1] if gaps else None), default=str),
              flush=True)
        self.assertEqual(metrics['collisions'], 0, 'collisions: %d' % metrics['collisions'])
        self.assertGreaterEqual(len(metrics['recoveries']), 1, 'the target was never lost: ' + summary)
        self.assertTrue(all(loss['recovered'] for loss in metrics['recoveries']), summary)
        self.assertTrue(metrics['success'], 'the judge says no success: ' + summary)
        self.assertTrue(self.particles, 'no particles published on /trajectory_predictor/particles')
        self.assertTrue(all(count > 0 and finite and frame == 'map' for _, count, finite, frame in self.particles),
                        self.particles[:5])
        self.assertTrue(self.viewpoints, 'no viewpoint published on /trajectory_predictor/viewpoint')
        self.assertTrue(all(frame == 'map' and math.isfinite(x + y + yaw) for _, frame, x, y, yaw in self.viewpoints))
        self.assertTrue(any('viewpoint' in c['reason'] or 'LOP' in c['reason'] for c in metrics['transitions']
                            if c['from'] == 'TRACKING'), summary)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'belief_recovery', BeliefRecoveryTest)
