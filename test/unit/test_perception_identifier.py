"""HSV identification (Section 3.3), INIT learning of the range, and the gated target choice."""
import os

import cv2
import numpy as np
import pytest

from person_follower.perception.identifier import (Candidate, ColourIdentifier, ExpectedPosition, HsvRange,
                                                   HsvRangeLearner, TargetSelector, TorsoRoi,
                                                   controller_gates, learn_hsv_range)

RED_BGR = (30, 30, 200)
BLUE_BGR = (200, 60, 30)
WHITE_BGR = (240, 240, 240)
GREY_BGR = (128, 128, 128)
RED_RANGE = HsvRange((170, 120, 80), (8, 255, 255))   # wraps round hue 0
VTEST = '/usr/share/doc/opencv-doc/examples/data/vtest.avi'


def scene(*people):
    """A grey image with block people: (box, shirt colour)."""
    image = np.full((480, 640, 3), GREY_BGR, np.uint8)
    for (u0, v0, u1, v1), shirt in people:
        image[v0:v1 + 1, u0:u1 + 1] = (40, 40, 40)
        h = v1 - v0 + 1
        image[v0 + int(0.15 * h):v0 + int(0.5 * h), u0:u1 + 1] = shirt
    return image


def test_torso_roi_from_fractions_and_from_depth():
    roi = TorsoRoi(top=0.2, bottom=0.45, left=0.25, right=0.75, below_top_m=(0.35, 0.65))
    assert roi.of_box(100, 40, 199, 439) == (125, 120, 174, 219)
    # 2 m away with fy = 480 px: 240 px per metre -> rows 40 + 84 .. 40 + 156 - 1
    assert roi.of_box(100, 40, 199, 479, depth_m=2.0, fy_px=480.0) == (125, 124, 174, 195)
    # A head cut off by the image top: back to fractions.
    assert roi.of_box(100, 0, 199, 399, depth_m=2.0, fy_px=480.0) == (125, 80, 174, 179)
    with pytest.raises(ValueError):
        TorsoRoi(top=0.5, bottom=0.4)


def test_hsv_range_wraps_round_red_and_checks_bounds():
    hsv = cv2.cvtColor(np.array([[RED_BGR, BLUE_BGR, (40, 40, 200)]], np.uint8), cv2.COLOR_BGR2HSV)
    assert list(RED_RANGE.mask(hsv)[0]) == [255, 0, 255]
    with pytest.raises(ValueError):
        HsvRange((0, 0, 0), (180, 255, 255))


def test_colour_score_is_the_matching_fraction_of_the_torso():
    red_box, blue_box = (100, 60, 179, 459), (400, 60, 479, 459)
    image = scene((red_box, RED_BGR), (blue_box, BLUE_BGR))
    identifier = ColourIdentifier(RED_RANGE, TorsoRoi(top=0.2, bottom=0.45))
    red = identifier.match(image, red_box)
    assert red.score == pytest.approx(1.0)
    assert red.roi == (120, 140, 159, 239)
    assert red.blobs == [red.roi]
    assert identifier.match(image, blue_box).score == 0.0
    # ROI rows 140..239; the shirt ends at row 259 (0.5 of 400 px): move the ROI half below it.
    half = identifier.match(image, red_box, roi_px=(120, 210, 159, 309))
    assert half.score == pytest.approx(50 / 100)


def test_small_blobs_are_dropped_by_the_minimum_area():
    box = (100, 60, 179, 459)
    image = scene((box, BLUE_BGR))
    rng = np.random.default_rng(0)
    for _ in range(30):                              # red speckles in the ROI, 2x2 px each
        u, v = rng.integers(120, 158), rng.integers(140, 238)
        image[v:v + 2, u:u + 2] = RED_BGR
    image[150:170, 125:145] = RED_BGR                # one real red patch of 400 px
    identifier = ColourIdentifier(RED_RANGE, TorsoRoi(top=0.2, bottom=0.45), min_blob_area_fraction=0.05)
    match = identifier.match(image, box)
    assert len(match.blobs) == 1
    assert match.blobs[0][0] <= 125 and match.blobs[0][2] >= 144
    assert match.score == pytest.approx(400 / 4000, abs=0.03)
    keep_all = ColourIdentifier(RED_RANGE, TorsoRoi(top=0.2, bottom=0.45), min_blob_area_fraction=0.0)
    assert keep_all.match(image, box).score > match.score


def test_learned_range_separates_the_target_from_others():
    target, other = (100, 60, 179, 459), (400, 60, 479, 459)
    image = scene((target, RED_BGR), (other, BLUE_BGR))
    # Shading noise like a real shirt.
    noise = np.random.default_rng(1).normal(0, 8, image.shape)
    image = np.clip(image.astype(int) + noise, 0, 255).astype(np.uint8)
    learner = HsvRangeLearner(TorsoRoi(top=0.2, bottom=0.45))
    for _ in range(3):
        assert learner.add(image, target)
    learned = learner.result()
    assert learned.wraps   # red: the hue band crosses 0
    identifier = ColourIdentifier(learned, TorsoRoi(top=0.2, bottom=0.45))
    assert identifier.match(image, target).score > 0.9
    assert identifier.match(image, other).score < 0.05


def test_learned_range_of_a_white_shirt_is_achromatic():
    hues = np.random.default_rng(2).integers(0, 180, 500)
    pixels = np.column_stack([hues, np.full(500, 10), np.full(500, 235)])
    learned = learn_hsv_range(pixels, sv_margin=30)
    assert learned.lower == (0, 0, 205) and learned.upper == (179, 40, 255)


def test_hsv_identification_on_real_vtest_crops():
    """Learn the red-jacketed walker of vtest.avi frame 525; she is the best match in frame 550.

    Boxes (768x576 px) are the SSD's on those frames, written down: frame 550 holds her,
    a man in a red and navy jacket, and two people in black / grey.
    """
    assert os.path.isfile(VTEST), VTEST + ' missing: install opencv-doc (make setup)'
    capture = cv2.VideoCapture(VTEST)
    capture.set(cv2.CAP_PROP_POS_FRAMES, 525)
    ok, frame_525 = capture.read()
    capture.set(cv2.CAP_PROP_POS_FRAMES, 550)
    ok_550, frame_550 = capture.read()
    assert ok and ok_550
    roi = TorsoRoi(top=0.2, bottom=0.5, left=0.2, right=0.8)
    learner = HsvRangeLearner(roi)
    learner.add(frame_525, (201, 183, 246, 253))
    learned = learner.result()
    assert learned.wraps   # a red band across hue 0
    identifier = ColourIdentifier(learned, roi)
    her, red_navy, black, grey = [identifier.match(frame_550, box).score for box in
                                  ((115, 170, 154, 229), (164, 369, 226, 516), (227, 373, 293, 510),
                                   (598, 171, 639, 245))]
    assert her > 0.4
    assert her > red_navy + 0.2
    assert black < 0.05 and grey < 0.05


def candidates(*entries):
    return [Candidate(*e) for e in entries]


def test_best_colour_above_the_threshold_wins():
    selector = TargetSelector(score_threshold=0.3)
    assert selector.select(candidates((0, 0.2), (1, 0.6), (2, 0.5)), 0.0) == 1
    assert selector.select(candidates((0, 0.2), (1, 0.1)), 0.1) == -1


def test_same_coloured_person_far_from_the_expected_position_is_not_taken():
    selector = TargetSelector(score_threshold=0.3, gate_radius_m=0.7, max_target_speed_mps=1.5)
    assert selector.select(candidates((0, 0.9, (2.0, 0.0))), 0.0) == 0
    # 0.5 s later the target is gone; a same-coloured person stands 3 m away (gate 0.7 + 0.75 m).
    assert selector.select(candidates((5, 0.95, (5.0, 0.0))), 0.5) == -1
    # The target back 1 m from where it was is taken.
    assert selector.select(candidates((5, 0.95, (5.0, 0.0)), (7, 0.8, (3.0, 0.0))), 0.6) == 1


def test_extra_gates_and_the_gate_timeout():
    selector = TargetSelector(gate_radius_m=0.5, max_target_speed_mps=1.0, max_gate_radius_m=2.0,
                              gate_timeout_s=10.0)
    selector.select(candidates((0, 0.9, (0.0, 0.0))), 0.0)
    # 3 s unseen: the own gate (3.5 m) is dropped; the controller's predicted position gates instead.
    lpp = [ExpectedPosition((6.0, 0.0), 1.0)]
    assert selector.select(candidates((1, 0.9, (3.0, 0.0)), (2, 0.8, (6.2, 0.3))), 3.0, lpp) == 1
    selector.reset()
    selector.select(candidates((0, 0.9, (0.0, 0.0))), 0.0)
    # Unseen beyond the timeout: colour alone decides again.
    assert selector.select(candidates((1, 0.9, (3.0, 0.0)), (2, 0.8, (6.2, 0.3))), 11.0, lpp) == 0


def test_height_gate_after_learning_and_continuity_of_the_track():
    selector = TargetSelector(height_learning_frames=3, height_tolerance_m=0.1, gate_radius_m=5.0,
                              max_gate_radius_m=10.0)
    for k in range(3):
        selector.select(candidates((4, 0.8, (1.0, 0.0), 1.80 + 0.01 * k)), 0.1 * k)
    assert selector.target_height_m == pytest.approx(1.81)
    # A better-coloured but 20 cm shorter person is not the target.
    assert selector.select(candidates((9, 0.95, (1.2, 0.3), 1.60), (4, 0.7, (1.1, 0.0), 1.79)), 0.4) == 1
    # The current target keeps the flag against a slightly better colour score.
    assert selector.select(candidates((4, 0.7, (1.2, 0.0), 1.80), (8, 0.9, (1.5, 0.0), 1.82)), 0.5) == 0


def test_controller_gates_grow_round_the_lop_only():
    gates = controller_gates((5.7, 0.0), (5.7, 4.0), time_lost_s=2.0, radius_m=1.5, max_target_speed_mps=1.0)
    assert [(g.xy, g.radius_m) for g in gates] == [((5.7, 0.0), 3.5), ((5.7, 4.0), 1.5)]
    assert controller_gates(None, None, 1.0, 1.5, 1.0) == []
    selector = TargetSelector(score_threshold=0.3)
    # A same-coloured person 5 m from the LOP and 4 m from the LPP is not the target; one near the LPP is.
    assert selector.select(candidates((3, 0.9, (5.7, -5.0))), 10.0, gates) == -1
    assert selector.select(candidates((3, 0.9, (5.7, -5.0)), (4, 0.7, (5.9, 3.2))), 10.1, gates) == 1


def test_without_a_position_only_the_targets_own_track_passes_the_gates():
    selector = TargetSelector(score_threshold=0.3, gate_radius_m=0.7)
    assert selector.select(candidates((0, 0.9, (2.0, 0.0))), 0.0) == 0
    # Gates active: an unlocated same-coloured stranger is refused, the unlocated target track kept.
    assert selector.select(candidates((5, 0.95)), 0.1) == -1
    assert selector.select(candidates((5, 0.95), (0, 0.8)), 0.2) == 1
    # No gate yet (nobody identified so far): colour alone decides.
    assert TargetSelector().select(candidates((5, 0.95)), 0.0) == 0
