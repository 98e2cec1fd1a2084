#!/usr/bin/python3
"""rostest: a person stepping into the corridor is avoided without collision."""
import math
import os
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from person_follower.msg import TruthPeople

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nav_common import SimWatcher, goal_msg  # noqa: E402

ROBOT_RADIUS_M = 0.25


class NavAvoid(unittest.TestCase):
    def test_person_stepping_in_is_avoided(self):
        rospy.init_node('nav_avoid_test')
        sim = SimWatcher()
        people = {}
        gaps = []

        def on_people(msg):
            for person in msg.people:
                people[person.person_id] = (person.position.x, person.position.y)
            if sim.truth is not None and people:
                x, y = sim.truth[:2]
                gaps.append(min(math.hypot(px - x, py - y) for px, py in people.values()))
        rospy.Subscriber('/sim/ground_truth/people', TruthPeople, on_people, queue_size=10)
        self.assertTrue(sim.wait_ready(), 'simulator or move_base did not come up')
        sim.client.send_goal(goal_msg(5.7, 5.0, math.pi / 2))
        self.assertTrue(sim.client.wait_for_result(rospy.Duration(60.0)))
        self.assertEqual(sim.client.get_state(), GoalStatus.SUCCEEDED, sim.client.get_goal_status_text())
        rospy.sleep(0.5)
        tx, ty, _, _ = sim.truth
        self.assertLess(math.hypot(tx - 5.7, ty - 5.0), 0.25)
        self.assertEqual(sim.collisions, 0)
        # The person did step into the corridor (x > 4.7 m) and stood in the robot's lane.
        px, py = next(iter(people.values()))
        self.assertGreater(px, 5.2)
        self.assertLess(abs(py), 0.1)
        # Centre distances: never touching (0.25 m robot + 0.22 m person), with a margin.
        self.assertGreater(min(gaps), ROBOT_RADIUS_M + 0.22 + 0.05)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'nav_avoid', NavAvoid)
