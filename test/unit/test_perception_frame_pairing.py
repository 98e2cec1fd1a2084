"""The depth frame paired with a detection frame (perception/frame_pairing, nodes/target_identifier)."""
from person_follower.perception.frame_pairing import WAIT, pair_depth


def test_the_same_stamp_is_taken_at_once():
    assert pair_depth(1.00, [0.96, 1.00], 1.00, 0.05) == 1


def test_a_frame_whose_depth_is_on_its_way_waits_for_it_rather_than_take_the_one_before():
    """Under load the detections of the frame at 1.00 s arrived before its depth frame: paired at once, the
    depth of 0.96 s was taken and the people message stamped 0.96 s with the boxes of 1.00 s."""
    assert pair_depth(1.00, [0.92, 0.96], 1.00, 0.05) == WAIT
    assert pair_depth(1.00, [0.92, 0.96, 1.00], 1.00, 0.05) == 2


def test_a_dropped_depth_frame_is_settled_by_the_next_and_the_newer_of_two_equally_near_is_taken():
    assert pair_depth(1.00, [0.96, 1.04], 1.04, 0.05) == 1
    assert pair_depth(1.00, [0.97, 1.04], 1.04, 0.05) == 0


def test_depth_that_lags_or_stopped_is_paired_with_what_is_near_once_newer_frames_came_or_none():
    # Colour frames 0.08 s newer came, no depth after 0.96: the 0.96 one is the nearest there will be.
    assert pair_depth(1.00, [0.92, 0.96], 1.08, 0.05) == 1
    assert pair_depth(1.00, [0.80, 0.90], 1.08, 0.05) is None
    assert pair_depth(1.00, [], 1.08, 0.05) is None
    assert pair_depth(1.00, [], 1.00, 0.05) == WAIT
