#!/usr/bin/python3
"""rostest: trajectory_predictor (lr) and a second instance with map_aware.

The test node plays the identifier and the map server. In order (one node each, so the tests
run in order): without a map the service says so; with the map but no target it says there are
too few points; then the target walks the paper's corner 2 (+y along the corridor at x = 5.7,
turning +x at y = 14.2) at 0.5 m/s, one frame every 0.1 s, with a NaN frame that must be
skipped, and is lost (target_index -1): both predictors publish a 100-point path and a goal in
corridor 2 on their own; the ~predict service gives the same goal; then the frames stop
altogether after a re-acquisition, and the timeout triggers a new prediction.
"""
import math
import os
import threading
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PoseArray, PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
from visualization_msgs.msg import MarkerArray

from follower_nav.map_io import load_map
from follower_nav.ros_msgs import occupancy_grid
from person_follower.msg import Person, PersonArray
from person_follower.srv import PredictTrajectory

MAP_YAML = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                        'maps', 'lab_corridor.yaml')
CORRIDOR_2 = (6.7, 13.2, 13.5, 15.2)      # x_min, y_min, x_max, y_max: past corner 2
NODES = ('/trajectory_predictor', '/map_aware_predictor')


def corner_2_walk(samples=60, speed_mps=0.5, dt_s=0.1):
    """The last `samples` positions of (5.7, 9) -> (5.7, 14.2) -> (6.6, 14.2), every dt_s."""
    points = np.array([(5.7, 9.0), (5.7, 14.2), (6.6, 14.2)])
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    walked = arc[-1] - speed_mps * dt_s * np.arange(samples)[::-1]
    return np.column_stack([np.interp(walked, arc, points[:, 0]), np.interp(walked, arc, points[:, 1])])


def in_box(x, y, box):
    return box[0] <= x <= box[2] and box[1] <= y <= box[3]


class Received:
    """Latest message and count of each output topic of one predictor node."""

    def __init__(self, node):
        self.lock = threading.Lock()
        self.latest, self.count = {}, {}
        for topic, kind in (('predicted_path', Path), ('goal', PoseStamped),
                            ('last_predicted_position', PoseStamped), ('markers', MarkerArray),
                            ('goal_hypotheses', PoseArray)):
            rospy.Subscriber(node + '/' + topic, kind, self.store, callback_args=topic)

    def store(self, msg, topic):
        with self.lock:
            self.latest[topic] = msg
            self.count[topic] = self.count.get(topic, 0) + 1

    def wait_count(self, topic, at_least, timeout_s=5.0):
        deadline = rospy.get_time() + timeout_s
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if self.count.get(topic, 0) >= at_least:
                    return self.latest[topic]
            rospy.sleep(0.05)
        return None


class TrajectoryPredictorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('trajectory_predictor_test')
        cls.people_pub = rospy.Publisher('/test/people', PersonArray, queue_size=100)
        cls.map_pub = rospy.Publisher('/map', OccupancyGrid, queue_size=1, latch=True)
        cls.received = {node: Received(node) for node in NODES}
        cls.predict = {}
        for node in NODES:
            rospy.wait_for_service(node + '/predict', timeout=20.0)
            cls.predict[node] = rospy.ServiceProxy(node + '/predict', PredictTrajectory)
        deadline = rospy.get_time() + 10.0
        while cls.people_pub.get_num_connections() < len(NODES) and rospy.get_time() < deadline:
            rospy.sleep(0.05)
        cls.stamp = rospy.Time.now()

    def frame(self, xy=None, seen=True):
        msg = PersonArray()
        msg.header.frame_id = 'map'
        msg.header.stamp = self.stamp
        msg.image_width, msg.image_height = 640, 480
        if xy is not None:
            person = Person(track_id=1, confidence=0.9, is_target=seen, has_position=True)
            person.position.x, person.position.y = xy
            msg.people = [person]
        msg.target_index = 0 if (xy is not None and seen) else -1
        self.people_pub.publish(msg)
        type(self).stamp = self.stamp + rospy.Duration(0.1)

    def test_1_no_map_then_too_few_points(self):
        for node in NODES:
            response = self.predict[node]()
            self.assertFalse(response.success)
            self.assertIn('no map', response.reason)
        occupancy_map = load_map(MAP_YAML)
        self.map_pub.publish(occupancy_grid(occupancy_map.data, occupancy_map, 'map', rospy.Time.now()))
        rospy.sleep(1.0)
        for node in NODES:
            response = self.predict[node]()
            self.assertFalse(response.success)
            self.assertIn('too few', response.reason)

    def test_2_loss_at_corner_2_predicts_into_corridor_2(self):
        walk = corner_2_walk()
        for i, xy in enumerate(walk):
            self.frame(tuple(xy))
            if i == 30:
                self.frame((math.nan, 14.0))          # a bad depth: skipped, no crash
            rospy.sleep(0.02)
        self.frame((6.6, 14.2), seen=False)          # in the array but not the target any more: lost
        for node in NODES:
            path = self.received[node].wait_count('predicted_path', 1)
            self.assertIsNotNone(path, node + ' published no path on loss')
            self.assertEqual(path.header.frame_id, 'map')
            self.assertEqual(len(path.poses), 100)
            # Poses are stamped 0.1 s apart (the history's interval), after the last frame.
            steps = np.diff([p.header.stamp.to_sec() for p in path.poses])
            self.assertTrue(np.allclose(steps, 0.1, atol=1e-3), steps[:5])
            goal = self.received[node].wait_count('goal', 1)
            self.assertTrue(in_box(goal.pose.position.x, goal.pose.position.y, CORRIDOR_2),
                            '%s goal (%.2f, %.2f) not in corridor 2'
                            % (node, goal.pose.position.x, goal.pose.position.y))
            self.assertIsNotNone(self.received[node].wait_count('markers', 1))
            self.assertIsNotNone(self.received[node].wait_count('last_predicted_position', 1))

            response = self.predict[node]()
            self.assertTrue(response.success, response.reason)
            self.assertEqual(len(response.path.poses), 100)
            self.assertAlmostEqual(response.goal.pose.position.x, goal.pose.position.x, places=6)
            self.assertAlmostEqual(response.goal.pose.position.y, goal.pose.position.y, places=6)
            self.assertTrue(0.0 <= response.confidence <= 1.0)
        # The paper's predictor: |dy| = 3.2 m > |dx| = 0.9 m over the history, so y is held at y_5
        # (14.2) while x follows its parabola (still, then walking) ~20 m: past corridor 2's end
        # wall (x = 13.5). The goal becomes the secondary goal, the last predicted point inside.
        lr = self.predict['/trajectory_predictor']()
        self.assertAlmostEqual(lr.last_predicted_position.pose.position.y, 14.2, delta=0.1)
        self.assertGreater(lr.last_predicted_position.pose.position.x, 13.5)
        self.assertTrue(lr.goal_is_secondary)
        self.assertTrue(12.5 < lr.goal.pose.position.x < 13.5, lr.goal.pose.position.x)
        # map_aware walks on 5 m (10 s at 0.5 m/s) along corridor 2: x ~ 6.6 + 5 = 11.6.
        aware = self.predict['/map_aware_predictor']()
        self.assertFalse(aware.goal_is_secondary)
        self.assertAlmostEqual(aware.goal.pose.position.x, 11.6, delta=0.5)
        hypotheses = self.received['/map_aware_predictor'].wait_count('goal_hypotheses', 1)
        self.assertGreaterEqual(len(hypotheses.poses), 1)
        # The service carries the same ranked hypotheses, the goal first (the controller's LPP
        # tries them in turn, as in the lockstep runner); the paper's LR has none.
        self.assertEqual([(p.position.x, p.position.y) for p in aware.hypotheses.poses],
                         [(p.position.x, p.position.y) for p in hypotheses.poses])
        self.assertAlmostEqual(aware.hypotheses.poses[0].position.x, aware.goal.pose.position.x, places=6)
        self.assertAlmostEqual(aware.hypotheses.poses[0].position.y, aware.goal.pose.position.y, places=6)
        self.assertEqual(len(lr.hypotheses.poses), 0)

    def test_3_timeout_without_frames_predicts_again(self):
        before = {node: self.received[node].count.get('predicted_path', 0) for node in NODES}
        for xy in corner_2_walk(samples=5, speed_mps=0.5)[:5] + [0.5, 0.0]:   # re-acquired further on
            self.frame(tuple(xy))
            rospy.sleep(0.02)
        # No frame at all now: after lost_timeout_s (1 s) each node predicts on its own.
        for node in NODES:
            path = self.received[node].wait_count('predicted_path', before[node] + 1, timeout_s=4.0)
            self.assertIsNotNone(path, node + ' did not predict after the people timeout')


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'trajectory_predictor_test', TrajectoryPredictorTest)
