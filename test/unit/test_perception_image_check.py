"""person_follower.perception.image_check: which images the perception nodes skip, and why."""
import numpy as np

from person_follower.perception.image_check import COLOUR_ENCODINGS, DEPTH_ENCODINGS, depth_problem, image_problem


def test_a_good_frame_passes():
    assert image_problem(640, 480, 1920, 'bgr8', 640 * 480 * 3, COLOUR_ENCODINGS) == ''
    assert image_problem(640, 480, 1280, '16UC1', 640 * 480 * 2, DEPTH_ENCODINGS) == ''
    assert image_problem(640, 480, 2600, '32FC1', 480 * 2600, DEPTH_ENCODINGS) == ''    # padded rows


def test_malformed_frames_are_named():
    assert image_problem(640, 480, 1920, 'bgr8', 100, COLOUR_ENCODINGS) == 'truncated data: 100 bytes < 480 x 1920'
    assert image_problem(0, 0, 0, 'bgr8', 0, COLOUR_ENCODINGS) == 'empty 0x0 image'
    assert image_problem(640, 480, 1920, 'yuv422', 640 * 480 * 2, COLOUR_ENCODINGS).startswith("encoding 'yuv422'")
    assert image_problem(640, 480, 640, 'bgr8', 640 * 480 * 3, COLOUR_ENCODINGS) == \
        'row step 640 < 1920 bytes for 640 bgr8 pixels'
    assert image_problem(640, 480, 1920, 'bgr8', 640 * 480 * 3, DEPTH_ENCODINGS).startswith("encoding 'bgr8'")


def test_depth_without_one_usable_pixel():
    depth = np.full((480, 640), np.nan, np.float32)
    assert depth_problem(depth, 0.3, 8.0) == 'no depth pixel within [0.30, 8.00] m'
    assert depth_problem(np.full((4, 4), 1e30), 0.3, 8.0) != ''
    assert depth_problem(np.full((4, 4), -2.0), 0.3, 8.0) != ''
    depth[100:200, 100:200] = 2.5                   # a person, the rest without return: fine
    assert depth_problem(depth, 0.3, 8.0) == ''
    assert depth_problem(np.zeros((0, 0)), 0.3, 8.0) == 'empty depth image'
