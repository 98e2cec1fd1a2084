"""Near people are drawn sharp: library sprites (64-131 px tall) enlarged 5-8x for a person 1-1.5 m
ahead are first enlarged by Lanczos, then warped bilinearly by the rest (simulation/camera.py).

The cause this pins (session 7): `make demo` with the SSD never left INIT, because its target,
standing 1.4 m ahead in the white shirt of paper_two_corners, was drawn by one bilinear warp at
about 5x into a smooth blob that the SSD scored 0.22 (threshold 0.5). Needs `make setup` (the
sprite library and the SSD model).
"""
import math
import os

import cv2
import numpy as np

from person_follower.geometry import match_detections
from person_follower.perception.detector_config import build_ssd_from_config
from person_follower.simulation.camera import prescale_factor, prescaled, sprite_warp
from person_follower.simulation.scenario import load_scenario
from person_follower.simulation.world import SimulationWorld

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIO = os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml')


def corners(box):
    return (box.u_min, box.v_min, box.u_max, box.v_max)


def test_the_prescale_is_the_largest_power_of_root_two_not_above_the_scale_from_4_5x():
    assert prescale_factor(1.0) == 1.0
    assert prescale_factor(4.49) == 1.0
    assert math.isclose(prescale_factor(4.5), 4.0)
    assert math.isclose(prescale_factor(5.6), 4.0)
    assert math.isclose(prescale_factor(5.7), 4.0 * math.sqrt(2.0))
    assert math.isclose(prescale_factor(8.0), 8.0)


def test_the_warp_of_an_enlarged_sprite_puts_its_edges_where_the_direct_warp_does():
    # A 10 x 6 sprite opaque in columns 0-2 and in rows 6-9, drawn at 5x with an offset (3, 1): the
    # column's right edge (x = 2.5) falls at u = 3 + 5 * 2.5 = 15.5 and the row's top edge (y = 5.5) at
    # v = 1 + 5 * 5.5 = 28.5, with or without the Lanczos enlargement by 4 (and its bilinear rest, 1.25).
    sprite = np.zeros((10, 6), np.uint8)
    sprite[:, :3] = 255
    sprite[6:, :] = 255
    for factor in (1.0, 4.0):
        big = prescaled(sprite, factor)
        m = sprite_warp(5.0, 5.0, 3.0, 1.0, sprite.shape, big.shape)
        drawn = cv2.warpAffine(big, m, (40, 60), flags=cv2.INTER_LINEAR)
        assert np.flatnonzero(drawn[10] >= 128).max() == 15, factor      # row 10: above the opaque rows
        assert np.flatnonzero(drawn[:, 25] >= 128).min() == 29, factor   # column 25: right of the opaque ones


def test_the_demo_target_standing_near_in_a_white_shirt_is_found_by_the_ssd():
    # The first frame of `make demo`: the target 1.4 m ahead, cut by the image bottom (visible 0.64),
    # white shirt: the SSD of config/person_detector.yaml (ssd_score_threshold) must find it.
    world = SimulationWorld(load_scenario(SCENARIO))
    image, _, truth = world.render_camera()
    target = [box for box in truth if box.is_target]
    assert len(target) == 1 and target[0].v_max == world.camera.height - 1 and target[0].visible_fraction < 0.7
    detector = build_ssd_from_config()
    found, false_positives = match_detections([(d.confidence, corners(d)) for d in detector.detect(image)],
                                              [corners(target[0])], 0.5)
    assert list(found) == [True] and false_positives == 0
