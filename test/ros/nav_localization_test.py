#!/usr/bin/python3
"""rostest: the localizer's map -> base_link against the simulator's ground truth."""
import math
import os
import sys
import unittest

import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from follower_nav.ros_msgs import quaternion_to_yaw  # noqa: E402
from nav_common import SimWatcher, goal_msg  # noqa: E402

CONVERGENCE_M = 2.0          # errors count once the robot has driven this far (10 filter updates)


class NavLocalization(unittest.TestCase):
    def test_localization_error_through_a_run_with_odometry_noise(self):
        rospy.init_node('nav_localization_test')
        sim = SimWatcher()
        buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        tf2_ros.TransformListener(buffer)
        self.assertTrue(sim.wait_ready(), 'simulator or move_base did not come up')
        amcl_pose = rospy.wait_for_message('/amcl_pose', PoseWithCovarianceStamped, timeout=20.0)
        self.assertEqual(amcl_pose.header.frame_id, 'map')
        clouds = []
        rospy.Subscriber('/localizer/particles', PoseArray, clouds.append, queue_size=5)

        errors = []
        driven_m, last_xy = 0.0, sim.truth[:2]
        for x, y, yaw in ((5.7, 0.0, math.pi / 2), (5.7, 7.0, math.pi / 2)):
            sim.client.send_goal(goal_msg(x, y, yaw))
            while not rospy.is_shutdown() and not sim.client.wait_for_result(rospy.Duration(0.2)):
                tx, ty, tyaw, stamp = sim.truth
                driven_m += math.hypot(tx - last_xy[0], ty - last_xy[1])
                last_xy = (tx, ty)
                if driven_m < CONVERGENCE_M:
                    continue
                try:
                    t = buffer.lookup_transform('map', 'base_link', rospy.Time.from_sec(stamp),
                                                rospy.Duration(0.2))
                except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                        tf2_ros.ExtrapolationException):
                    continue
                ex = t.transform.translation.x - tx
                ey = t.transform.translation.y - ty
                eyaw = math.remainder(quaternion_to_yaw(t.transform.rotation) - tyaw, 2 * math.pi)
                errors.append((math.hypot(ex, ey), abs(eyaw)))
            self.assertEqual(sim.client.get_state(), GoalStatus.SUCCEEDED, sim.client.get_goal_status_text())
        self.assertGreater(len(errors), 50)
        self.assertTrue(clouds, 'no ~particles while driving')
        self.assertTrue(500 <= len(clouds[-1].poses) <= 2000)      # KLD within [min, max]
        self.assertEqual(clouds[-1].header.frame_id, 'map')
        worst_m = max(e[0] for e in errors)
        worst_deg = math.degrees(max(e[1] for e in errors))
        rospy.loginfo('localization error over %d samples: max %.3f m, %.2f deg; mean %.3f m',
                      len(errors), worst_m, worst_deg, sum(e[0] for e in errors) / len(errors))
        self.assertLess(worst_m, 0.10)
        self.assertLess(worst_deg, 5.0)
        self.assertEqual(sim.collisions, 0)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'nav_localization', NavLocalization)
