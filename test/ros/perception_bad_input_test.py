#!/usr/bin/python3
"""rostest: perception nodes skip bad frames, stay alive, and locate people in good ones."""
import math
import time
import unittest

import cv2
import numpy as np
import rosnode
import rospy
import rostest
import tf2_ros
from cv_bridge import CvBridge
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, Image
from visualization_msgs.msg import Marker, MarkerArray

from person_follower.msg import Person, PersonArray
from person_follower.perception.detector_config import params_from_config

FRAME = 'camera_rgb_optical_frame'
VTEST = '/usr/share/doc/opencv-doc/examples/data/vtest.avi'
SSD_SCORE_THRESHOLD = params_from_config().ssd_score_threshold   # the node's, from config/person_detector.yaml
FX = 320.0 / math.tan(math.radians(30.0))
TARGET_BOX = (280, 60, 359, 479)     # white shirt, 1.8 m away, centred
OTHER_BOX = (460, 120, 509, 479)     # red shirt, 3 m away


def scene():
    image = np.full((480, 640, 3), 90, np.uint8)
    image[150:330, 280:360] = (240, 240, 240)
    image[170:300, 460:510] = (30, 30, 200)
    depth = np.full((480, 640), 6.0, np.float32)
    depth[60:480, 280:360] = 1.8
    depth[120:480, 460:510] = 3.0
    return image, depth


class PerceptionBadInputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('perception_bad_input_test')
        cls.bridge = CvBridge()
        cls.people = []
        cls.detections = []
        rospy.Subscriber('/target_identifier/people', PersonArray, cls.people.append, queue_size=20)
        rospy.Subscriber('/person_detector/detections', PersonArray, cls.detections.append, queue_size=20)
        cls.markers = []
        cls.debug_images = []
        rospy.Subscriber('/target_identifier/markers', MarkerArray, cls.markers.append, queue_size=20)
        rospy.Subscriber('/target_identifier/debug_image', Image, cls.debug_images.append, queue_size=20)
        cls.image_pub = rospy.Publisher('/test/image', Image, queue_size=5, latch=False)
        cls.depth_pub = rospy.Publisher('/test/depth', Image, queue_size=5)
        cls.info_pub = rospy.Publisher('/test/camera_info', CameraInfo, queue_size=5, latch=True)
        cls.dets_pub = rospy.Publisher('/test/detections', PersonArray, queue_size=5)
        cls.detector_image_pub = rospy.Publisher('/test/detector_image', Image, queue_size=5)
        cls.ssd_image_pub = rospy.Publisher('/test/ssd_image', Image, queue_size=5)
        cls.ssd_detections = []
        rospy.Subscriber('/ssd_detector/detections', PersonArray, cls.ssd_detections.append, queue_size=20)
        cls.static_tf = tf2_ros.StaticTransformBroadcaster()
        deadline = time.time() + 20.0
        while time.time() < deadline and not (cls.image_pub.get_num_connections()
                                              and cls.dets_pub.get_num_connections()
                                              and cls.detector_image_pub.get_num_connections()
                                              and cls.ssd_image_pub.get_num_connections()):
            time.sleep(0.1)
        time.sleep(0.5)

    def send(self, image=None, depth=None, depth_encoding='32FC1', colour_encoding='bgr8', stamp=None):
        """Publish one frame (colour, depth, detections with the same stamp); return the stamp."""
        stamp = stamp or rospy.Time.now()
        good_image, good_depth = scene()
        image = good_image if image is None else image
        depth = good_depth if depth is None else depth
        if isinstance(image, Image):
            image_msg = image
        else:
            image_msg = self.bridge.cv2_to_imgmsg(image, colour_encoding)
        if depth_encoding == '16UC1':
            depth_msg = self.bridge.cv2_to_imgmsg(np.nan_to_num(depth * 1000.0).astype(np.uint16), '16UC1')
        else:
            depth_msg = self.bridge.cv2_to_imgmsg(depth.astype(np.float32), '32FC1')
        for msg in (image_msg, depth_msg):
            msg.header.stamp = stamp
            msg.header.frame_id = FRAME
        detections = PersonArray()
        detections.header = image_msg.header
        detections.image_width, detections.image_height = 640, 480
        for track_id, (u0, v0, u1, v1) in enumerate((TARGET_BOX, OTHER_BOX)):
            detections.people.append(Person(track_id=track_id, confidence=0.9, u_min=u0, v_min=v0, u_max=u1,
                                            v_max=v1, center_u=0.5 * (u0 + u1), center_v=0.5 * (v0 + v1)))
        self.image_pub.publish(image_msg)
        self.depth_pub.publish(depth_msg)
        self.dets_pub.publish(detections)
        return stamp

    def output_for(self, stamp, wait_s=1.0):
        deadline = time.time() + wait_s
        while time.time() < deadline:
            found = [m for m in self.people if m.header.stamp == stamp]
            if found:
                return found[0]
            time.sleep(0.05)
        return None

    @staticmethod
    def received(messages, stamp_of, stamp, wait_s=1.0):
        """The messages of ``stamp`` (waiting up to ``wait_s``): the node publishes its markers and debug
        image after ~people, so they may arrive a little later."""
        deadline = time.time() + wait_s
        while True:
            found = [m for m in messages if stamp_of(m) == stamp]
            if found or time.time() >= deadline:
                return found
            time.sleep(0.05)

    def publish_camera_info(self, width=640, height=480):
        info = CameraInfo()
        info.header.frame_id = FRAME
        info.width, info.height = width, height
        info.K = [FX, 0, 320.0, 0, FX, 240.0, 0, 0, 1]
        self.info_pub.publish(info)
        time.sleep(0.3)

    def publish_tf(self):
        tf = TransformStamped()
        tf.header.stamp = rospy.Time.now()
        tf.header.frame_id = 'map'
        tf.child_frame_id = FRAME
        tf.transform.translation.z = 1.47
        # Optical frame of a level camera looking along map +x: z forward, x right (-y), y down (-z).
        tf.transform.rotation.x, tf.transform.rotation.y = -0.5, 0.5
        tf.transform.rotation.z, tf.transform.rotation.w = -0.5, 0.5
        self.static_tf.sendTransform(tf)
        time.sleep(0.5)

    def test_1_identifier_skips_bad_frames_and_locates_good_ones(self):
        self.assertIsNone(self.output_for(self.send()), 'published without camera_info')
        self.publish_camera_info()
        before_tf = self.send()
        self.assertIsNone(self.output_for(before_tf), 'published without a map transform')
        self.publish_tf()
        # INIT: the appearance model learns the person centred within 2 m from init_frames good frames
        # (nobody is the target meanwhile), then flags them. The first is the frame sent before the
        # transform: it waited for it (as behind tf2's MessageFilter) and is used once the transform
        # (static: valid at any time) is there.
        for k in range(rospy.get_param('/target_identifier/init_frames') - 1):
            learning = self.output_for(self.send())
            self.assertIsNotNone(learning, 'no output for a good frame in INIT')
            self.assertEqual(learning.target_index, -1)
            if k == 0:
                waited = self.output_for(before_tf, wait_s=0.5)
                self.assertIsNotNone(waited, 'the frame that waited for its transform was dropped')
                self.assertEqual(waited.target_index, -1)

        good = self.output_for(self.send())
        self.assertIsNotNone(good, 'no output for a good frame')
        self.assertEqual(good.header.frame_id, 'map')
        self.assertEqual(good.target_index, 0)
        target, other = good.people
        self.assertTrue(target.is_target and not other.is_target)
        self.assertTrue(target.has_position)
        # 1.8 m to the shirt + 0.15 m to the body axis, straight ahead.
        self.assertAlmostEqual(target.position.x, 1.95, delta=0.03)
        self.assertAlmostEqual(target.position.y, 0.0, delta=0.03)
        self.assertLess(other.position.y, -0.8)    # right of the camera: map -y
        self.assertTrue(math.isfinite(target.height_m))

        # rviz: a green cylinder for the target, a red one for the other, both labelled with their ids.
        markers = self.received(self.markers, lambda m: m.markers[0].header.stamp if m.markers else None,
                                good.header.stamp)
        self.assertTrue(markers, 'no markers for the good frame')
        bodies = [m for m in markers[0].markers if m.type == Marker.CYLINDER]
        self.assertEqual(len(bodies), 2)
        self.assertGreater(bodies[0].color.g, 0.5)
        self.assertGreater(bodies[1].color.r, 0.5)
        self.assertAlmostEqual(bodies[0].pose.position.x, target.position.x, delta=1e-6)
        labels = [m.text for m in markers[0].markers if m.type == Marker.TEXT_VIEW_FACING]
        self.assertTrue(labels[0].startswith('target 0') and labels[1].startswith('id 1'), labels)
        debug = self.received(self.debug_images, lambda m: m.header.stamp, good.header.stamp)
        self.assertTrue(debug, 'no debug image for the good frame')
        picture = self.bridge.imgmsg_to_cv2(debug[0], 'bgr8')
        self.assertEqual(tuple(picture[TARGET_BOX[1], 300]), (0, 200, 0))   # green target box edge
        self.assertEqual(tuple(picture[OTHER_BOX[1], 480]), (0, 0, 230))    # red box edge

        self.assertIsNone(self.output_for(self.send(depth=np.full((240, 320), 2.0, np.float32))),
                          'depth/colour size mismatch not skipped')
        wrong = self.send(image=np.zeros((480, 640), np.float32), colour_encoding='32FC1')
        self.assertIsNone(self.output_for(wrong), 'wrong colour encoding not skipped')
        empty = Image(encoding='bgr8', height=0, width=0, step=0, data=b'')
        self.assertIsNone(self.output_for(self.send(image=empty)), 'empty image not skipped')

        # A depth image with no pixel in range (all NaN here) is malformed like the frames above: it is
        # refused on arrival and never paired, so its colour frame makes no people frame (since session
        # 19; before, such a frame listed the people without positions, and a burst of them made frames
        # without the target, which issue 14 item 6 forbids).
        self.assertIsNone(self.output_for(self.send(depth=np.full((480, 640), np.nan, np.float32))),
                          'a depth image without one valid pixel not skipped')

        millimetres = self.output_for(self.send(depth_encoding='16UC1'))
        self.assertIsNotNone(millimetres, 'no output for 16UC1 depth')
        self.assertAlmostEqual(millimetres.people[0].position.x, target.position.x, delta=0.01)

    def test_2_detector_skips_bad_images_and_a_missing_model_stops_start_up(self):
        bad = self.bridge.cv2_to_imgmsg(np.zeros((480, 640), np.float32), '32FC1')
        bad.header.stamp = rospy.Time.now()
        self.detector_image_pub.publish(bad)
        time.sleep(0.5)   # the detector keeps only the newest image: one at a time
        empty = Image(encoding='bgr8', height=0, width=0, step=0, data=b'')
        empty.header.stamp = rospy.Time.now()
        self.detector_image_pub.publish(empty)
        time.sleep(1.0)
        skipped = (bad.header.stamp, empty.header.stamp)
        self.assertEqual([m for m in self.detections if m.header.stamp in skipped], [])
        good = self.bridge.cv2_to_imgmsg(np.full((480, 640, 3), 128, np.uint8), 'bgr8')
        good.header.stamp = rospy.Time.now()
        good.header.frame_id = FRAME
        deadline = time.time() + 5.0
        while time.time() < deadline and not any(m.header.stamp == good.header.stamp
                                                 for m in self.detections):
            self.detector_image_pub.publish(good)
            time.sleep(0.5)
        replies = [m for m in self.detections if m.header.stamp == good.header.stamp]
        self.assertTrue(replies, 'the detector died or ignores good images after bad ones')
        self.assertEqual(replies[0].header.frame_id, FRAME)
        self.assertEqual((replies[0].image_width, replies[0].image_height), (640, 480))
        self.assertFalse(rosnode.rosnode_ping('/detector_without_model', max_count=1),
                         'the SSD detector started without its model file')

    def test_3_ssd_node_finds_the_walkers_of_vtest(self):
        capture = cv2.VideoCapture(VTEST)
        capture.set(cv2.CAP_PROP_POS_FRAMES, 300)
        ok, frame = capture.read()
        self.assertTrue(ok, VTEST)
        image = self.bridge.cv2_to_imgmsg(cv2.resize(frame, (640, 480)), 'bgr8')
        image.header.frame_id = FRAME
        # One frame at a time, each waited for: a frame sent while the detector still works on the last one
        # (its first, warm-up detection takes over 0.5 s on a loaded machine) is a 2 Hz stream whose newest
        # frame the box flow fills with the last detection's boxes, too old to carry (max_carry_s), so the
        # reply to it would be empty by design. Resent only when no reply came (the subscriber not yet up).
        deadline = time.time() + 30.0   # the node loads the model and warms up first
        replies = []
        while time.time() < deadline and not replies:
            image.header.stamp = rospy.Time.now()
            self.ssd_image_pub.publish(image)
            wait_until = min(deadline, time.time() + 5.0)
            while time.time() < wait_until and not replies:
                time.sleep(0.05)
                replies = [m for m in self.ssd_detections if m.header.stamp == image.header.stamp]
        self.assertTrue(replies, 'no detections from the ssd backend')
        people = replies[0].people
        self.assertGreaterEqual(len(people), 3)
        self.assertEqual(len({p.track_id for p in people}), len(people))
        self.assertTrue(all(p.confidence >= SSD_SCORE_THRESHOLD and p.v_max - p.v_min > p.u_max - p.u_min
                            for p in people))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'perception_bad_input_test', PerceptionBadInputTest)
