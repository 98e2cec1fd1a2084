#!/usr/bin/python3
"""rostest: /diagnostics_agg (diagnostic_aggregator) and rosdiagnostic say what is wrong.

1. No camera, no map: the detector's camera status and the predictor's and move_base's map
   statuses are ERROR with what is missing; `rosrun person_follower rosdiagnostic` prints them.
2. Images, depth and camera_info at 10 Hz without the camera -> map transform: the camera is
   OK again, the identifier's tf status is ERROR naming camera_rgb_optical_frame, and after
   10 s of images in which nobody is found the detector warns 'nobody detected for ...'.
3. A map: the map statuses turn OK.
"""
import subprocess
import time
import unittest

import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, Image

from person_follower.msg import GroundTruthBoxArray

CAMERA = '/Perception/person_detector: camera'
DETECTOR = '/Perception/person_detector: detector'
TF = '/Perception/target_identifier: tf'
PREDICTOR_MAP = '/Prediction/trajectory_predictor: map'
MOVE_BASE_MAP = '/Navigation/move_base: map'


class DiagnosticsTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node('diagnostics_test')
        self.statuses = {}
        rospy.Subscriber('/diagnostics_agg', DiagnosticArray, self.on_agg, queue_size=10)
        self.image_pub = rospy.Publisher('/camera/rgb/image_raw', Image, queue_size=2)
        self.depth_pub = rospy.Publisher('/camera/depth_registered/image_raw', Image, queue_size=2)
        self.info_pub = rospy.Publisher('/camera/rgb/camera_info', CameraInfo, queue_size=2)
        self.boxes_pub = rospy.Publisher('/sim/ground_truth/boxes', GroundTruthBoxArray, queue_size=2)
        self.map_pub = rospy.Publisher('/map', OccupancyGrid, queue_size=1, latch=True)

    def on_agg(self, msg):
        for status in msg.status:
            self.statuses[status.name] = (status.level, status.message)

    def wait_for(self, name, level, contains, limit_s, during=None):
        """Wait until status `name` has `level` and a message containing `contains`."""
        deadline = time.monotonic() + limit_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if during is not None:
                during()
            got = self.statuses.get(name)
            if got is not None and got[0] == level and contains in got[1]:
                return got
            rospy.sleep(0.1)
        self.fail('%s never %d with %r within %.0f s; last %r (all: %s)'
                  % (name, level, contains, limit_s, self.statuses.get(name), sorted(self.statuses)))

    def publish_frame(self):
        stamp = rospy.Time.now()
        image = Image(height=480, width=640, encoding='bgr8', step=640 * 3, data=bytes(640 * 480 * 3))
        depth = Image(height=480, width=640, encoding='32FC1', step=640 * 4,
                      data=np.full((480, 640), 2.0, np.float32).tobytes())
        info = CameraInfo(height=480, width=640, K=[554.3, 0, 320, 0, 554.3, 240, 0, 0, 1])
        for msg in (image, depth, info):
            msg.header.stamp, msg.header.frame_id = stamp, 'camera_rgb_optical_frame'
        boxes = GroundTruthBoxArray()
        boxes.header = image.header
        self.image_pub.publish(image)
        self.depth_pub.publish(depth)
        self.info_pub.publish(info)
        self.boxes_pub.publish(boxes)

    def test_what_is_wrong(self):
        self.wait_for(CAMERA, DiagnosticStatus.ERROR, 'no image on /camera/rgb/image_raw', 60.0)
        self.wait_for(PREDICTOR_MAP, DiagnosticStatus.ERROR, 'no map', 30.0)
        self.wait_for(MOVE_BASE_MAP, DiagnosticStatus.ERROR, 'no map', 30.0)
        shown = subprocess.run(['rosrun', 'person_follower', 'rosdiagnostic', '--nocolor'],
                               stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60).stdout
        self.assertIn('[ ERROR ] /Perception/person_detector: camera - no image on /camera/rgb/image_raw', shown)
        self.assertIn('[ ERROR ] /Navigation/move_base: map - no map', shown)

        last = [0.0]

        def frames():
            if time.monotonic() - last[0] >= 0.1:
                last[0] = time.monotonic()
                self.publish_frame()
        self.wait_for(CAMERA, DiagnosticStatus.OK, 'image on /camera/rgb/image_raw at', 30.0, frames)
        self.wait_for(TF, DiagnosticStatus.ERROR, 'no transform camera_rgb_optical_frame -> map', 30.0, frames)
        _, message = self.wait_for(DETECTOR, DiagnosticStatus.WARN, 'nobody detected for', 40.0, frames)
        quiet_s = float(message.split('nobody detected for ')[1].split(' s')[0])
        # The monitor warns only once more than 10 s have passed (test_health); its message rounds
        # to 0.1 s, so 10.04 s reads '10.0'.
        self.assertGreaterEqual(quiet_s, 10.0)
        self.assertEqual(self.statuses[CAMERA][0], DiagnosticStatus.OK)   # images kept coming all along

        grid = OccupancyGrid()
        grid.header.frame_id = 'map'
        grid.info.resolution, grid.info.width, grid.info.height = 0.1, 50, 50
        grid.info.origin.orientation.w = 1.0
        grid.data = [0] * 2500
        self.map_pub.publish(grid)
        self.wait_for(PREDICTOR_MAP, DiagnosticStatus.OK, 'map 50x50', 30.0, frames)
        self.wait_for(MOVE_BASE_MAP, DiagnosticStatus.OK, 'map 50 x 50', 30.0, frames)


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'diagnostics', DiagnosticsTest)
