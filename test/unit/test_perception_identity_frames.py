"""The appearance descriptors of a recorded episode's own camera frames (identity scenarios).

identity_fresh_side_by_side seed 3 ep 4 (main c0c6804: 2513 wrong-target frames, failed). The target, lost
behind the look-alike at 8.76 s, comes back into view at 15.16 s walking north up the 14 m corridor, the
look-alike beside it at the corridor's left wall. The model's torso is the pure white of the shirt (every
INIT and tracking frame: Hellinger spread 0.02, floor 0.08); the look-alike matched it to 0.00, the target
only to 0.12-0.43 (torso z 1.5-5, brightness z up to 4.9): the look-alike was taken at 15.48 s. Not learned
from the look-alike (the model's torso at 15.40 s is INIT's to 0.000; every certain frame before the loss was
the target's), and the trousers, the one part that differs (navy 30/35/60 against 30/30/36), were never a
cue: below the image while following up close, 3 of the 32 frames a part needs. The cause is in the
target's own pixels: its torso ROI's upper corners lie beside the sloping shoulders on the corridor's far
end, beyond the depth camera's 8 m (no depth), and a pixel without depth was kept as the person's: 6-12 %
of the target's torso was grey-brown background (H 15, S 0.11, V 100). The look-alike's background, the
near wall, had a depth and was masked out.

The file holds the two frames' region of both people (image rows 190-479, columns 0-199; colour and depth
in mm, 0 = none), as the episode rendered them (dumped from the identifier's input, ident branch, session 11),
and the mean torso histogram of its INIT descriptors (tools/record_identity_features.py); the rest of the image is
blank (no depth), which changes nothing in these boxes. The features of the whole episode are replayed
through the selector in test_perception_identity_replay.py (the descriptors there are as recorded, before
this fix).
"""
import os

import numpy as np
import pytest

from person_follower.evaluation.closed_loop import load_config, load_sim_world, merge_overlay
from person_follower.perception.appearance import hellinger
from person_follower.perception.detector import Detection
from person_follower.perception.identification_config import identification_from_config
from person_follower.perception.position import CameraIntrinsics
from person_follower.simulation.camera import CameraModel

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'identity')
ROW0 = 190
# (time, [(box, is the target)]) as recorded (candidates with a box of their own depth; the false box at the
# right of 15.48 s, outside the stored region, left out).
FRAMES = [('15_40', [((0, 200, 50, 474), False), ((57, 198, 161, 456), True)]),
          ('15_48', [((0, 198, 85, 479), False), ((94, 204, 194, 449), True)])]


def frame(stored, key, width, height):
    image = np.zeros((height, width, 3), np.uint8)
    depth = np.full((height, width), np.nan, np.float32)
    part, mm = stored['image_' + key], stored['depth_mm_' + key]
    image[ROW0:ROW0 + part.shape[0], :part.shape[1]] = part
    depth[ROW0:ROW0 + mm.shape[0], :mm.shape[1]] = np.where(mm > 0, mm / 1000.0, np.nan)
    return image, depth


@pytest.fixture(scope='module')
def recorded():
    stored = np.load(os.path.join(DATA, 'fresh_side_by_side_seed3_ep4_frames.npz'))
    model = stored['init_torso']
    return stored, model / model.sum()


def test_a_pixel_without_depth_beside_the_targets_shoulders_is_not_its_torso(recorded):
    stored, model_torso = recorded
    cam = CameraModel()
    intrinsics = CameraIntrinsics(cam.fx, cam.fy, cam.cx, cam.cy, width=cam.width, height=cam.height)
    config = merge_overlay(load_config('target_identifier'), load_sim_world().get('target_identifier'))
    assert config['identity_model'] == 'appearance'
    core = identification_from_config(config)[1]
    assert model_torso[0] > 0.99                      # INIT learned the pure white shirt (the achromatic bin)
    for t, (key, people) in enumerate(FRAMES):
        image, depth = frame(stored, key, cam.width, cam.height)
        detections = [Detection(*box, 0.9, k + 1) for k, (box, _) in enumerate(people)]
        observations, _ = core.process(image, depth, detections, intrinsics, None, 15.0 + t)
        for obs, (box, is_target) in zip(observations, people):
            assert obs.estimate is not None, (key, box)                     # placed at its depth
            torso = obs.descriptor.torso
            assert torso is not None and obs.descriptor.depth_placed, (key, box)
            # Before: the target 0.204 (15.40 s) and 0.244 (15.48 s), the look-alike 0.000.
            who = 'target' if is_target else 'look-alike'
            assert hellinger(torso.histogram, model_torso) < 0.05, (key, who, torso.histogram[:3])
