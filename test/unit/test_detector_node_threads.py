"""nodes/person_detector's worker threads outlive an unexpected error in one frame.

An exception out of a worker thread's loop ends that thread alone: the node stays up, its
subscriptions alive, and publishes nothing again; the watchdog then stops the robot for good
with no hint why. The threads log it (with its traceback, throttled), count the frame as
skipped and go on with the next frame.
"""
import threading

import pytest

from package_files import load_node_module

rospy = pytest.importorskip('rospy')


@pytest.fixture
def node(monkeypatch):
    module = load_node_module('person_detector')
    from follower_nav.health import EventMonitor
    logged = []
    monkeypatch.setattr(rospy, 'get_time', lambda: 1.0)
    monkeypatch.setattr(rospy, 'logerr_throttle', lambda period, msg: logged.append(msg))
    self = module.PersonDetectorNode.__new__(module.PersonDetectorNode)
    self.skipped = EventMonitor('frames skipped')
    self.frame_ready = threading.Condition()
    self.flow_ready = threading.Condition()
    self.newest_frame = self.flow_frame = self.flow_key = None
    self.flow_newest = self.flow_newest_grey = None
    self.logged = logged
    return self


def stop_after(monkeypatch, calls):
    """rospy.is_shutdown() turns True once `calls` has two entries (two frames taken)."""
    monkeypatch.setattr(rospy, 'is_shutdown', lambda: len(calls) >= 2)


def test_the_detector_thread_goes_on_after_an_error_in_a_frame(node, monkeypatch):
    calls = []

    def process(msg):
        calls.append(msg)
        if msg == 'frame 1':
            node.newest_frame = 'frame 2'        # arrived meanwhile
            raise IndexError('a defect met by one frame')

    node.process = process
    node.newest_frame = 'frame 1'
    stop_after(monkeypatch, calls)
    node.work()
    assert calls == ['frame 1', 'frame 2']
    assert node.skipped.total == 1
    assert len(node.logged) == 1 and 'IndexError: a defect met by one frame' in node.logged[0]
    assert 'detector thread' in node.logged[0]


def test_the_flow_thread_goes_on_after_an_error_and_starts_again_from_the_next_detection(node, monkeypatch):
    calls, restarts = [], []

    def flow_step(frame, key):
        calls.append(frame)
        if frame == 'frame 1':
            node.flow_frame = 'frame 2'
            node.flow_newest = 'frame 1'
            raise ValueError('bad points')

    node.flow_step = flow_step
    node.steps = type('Steps', (), {'restart': lambda self: restarts.append(True)})()
    node.flow_frame = 'frame 1'
    stop_after(monkeypatch, calls)
    node.flow_work()
    assert calls == ['frame 1', 'frame 2']
    assert restarts == [True] and node.flow_newest is None
    assert node.skipped.total == 1 and 'flow thread' in node.logged[0]
