#!/usr/bin/python3
"""rostest: Debian's rviz on a virtual screen shows the running simulator with rviz/follow.rviz.

Starts Xvfb, then rviz with the package's config, waits until the map and the
simulator's markers are being published, takes a screenshot of the whole screen
(ImageMagick's import), and checks that the 3D view is not blank: the map's free
cells (light grey), its walls and the blue robot marker must all be drawn.
"""
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import cv2
import numpy as np
import rospkg
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from visualization_msgs.msg import MarkerArray

PACKAGE = rospkg.RosPack().get_path('person_follower')
SHOT = os.path.join(PACKAGE, 'results', 'rviz', 'sim_screenshot.png')


def start_xvfb():
    """Xvfb on the first free display; returns (process, ':N')."""
    read_fd, write_fd = os.pipe()
    xvfb = subprocess.Popen(['Xvfb', '-displayfd', str(write_fd), '-screen', '0', '1400x1000x24', '-nolisten', 'tcp'],
                            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as pipe:
        display = pipe.readline().strip()
    return xvfb, ':' + display


class RvizScreenshotTest(unittest.TestCase):
    def test_rviz_draws_map_and_robot(self):
        rospy.init_node('rviz_screenshot_test')
        rospy.wait_for_message('/map', OccupancyGrid, timeout=30.0)
        rospy.wait_for_message('/sim/markers', MarkerArray, timeout=30.0)
        xvfb, display = start_xvfb()
        rviz = None
        try:
            env = dict(os.environ, DISPLAY=display)
            log = tempfile.TemporaryFile()
            rviz = subprocess.Popen(['rviz', '-d', os.path.join(PACKAGE, 'rviz', 'follow.rviz'),
                                     '__name:=rviz_under_test'], env=env, stdout=log, stderr=log)
            time.sleep(15.0)                 # rviz start-up, then a few map and marker updates
            self.assertIsNone(rviz.poll(), 'rviz exited early')
            os.makedirs(os.path.dirname(SHOT), exist_ok=True)
            subprocess.run(['import', '-display', display, '-window', 'root', SHOT], check=True, timeout=30)
        finally:
            if rviz is not None:
                rviz.terminate()
                rviz.wait(timeout=10)
            xvfb.terminate()
        image = cv2.imread(SHOT)
        self.assertIsNotNone(image, 'no screenshot written')
        view = image[80:950, 380:1380]       # the 3D view, right of the panels
        b, g, r = (view[..., i].astype(int) for i in range(3))
        light_grey = (np.abs(r - g) < 8) & (np.abs(g - b) < 8) & (r > 170)       # free map cells
        dark = (r < 30) & (g < 30) & (b < 30)                                    # walls
        blue = (b > 150) & (r < 110) & (g < 110)                                 # the robot marker
        self.assertGreater(light_grey.mean(), 0.03, 'map free space not drawn')
        self.assertGreater(dark.sum(), 500, 'map walls not drawn')
        self.assertGreater(blue.sum(), 30, 'robot marker not drawn')


if __name__ == '__main__':
    if not shutil.which('Xvfb') or not shutil.which('import'):
        raise SystemExit('rviz_screenshot_test needs Xvfb and ImageMagick (make setup installs them)')
    rostest.rosrun('person_follower', 'rviz_screenshot', RvizScreenshotTest)
