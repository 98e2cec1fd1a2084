#!/usr/bin/python3
"""rostest: people step into the following robot's path (test/ros/scenarios/step_in_hall.yaml).

Judged from the simulator's truth: while the robot moves (|v| > 0.01 m/s) no person comes closer
than 0.2 m to it (centre distance minus both radii), and the robot never touches anyone while it
moves; the follower still reaches the destination with the target. The closest approach, the
time the robot stood for the crossers and the collisions are printed (FOLLOW_STEP_IN {...}).
"""
import json
import math
import os
import time
import unittest

import rospkg
import rospy
import rostest
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt32

from person_follower.msg import TruthPeople
from person_follower.simulation.scenario import load_scenario

MIN_CLEARANCE_M = 0.2
MOVING_MPS = 0.01


class FollowStepInTest(unittest.TestCase):
    def test_yield_to_people_stepping_in(self):
        rospy.init_node('follow_step_in_test')
        package = rospkg.RosPack().get_path('person_follower')
        scenario = load_scenario(os.path.join(package, 'test', 'ros', 'scenarios', 'step_in_hall.yaml'))
        radius = {p.person_id: p.radius_m for p in scenario.people}
        robot_radius = scenario.robot.radius_m
        state = {'robot': None, 'v': 0.0, 'closest': math.inf, 'closest_who': '', 'stood_s': 0.0,
                 'collisions_moving': 0, 'collisions': 0, 'target_xy': None, 'last_t': None}

        def on_robot(msg):
            p = msg.pose.pose.position
            state['robot'], state['v'] = (p.x, p.y), msg.twist.twist.linear.x

        def on_people(msg):
            if state['robot'] is None:
                return
            t = msg.header.stamp.to_sec()
            moving = abs(state['v']) > MOVING_MPS
            for person in msg.people:
                xy = (person.position.x, person.position.y)
                if person.is_target:
                    state['target_xy'] = xy
                gap = math.dist(xy, state['robot']) - robot_radius - radius.get(person.person_id, 0.22)
                if moving and gap < state['closest']:
                    state['closest'], state['closest_who'] = gap, person.person_id
            if state['last_t'] is not None and not moving:
                state['stood_s'] += t - state['last_t']
            state['last_t'] = t

        def on_collisions(msg):
            if int(msg.data) > state['collisions']:
                if abs(state['v']) > MOVING_MPS:
                    state['collisions_moving'] += int(msg.data) - state['collisions']
                state['collisions'] = int(msg.data)

        rospy.Subscriber('/sim/ground_truth/robot', Odometry, on_robot, queue_size=50)
        rospy.Subscriber('/sim/ground_truth/people', TruthPeople, on_people, queue_size=50)
        rospy.Subscriber('/sim/collisions', UInt32, on_collisions, queue_size=10)
        goal, goal_r = scenario.success.center, scenario.success.radius_m
        deadline = time.monotonic() + 600.0
        reached = False
        while not rospy.is_shutdown() and time.monotonic() < deadline:
            robot, target = state['robot'], state['target_xy']
            if robot and target and math.dist(robot, goal) < goal_r and math.dist(target, goal) < goal_r:
                reached = True
                break
            if rospy.get_time() > scenario.duration_s:
                break
            time.sleep(0.2)
        result = {'reached': reached, 'closest_while_moving_m': round(state['closest'], 3),
                  'closest_who': state['closest_who'], 'stood_s': round(state['stood_s'], 1),
                  'collisions': state['collisions'], 'collisions_while_moving': state['collisions_moving']}
        print('FOLLOW_STEP_IN %s' % json.dumps(result), flush=True)
        self.assertGreaterEqual(state['closest'], MIN_CLEARANCE_M, result)
        self.assertEqual(state['collisions_moving'], 0, result)
        self.assertTrue(reached, result)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'follow_step_in', FollowStepInTest)
