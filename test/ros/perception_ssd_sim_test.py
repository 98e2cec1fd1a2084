#!/usr/bin/python3
"""rostest: the SSD person detector on the simulator's rendered sprites, against the true boxes.

Every frame the detector processed (its ~detections carry the image stamp) is matched
to the simulator's labelled true boxes of that image: a true box of a person at
MIN_DISTANCE_M..MAX_DISTANCE_M with at least MIN_VISIBLE of their figure in view is
found when one detection overlaps it with IoU >= MATCH_IOU (each detection counts for
one person at most). Modes:
  recall  the recall over those boxes is at least ~min_recall (issue 10: 0.9);
  empty   no person in the scenario: ~frames processed frames, and not one box in them.
The robot is driven by ~cmd_v_mps / ~cmd_w_radps (0: it stands).
"""
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist

from perception_sim_test import corners, drive_for, record_by_stamp
from person_follower.geometry import match_detections
from person_follower.msg import PersonArray, TruthBoxArray

MATCH_IOU = 0.5
MIN_VISIBLE = 0.5
MIN_DISTANCE_M, MAX_DISTANCE_M = 1.0, 8.0


def match(detections, truth):
    """Found flags per true box and the number of detections matching nobody."""
    return match_detections([(d.confidence, corners(d)) for d in detections], [corners(b) for b in truth], MATCH_IOU)


class PerceptionSsdSimTest(unittest.TestCase):
    def test_ssd_on_the_simulator(self):
        rospy.init_node('perception_ssd_sim_test')
        mode = rospy.get_param('~mode', 'recall')
        duration_s = rospy.get_param('~duration_s', 40.0)
        wanted_frames = rospy.get_param('~frames', 300)
        min_recall = rospy.get_param('~min_recall', 0.9)
        cmd = Twist()
        cmd.linear.x = rospy.get_param('~cmd_v_mps', 0.0)
        cmd.angular.z = rospy.get_param('~cmd_w_radps', 0.0)
        truth = record_by_stamp('/sim/ground_truth/labelled_boxes', TruthBoxArray)
        detections = record_by_stamp('/person_detector/detections', PersonArray)
        detected = record_by_stamp('/person_detector/detected', PersonArray)   # on their own frames (with flow)
        # 'empty' ends once wanted_frames processed frames have their truth: the frames counted below (a detection
        # whose truth never arrived, e.g. one before the truth subscription connected, is not one of them).
        drive = drive_for(duration_s, 10, cmd,
                          done=lambda: mode == 'empty' and len(detections.keys() & truth.keys()) >= wanted_frames)
        drive.publish(Twist())

        frames = seen = found = unmatched = boxes = 0
        misses = []
        # Frames published with no box while someone countable was in view: the SSD missing everyone, or the
        # flow publishing a frame with nothing to carry (before the first detection, or a detection older than
        # flow/max_carry_s); their longest run in sim time, and the recall over the other frames.
        empty_with_people = 0
        longest_empty_s = 0.0
        empty_seen = 0
        run_start = None
        for stamp, msg in sorted(detections.items()):
            gt = truth.get(stamp)
            if gt is None:
                continue
            frames += 1
            boxes += len(msg.people)
            countable = sum(box.visible_fraction >= MIN_VISIBLE and MIN_DISTANCE_M <= box.distance_m <= MAX_DISTANCE_M
                            for box in gt.boxes)
            if countable and not msg.people:
                empty_with_people += 1
                empty_seen += countable
                run_start = stamp.to_sec() if run_start is None else run_start
                longest_empty_s = max(longest_empty_s, stamp.to_sec() - run_start)
            elif countable:
                run_start = None
            flags, extra = match(msg.people, gt.boxes)
            unmatched += extra
            for box, hit in zip(gt.boxes, flags):
                if box.visible_fraction >= MIN_VISIBLE and MIN_DISTANCE_M <= box.distance_m <= MAX_DISTANCE_M:
                    seen += 1
                    found += hit
                    if not hit:
                        misses.append('%s@%.1fm/%.2f' % (box.person_id, box.distance_m, box.visible_fraction))
        recall = found / seen if seen else float('nan')
        # The SSD's own recall, on the frames it detected (before the flow carries their boxes to newer frames):
        # what the published recall would be with a flow that loses nothing, weighted by detected frames.
        own_seen = own_found = 0
        for stamp, msg in sorted(detected.items()):
            gt = truth.get(stamp)
            if gt is None:
                continue
            flags, _ = match(msg.people, gt.boxes)
            for box, hit in zip(gt.boxes, flags):
                if box.visible_fraction >= MIN_VISIBLE and MIN_DISTANCE_M <= box.distance_m <= MAX_DISTANCE_M:
                    own_seen += 1
                    own_found += hit
        own = own_found / own_seen if own_seen else float('nan')
        rest = found / (seen - empty_seen) if seen > empty_seen else float('nan')
        summary = ('%d processed frames with truth, %d true boxes (visible >= %.1f, %g-%g m), %d found: recall '
                   '%.3f; %d detections, %d matching nobody; %d frames with no box while %d such people were in '
                   'view (longest run %.1f s), recall over the other frames %.3f; the SSD on the %d frames it detected '
                   '(before the flow): %d of %d, recall %.3f; misses (person@distance/visible) %s'
                   % (frames, seen, MIN_VISIBLE, MIN_DISTANCE_M, MAX_DISTANCE_M, found, recall, boxes, unmatched,
                      empty_with_people, empty_seen, longest_empty_s, rest, len(detected), own_found, own_seen, own,
                      ' '.join(misses[:30])))
        rospy.loginfo('perception_ssd_sim_test: %s', summary)
        print('perception_ssd_sim_test: ' + summary, flush=True)
        if mode == 'empty':
            self.assertGreaterEqual(frames, wanted_frames, 'too few processed frames: ' + summary)
            self.assertEqual(boxes, 0, 'boxes in the empty corridor: ' + summary)
        else:
            self.assertGreaterEqual(seen, 200, 'too few true boxes to judge: ' + summary)
            self.assertGreaterEqual(recall, min_recall, summary)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'perception_ssd_sim_test', PerceptionSsdSimTest)
