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

from person_follower.msg import PersonArray, TruthBoxArray

MATCH_IOU = 0.5
MIN_VISIBLE = 0.5
MIN_DISTANCE_M, MAX_DISTANCE_M = 1.0, 8.0


def iou(a, b):
    iw = min(a[2], b[2]) - max(a[0], b[0]) + 1
    ih = min(a[3], b[3]) - max(a[1], b[1]) + 1
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    area = lambda r: (r[2] - r[0] + 1) * (r[3] - r[1] + 1)  # noqa: E731
    return inter / float(area(a) + area(b) - inter)


def corners(box):
    return (box.u_min, box.v_min, box.u_max, box.v_max)


def match(detections, truth):
    """Found flags per true box and the number of detections matching nobody."""
    found = [False] * len(truth)
    unmatched = 0
    for det in sorted(detections, key=lambda d: -d.confidence):
        best, best_iou = None, MATCH_IOU
        for k, box in enumerate(truth):
            overlap = iou(corners(det), corners(box))
            if not found[k] and overlap >= best_iou:
                best, best_iou = k, overlap
        if best is None:
            unmatched += 1
        else:
            found[best] = True
    return found, unmatched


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
        truth, detections = {}, {}
        rospy.Subscriber('/sim/ground_truth/labelled_boxes', TruthBoxArray,
                         lambda m: truth.__setitem__(m.header.stamp, m), queue_size=100)
        rospy.Subscriber('/person_detector/detections', PersonArray,
                         lambda m: detections.__setitem__(m.header.stamp, m), queue_size=100)
        drive = rospy.Publisher('/cmd_vel', Twist, queue_size=1)
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < 0.1:
            rospy.sleep(0.05)
        start = rospy.Time.now()
        rate = rospy.Rate(10)
        while not rospy.is_shutdown() and (rospy.Time.now() - start).to_sec() < duration_s:
            if mode == 'empty' and len(detections) >= wanted_frames:
                break
            drive.publish(cmd)
            rate.sleep()
        drive.publish(Twist())

        frames = seen = found = unmatched = boxes = 0
        misses = []
        for stamp, msg in sorted(detections.items()):
            gt = truth.get(stamp)
            if gt is None:
                continue
            frames += 1
            boxes += len(msg.people)
            flags, extra = match(msg.people, gt.boxes)
            unmatched += extra
            for box, hit in zip(gt.boxes, flags):
                if box.visible_fraction >= MIN_VISIBLE and MIN_DISTANCE_M <= box.distance_m <= MAX_DISTANCE_M:
                    seen += 1
                    found += hit
                    if not hit:
                        misses.append('%s@%.1fm/%.2f' % (box.person_id, box.distance_m, box.visible_fraction))
        recall = found / seen if seen else float('nan')
        summary = ('%d processed frames with truth, %d true boxes (visible >= %.1f, %g-%g m), %d found: recall '
                   '%.3f; %d detections, %d matching nobody; misses (person@distance/visible) %s'
                   % (frames, seen, MIN_VISIBLE, MIN_DISTANCE_M, MAX_DISTANCE_M, found, recall, boxes, unmatched,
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
