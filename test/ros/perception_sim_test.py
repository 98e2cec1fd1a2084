#!/usr/bin/python3
"""rostest: target identified and located on the simulator; standing bystanders never flagged.

Frames count as "visible and unoccluded" when the target's ground-truth box shows at
least MIN_VISIBLE of its figure (cropping by the image bottom at close range is allowed)
and no other person's box overlaps it. The robot stays put (zero /cmd_vel); the
target walks away from it and waits, as the scenario makes it. The frames of INIT (the
appearance model learned from the first init_frames frames) are not counted; INIT must end
within INIT_SLACK_FRAMES of them.
"""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist

from person_follower.geometry import iou
from person_follower.msg import PersonArray, TruthBoxArray

MIN_VISIBLE = 0.6
MAX_ERROR_M = 0.15
MIN_GOOD_FRACTION = 0.95
MIN_FRAMES = 100
INIT_SLACK_FRAMES = 5    # INIT may take this many frames beyond init_frames (a missed detection)


def corners(box):
    return (box.u_min, box.v_min, box.u_max, box.v_max)


def record_by_stamp(topic, kind):
    """A dict, header stamp -> message, of every message on topic (an image's detections, people and
    true boxes carry that image's stamp)."""
    messages = {}
    rospy.Subscriber(topic, kind, lambda m: messages.__setitem__(m.header.stamp, m), queue_size=100)
    return messages


def drive_for(duration_s, rate_hz, command=None, done=None):
    """Once the simulated clock runs, publish command (a Twist; None: nothing) on /cmd_vel at rate_hz for
    duration_s of simulated time or until done() holds. Returns the /cmd_vel publisher."""
    publisher = rospy.Publisher('/cmd_vel', Twist, queue_size=1)
    while not rospy.is_shutdown() and rospy.Time.now().to_sec() < 0.1:
        rospy.sleep(0.05)
    start = rospy.Time.now()
    rate = rospy.Rate(rate_hz)
    while not rospy.is_shutdown() and (rospy.Time.now() - start).to_sec() < duration_s:
        if done is not None and done():
            break
        if command is not None:
            publisher.publish(command)
        rate.sleep()
    return publisher


class PerceptionSimTest(unittest.TestCase):
    def test_target_position_and_no_distractor(self):
        rospy.init_node('perception_sim_test')
        duration_s = rospy.get_param('~duration_s', 30.0)
        static_robot = rospy.get_param('~static_robot', True)   # false: the controller drives
        truth = record_by_stamp('/sim/ground_truth/labelled_boxes', TruthBoxArray)
        people = record_by_stamp('/target_identifier/people', PersonArray)
        drive_for(duration_s, 5, Twist() if static_robot else None)

        counted = good = no_target = 0
        errors = []
        bystander_flags = []
        missed = []
        # INIT: the appearance model is learned from the first init_frames frames (nobody is the
        # target meanwhile); they are not counted, and INIT must not take much longer than that.
        init_frames = rospy.get_param('/target_identifier/init_frames')
        first_choice = min((s for s, m in people.items() if any(p.is_target for p in m.people)), default=None)
        self.assertIsNotNone(first_choice, 'the target was never identified')
        in_init = sum(1 for s in people if s < first_choice and s in truth)
        self.assertLessEqual(in_init, init_frames + INIT_SLACK_FRAMES, 'INIT took %d frames' % in_init)
        for stamp, msg in sorted(people.items()):
            gt = truth.get(stamp)
            if gt is None or stamp < first_choice:
                continue
            flagged = [p for p in msg.people if p.is_target]
            self.assertLessEqual(len(flagged), 1, 'more than one target at %.2f s' % stamp.to_sec())
            targets = [b for b in gt.boxes if b.is_target]
            others = [b for b in gt.boxes if not b.is_target]
            if flagged:
                # The flagged box is the one of the person it overlaps most.
                best = max(gt.boxes, key=lambda b: iou(corners(b), corners(flagged[0])), default=None)
                if best is not None and not best.is_target and iou(corners(best), corners(flagged[0])) > 0.3:
                    bystander_flags.append((stamp.to_sec(), best.person_id))
            if not targets:
                continue
            target = targets[0]
            occluded = any(iou(corners(target), corners(o)) > 0 for o in others)
            if target.visible_fraction < MIN_VISIBLE or occluded:
                continue
            counted += 1
            if not flagged or not flagged[0].has_position:
                no_target += 1
                missed.append('%.2f:%d' % (stamp.to_sec(), len(msg.people)))
                continue
            error = math.hypot(flagged[0].position.x - target.position.x,
                               flagged[0].position.y - target.position.y)
            errors.append(error)
            good += error <= MAX_ERROR_M
        errors.sort()
        summary = ('%d visible unoccluded frames, %d within %.2f m, %d without target; median error %.3f m, '
                   'max %.3f m' % (counted, good, MAX_ERROR_M, no_target,
                                   errors[len(errors) // 2] if errors else float('nan'),
                                   errors[-1] if errors else float('nan')))
        summary += '; frames without target (time:people) %s' % ' '.join(missed[:20])
        rospy.loginfo('perception_sim_test: %s', summary)
        print('perception_sim_test: ' + summary, flush=True)
        self.assertGreaterEqual(counted, MIN_FRAMES, 'too few frames to judge: ' + summary)
        self.assertGreaterEqual(good, MIN_GOOD_FRACTION * counted, summary)
        self.assertEqual(bystander_flags, [], 'bystander flagged as the target: %s' % bystander_flags[:5])


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'perception_sim_test', PerceptionSimTest)
