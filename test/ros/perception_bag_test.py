#!/usr/bin/python3
"""rostest: the perception nodes run unchanged on a recorded bag.

Phase 1 records a short bag with `rosbag record` from the simulator alone (sim.launch
stack:=false: simulator + robot_state_publisher, person_model blocks, paper_distractors,
robot standing): camera, depth, camera_info, tf, tf_static, scan, odom and the
simulator's boxes. The simulator is then shut down, so nothing but the bag is left.
Phase 2 starts perception.launch (person_detector with the ground_truth backend +
target_identifier) and plays the bag's perception inputs with `rosbag play --clock --pause`,
unpaused (its pause_playback service) only once every perception node is connected to every
played topic it reads, and the identifier to the detector's output. (`--wait-for-subscribers`
waits for one subscriber per topic: the colour image has two, and on a slow CI machine the
identifier's connection came 0.8 s after the detector's, its first 8 frames lost.) Out must come one
PersonArray per played image (stamped with that image's stamp), the target located
within 0.15 m of its true position in >= 95 % of the frames where it is visible and
unoccluded (INIT's frames, the appearance model learned, not counted; INIT must end within
INIT_SLACK_FRAMES of init_frames), and no bystander flagged. The bag is written to a temporary folder at run
time and deleted: nothing recorded is committed.
"""
import math
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest
from xmlrpc.client import ServerProxy

import rosbag
import rosgraph
import roslaunch.parent
import roslaunch.rlutil
import rospkg
import rospy
import rostest
from std_srvs.srv import SetBool

from perception_sim_test import corners, iou
from person_follower.msg import PersonArray

PACKAGE = rospkg.RosPack().get_path('person_follower')
RECORD_S = 8.0                 # sim seconds recorded
INIT_SLACK_FRAMES = 5          # INIT may take this many frames beyond init_frames (a missed detection)
CAMERA_RATE_HZ = 10.0
TOPICS = ['/tf', '/tf_static', '/camera/rgb/image_raw', '/camera/rgb/camera_info',
          '/camera/depth_registered/image_raw', '/camera/depth_registered/camera_info', '/scan', '/odom',
          '/sim/ground_truth/boxes', '/sim/ground_truth/labelled_boxes']
PLAYED = ['/tf', '/tf_static', '/camera/rgb/image_raw', '/camera/rgb/camera_info', '/camera/depth_registered/image_raw',
          '/sim/ground_truth/boxes']
MIN_VISIBLE, MAX_ERROR_M, MIN_GOOD_FRACTION = 0.6, 0.15, 0.95
MIN_FRAMES = 40
PERCEPTION_NODES = ('/person_detector', '/target_identifier')


def launch(run_id, name, args, params=()):
    """Start launch/<name> with args (and extra global params set after it) on the test's master."""
    xml = '<launch><include file="%s">%s</include>%s</launch>' % (
        os.path.join(PACKAGE, 'launch', name),
        ''.join('<arg name="%s" value="%s"/>' % tuple(a.split(':=', 1)) for a in args),
        ''.join('<param name="%s" value="%s"/>' % p for p in params))
    parent = roslaunch.parent.ROSLaunchParent(run_id, [], is_core=False, show_summary=False, roslaunch_strs=[xml])
    parent.start()
    return parent


def wait_until(condition, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if condition():
            return
        time.sleep(0.1)
    raise AssertionError('timed out after %.0f s waiting for %s' % (timeout_s, what))


def subscribed(node, topic):
    _pubs, subs, _srvs = rosgraph.Master('/perception_bag_test').getSystemState()
    return node in dict(subs).get(topic, [])


def recorder_subscribed_to_all():
    _pubs, subs, _srvs = rosgraph.Master('/perception_bag_test').getSystemState()
    subs = dict(subs)
    return all(any(node.startswith('/record') for node in subs.get(topic, [])) for topic in TOPICS)


def inbound_topics(node):
    """The topics `node` has a connected inbound (subscriber) connection on, from its own bus info."""
    uri = rosgraph.Master('/perception_bag_test').lookupNode(node)
    _code, _msg, bus = ServerProxy(uri).getBusInfo('/perception_bag_test')
    return {c[4] for c in bus if c[2] == 'i' and (len(c) <= 5 or c[5])}


def perception_connected():
    """Every perception node connected to each played topic it subscribes and to the other's outputs
    it subscribes (the player being the only publisher of the played ones)."""
    pubs, subs, _srvs = rosgraph.Master('/perception_bag_test').getSystemState()
    pubs, subs = dict(pubs), dict(subs)
    for node in PERCEPTION_NODES:
        others = set(PERCEPTION_NODES) - {node}
        needed = {topic for topic, nodes in subs.items() if node in nodes
                  and (topic in PLAYED or others & set(pubs.get(topic, [])))}
        if not needed <= inbound_topics(node):
            return False
    return True


def pause_service():
    """The paused rosbag player's pause_playback service ('' until it is up)."""
    _pubs, _subs, srvs = rosgraph.Master('/perception_bag_test').getSystemState()
    return next((name for name, _ in srvs if name.startswith('/play_') and name.endswith('/pause_playback')), '')


def published(topic):
    pubs, _subs, _srvs = rosgraph.Master('/perception_bag_test').getSystemState()
    return bool(dict(pubs).get(topic))


class PerceptionBagTest(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.mkdtemp(prefix='perception_bag_')
        self.bag_path = os.path.join(self.folder, 'short.bag')
        self.run_id = roslaunch.rlutil.get_or_generate_uuid(None, False)
        roslaunch.configure_logging(self.run_id)

    def tearDown(self):
        shutil.rmtree(self.folder, ignore_errors=True)

    def record(self):
        # person_model blocks: no photo-real (vtest.avi) sprites in a bag, even a temporary one.
        simulator = launch(self.run_id, 'sim.launch', ['scenario:=paper_distractors', 'stack:=false',
                                                       'camera_rate:=%g' % CAMERA_RATE_HZ],
                           params=[('/simulator/person_model', 'blocks')])
        recorder = None
        try:
            wait_until(lambda: published('/camera/rgb/image_raw'), 30.0, 'the simulator')
            recorder = subprocess.Popen(['rosbag', 'record', '--quiet', '-O', self.bag_path] + TOPICS,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            wait_until(recorder_subscribed_to_all, 30.0, 'rosbag record to subscribe')
            start_s = rospy.get_time()
            wait_until(lambda: rospy.get_time() >= start_s + RECORD_S, 60.0, '%.0f s of sim time' % RECORD_S)
        finally:
            if recorder is not None:
                recorder.send_signal(signal.SIGINT)
                recorder.wait(timeout=30)
            simulator.shutdown()
        wait_until(lambda: not published('/clock') and not published('/camera/rgb/image_raw'), 15.0,
                   'the simulator to be gone')

    def test_perception_runs_on_a_recorded_bag(self):
        rospy.init_node('perception_bag_test')
        self.record()
        with rosbag.Bag(self.bag_path) as bag:
            image_stamps = {m.header.stamp for _t, m, _ in bag.read_messages(['/camera/rgb/image_raw'])}
            # The detector's anonymous boxes are played; the labelled ones judge (the truth boundary).
            box_stamps = {m.header.stamp for _t, m, _ in bag.read_messages(['/sim/ground_truth/boxes'])}
            truth = {m.header.stamp: m for _t, m, _ in bag.read_messages(['/sim/ground_truth/labelled_boxes'])}
            depth_stamps = {m.header.stamp for _t, m, _ in bag.read_messages(['/camera/depth_registered/image_raw'])}
            first_tf_s = min(t.header.stamp.to_sec() for _t, m, _ in bag.read_messages(['/tf']) for t in m.transforms)
            recorded = set(bag.get_type_and_topic_info().topics)
        self.assertLessEqual({'/tf', '/tf_static', '/camera/rgb/image_raw'}, recorded)

        people = {}
        rospy.Subscriber('/target_identifier/people', PersonArray,
                         lambda m: people.__setitem__(m.header.stamp, m), queue_size=200)
        # INIT learns the target where it stands ahead (the bag starts when the recorder is up: it may
        # have walked off).
        # The simulated world's overlay (the ground_truth backend, its people's depth), as sim.launch lays it.
        world = os.path.join(PACKAGE, 'config', 'sim_world.yaml')
        perception = launch(self.run_id, 'perception.launch', ['world:=%s' % world, 'init_max_distance_m:=6.0'])
        try:
            wait_until(lambda: subscribed('/target_identifier', '/camera/rgb/image_raw')
                       and subscribed('/person_detector', '/sim/ground_truth/boxes'), 30.0, 'perception')
            # The perception inputs only, played once every perception node is connected to them.
            player = subprocess.Popen(['rosbag', 'play', '--quiet', '--clock', '--pause', self.bag_path,
                                       '--topics'] + PLAYED, stdin=subprocess.DEVNULL,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            try:
                wait_until(pause_service, 30.0, 'rosbag play')
                wait_until(perception_connected, 30.0, 'the perception nodes to connect to the bag')
                rospy.ServiceProxy(pause_service(), SetBool)(False)
                _out, err = player.communicate(timeout=60)
            finally:
                if player.poll() is None:
                    player.kill()
                    player.wait()
            self.assertEqual(player.returncode, 0, err[-500:])
            time.sleep(1.0)           # the last frames through the pipeline
        finally:
            perception.shutdown()

        self.assertTrue(people, 'no PersonArray out of the bag')
        self.assertLessEqual(set(people), image_stamps, 'people stamped with stamps not in the bag')
        # An image can only be processed with its boxes and depth frame, after the first tf (the
        # recorder's subscriptions connect one after another).
        complete = {s for s in image_stamps if s in box_stamps and s in depth_stamps and s.to_sec() >= first_tf_s}
        missing = sorted('%.2f' % t.to_sec() for t in complete - set(people))
        # (How many frames the bag holds depends on the load: the simulator's image publisher keeps
        # only the newest 2 for a slow subscriber. MIN_FRAMES below says whether there are enough.)
        self.assertGreaterEqual(len(set(people) & complete), 0.9 * len(complete),
                                '%d PersonArrays for %d complete frames; none for %s'
                                % (len(people), len(complete), ' '.join(missing)))
        counted = good = 0
        errors, bystanders = [], []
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
            self.assertLessEqual(len(flagged), 1)
            if flagged:
                best = max(gt.boxes, key=lambda b: iou(corners(b), corners(flagged[0])), default=None)
                if best is not None and not best.is_target and iou(corners(best), corners(flagged[0])) > 0.3:
                    bystanders.append((stamp.to_sec(), best.person_id))
            targets = [b for b in gt.boxes if b.is_target]
            if not targets:
                continue
            target = targets[0]
            if target.visible_fraction < MIN_VISIBLE or any(
                    iou(corners(target), corners(b)) > 0 for b in gt.boxes if not b.is_target):
                continue
            counted += 1
            if flagged and flagged[0].has_position:
                error = math.hypot(flagged[0].position.x - target.position.x,
                                   flagged[0].position.y - target.position.y)
                errors.append(error)
                good += error <= MAX_ERROR_M
        errors.sort()
        summary = ('%d images played (%d complete), %d PersonArrays; %d visible unoccluded frames, %d within %.2f m; '
                   'median error %.3f m, max %.3f m'
                   % (len(image_stamps), len(complete), len(people), counted, good, MAX_ERROR_M,
                      errors[len(errors) // 2] if errors else math.nan, errors[-1] if errors else math.nan))
        print('perception_bag_test: ' + summary, flush=True)
        self.assertGreaterEqual(counted, MIN_FRAMES, summary)
        self.assertGreaterEqual(good, MIN_GOOD_FRACTION * counted, summary)
        self.assertEqual(bystanders, [], 'bystander flagged: %s' % bystanders[:5])


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'perception_bag', PerceptionBagTest)
