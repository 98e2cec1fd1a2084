"""frame_matching.frame_lost: a detection frame whose colour or depth frame was dropped is given up
at once (a newer one of that topic is in), not after max_pending_s holding newer frames back; DepthFrames: a
malformed depth frame (no pixel in range) is never paired."""
import numpy as np

from person_follower.perception.frame_matching import DepthFrames, frame_lost

OFFSET_S = 0.05


def test_complete_frame_is_not_lost():
    assert frame_lost(1.00, True, True, [0.96, 1.00, 1.04], [1.00, 1.04], OFFSET_S) is None


def test_colour_image_not_yet_in_may_still_come():
    assert frame_lost(1.00, False, True, [0.92, 0.96], [0.96, 1.00], OFFSET_S) is None


def test_colour_image_dropped_once_a_newer_one_is_in():
    assert frame_lost(1.00, False, True, [0.96, 1.04], [1.00], OFFSET_S) == 'colour image'


def test_depth_within_the_offset_may_still_come():
    # Only depth frames up to 1.04 are in: one within 0.05 s of 1.00 may still arrive.
    assert frame_lost(1.00, True, False, [1.00], [0.92, 1.04], OFFSET_S) is None


def test_depth_dropped_once_one_beyond_the_offset_is_in():
    assert frame_lost(1.00, True, False, [1.00], [0.92, 1.08], OFFSET_S) == 'depth image'


def test_nothing_in_yet_waits():
    assert frame_lost(1.00, False, False, [], [], OFFSET_S) is None


GOOD = np.full((4, 6), 2.5, np.float32)
NAN = np.full((4, 6), np.nan, np.float32)


def test_a_nan_depth_frame_is_refused_and_a_good_one_kept():
    frames = DepthFrames(0.3, 8.0)
    assert frames.offer(1.00, NAN) == 'no depth pixel within [0.30, 8.00] m'
    assert frames.offer(1.00, np.full((4, 6), 1e30, np.float32)) != ''
    assert frames.stamps_s() == []
    assert frames.offer(1.04, GOOD, 'header') == ''
    assert frames.stamps_s() == [1.04]
    assert frames.nearest(1.04, OFFSET_S).source == 'header'


def test_a_burst_of_nan_depth_frames_beside_the_real_ones_leaves_every_detection_frame_its_real_depth():
    """Issue 14 item 6: the fault test's "NaN depth" burst publishes all-NaN frames, stamped now, beside the
    camera's. Main paired the detection frame with whichever was nearest in time: its people without positions, the
    target often not chosen, published as a frame without it. Every detection frame now finds a real depth frame."""
    frames = DepthFrames(0.3, 8.0)
    for k in range(25):
        real_s = 1.0 + 0.04 * k
        assert frames.offer(real_s, GOOD, ('real', k)) == ''
        assert frames.offer(real_s + 0.001, NAN, ('nan', k)) != ''     # a burst message right after each real one
        paired = frames.nearest(real_s + 0.001, OFFSET_S)
        assert paired is not None and paired.source == ('real', k)


def test_with_only_nan_depth_no_detection_frame_is_paired_so_none_is_published():
    # A burst with no real depth frame near: nothing to pair with (the node skips the detection frame, publishing
    # nothing, once frame_lost or max_pending_s says so), rather than a frame of people without positions.
    frames = DepthFrames(0.3, 8.0)
    frames.offer(1.00, GOOD)
    for k in range(1, 26):
        frames.offer(1.00 + 0.04 * k, NAN)
    assert frames.nearest(1.04, OFFSET_S) is not None        # the real frame before the burst, within the offset
    assert frames.nearest(1.20, OFFSET_S) is None
    assert frame_lost(1.20, True, False, [1.20], frames.stamps_s(), OFFSET_S) is None   # still waiting
    frames.offer(1.30, GOOD)
    assert frame_lost(1.20, True, False, [1.20, 1.24], frames.stamps_s(), OFFSET_S) == 'depth image'


def test_depth_frames_keep_the_latest_only():
    frames = DepthFrames(0.3, 8.0, keep=3)
    for k in range(5):
        frames.offer(float(k), GOOD)
    assert frames.stamps_s() == [2.0, 3.0, 4.0]
    frames.clear()
    assert frames.nearest(4.0, OFFSET_S) is None
