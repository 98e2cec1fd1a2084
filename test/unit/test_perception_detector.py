"""Detector backends other than the SSD model: factory, HOG, ground truth; the tracker."""
import os

import cv2
import numpy as np
import pytest

from person_follower.perception.detector import (Detection, GroundTruthBoxInput, GroundTruthDetector,
                                                 HogDetector, clip_box, make_detector)
from person_follower.perception.tracker import PersonTracker

VTEST = '/usr/share/doc/opencv-doc/examples/data/vtest.avi'
BLANK = np.zeros((480, 640, 3), np.uint8)


def test_factory_rejects_an_unknown_backend():
    with pytest.raises(ValueError, match='yolo'):
        make_detector('yolo')


def test_clip_box_rounds_clips_and_drops_empty_boxes():
    assert clip_box(-5.2, 10.4, 700, 20.6, 640, 480) == (0, 10, 639, 21)
    assert clip_box(650, 10, 700, 20, 640, 480) is None


def test_detect_rejects_a_non_bgr_image():
    with pytest.raises(ValueError):
        GroundTruthDetector().detect(np.zeros((480, 640), np.float32))


def test_ground_truth_exact_boxes_and_visibility_filter():
    detector = GroundTruthDetector(min_visible_fraction=0.3, confidence=0.9)
    detector.set_ground_truth([GroundTruthBoxInput(100, 50, 160, 300, 1.0),
                               GroundTruthBoxInput(400, 60, 450, 290, 0.2),
                               GroundTruthBoxInput(600, 50, 700, 300, 0.9)])
    found = detector.detect(BLANK)
    assert [(d.u_min, d.v_min, d.u_max, d.v_max) for d in found] == [(100, 50, 160, 300), (600, 50, 639, 300)]
    assert all(d.confidence == pytest.approx(0.9) and d.track_id == -1 for d in found)


def test_ground_truth_miss_rate_jitter_and_false_positives_are_as_configured():
    box = GroundTruthBoxInput(200, 100, 260, 340)
    misses = GroundTruthDetector(miss_rate=0.3, seed=1)
    misses.set_ground_truth([box])
    seen = sum(len(misses.detect(BLANK)) for _ in range(2000))
    assert seen / 2000 == pytest.approx(0.7, abs=0.03)

    jitter = GroundTruthDetector(jitter_px=3.0, seed=2)
    jitter.set_ground_truth([box])
    u_min = np.array([jitter.detect(BLANK)[0].u_min for _ in range(2000)])
    assert u_min.mean() == pytest.approx(200, abs=0.3)
    assert u_min.std() == pytest.approx(3.0, abs=0.3)   # rounding adds ~0.08 px^2

    ghosts = GroundTruthDetector(false_positive_rate=0.5, seed=3)
    ghosts.set_ground_truth([])
    counts = [len(ghosts.detect(BLANK)) for _ in range(2000)]
    assert np.mean(counts) == pytest.approx(0.5, abs=0.05)


def test_hog_finds_pedestrians_in_vtest_where_the_ssd_would():
    assert os.path.isfile(VTEST), VTEST + ' missing: install opencv-doc (make setup)'
    capture = cv2.VideoCapture(VTEST)
    capture.set(cv2.CAP_PROP_POS_FRAMES, 20)
    ok, frame = capture.read()
    assert ok
    frame = cv2.resize(frame, (640, 480))
    found = HogDetector(score_threshold=0.5).detect(frame)
    assert len(found) >= 2
    for d in found:
        assert 0 <= d.u_min < d.u_max < 640 and 0 <= d.v_min < d.v_max < 480
        assert d.height_px == pytest.approx(2 * d.width_px, rel=0.05)   # the 64x128 window
        assert 0.5 <= d.confidence < 1.0
    assert HogDetector.svm_to_confidence(0.0) == pytest.approx(0.5)
    assert HogDetector().detect(BLANK) == []


def box_at(cu, cv, w=40, h=100):
    return Detection(int(cu - w / 2), int(cv - h / 2), int(cu + w / 2) - 1, int(cv + h / 2) - 1, 0.9)


def test_track_ids_stay_with_two_walkers_and_a_new_person_gets_a_new_id():
    tracker = PersonTracker()
    ids = []
    for k in range(50):
        t = k / 30.0
        # Walking towards each other from 400 px apart.
        frame = [box_at(100 + 4 * k, 240), box_at(500 - 3 * k, 250)]
        if k >= 30:
            frame.append(box_at(320, 100, 30, 80))
        tracker.update(frame, t)
        ids.append([d.track_id for d in frame])
    assert all(frame_ids[:2] == [0, 1] for frame_ids in ids)
    assert all(frame_ids[2] == 2 for frame_ids in ids[30:])


def test_constant_velocity_carries_an_id_through_a_gap():
    """20 px/frame for 3 missed frames: the last box no longer overlaps, the prediction does."""
    tracker = PersonTracker(max_center_distance_heights=0.6)
    for k in range(10):
        tracker.update([box_at(100 + 20 * k, 240)], k * 0.1)
    gap_end = 13
    reappeared = tracker.update([box_at(100 + 20 * gap_end, 240)], gap_end * 0.1)
    assert reappeared[0].track_id == 0

    still = PersonTracker(max_center_distance_heights=0.6, beta=0.0)   # no velocity estimate
    for k in range(10):
        still.update([box_at(100 + 20 * k, 240)], k * 0.1)
    assert still.update([box_at(100 + 20 * gap_end, 240)], gap_end * 0.1)[0].track_id == 1


def test_tracks_expire_and_time_going_back_resets():
    tracker = PersonTracker(max_unseen_s=1.0)
    tracker.update([box_at(300, 240)], 0.0)
    assert tracker.update([box_at(300, 240)], 1.5)[0].track_id == 1   # old track dropped
    assert tracker.update([box_at(300, 240)], 0.2)[0].track_id == 2   # bag restarted: reset
    assert len(tracker.tracks) == 1


def test_caffe_backend_needs_both_user_files(tmp_path):
    prototxt = tmp_path / 'MobileNetSSD_deploy.prototxt'
    prototxt.write_text('name: "x"\n')
    with pytest.raises(FileNotFoundError) as error:
        make_detector('caffe', prototxt_path=str(prototxt),
                      caffemodel_path=str(tmp_path / 'missing.caffemodel'))
    assert 'missing.caffemodel' in str(error.value) and '~caffe_model' in str(error.value)
