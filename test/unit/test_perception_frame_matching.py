"""frame_matching.frame_lost: a detection frame whose colour or depth frame was dropped is given up
at once (a newer one of that topic is in), not after max_pending_s holding newer frames back."""
from person_follower.perception.frame_matching import frame_lost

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
