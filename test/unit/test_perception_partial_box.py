"""A false detection on part of the target's body is not the target.

identity_fresh_lookalike_ahead episode 0 (seed 1, main 6be3401; 1 wrong-target frame, the only
one of appearance's 5 episodes): at 56.32 s the target stood at the destination 4.3 m from the
robot, its box (292, 208, 384, 432) with the feet in view. The detector missed it, and a false
detection fell on its body, (284, 224, 355, 400): the head cut off (height 1.59 m against the
model's 1.73, z 3.2, inside the 0.15 m hard limit) and the feet too (its bottom row 0.25 m above
the floor at the target's depth, inside the 0.3 m feet check). The tracker handed it the
target's id (IoU 0.51 with the last box), its depth and torso were the target's (position 0.12
m off), and as the continuing track (bonus 1.5) it was kept with P 0.80 (its appearance alone
0.47). The judge (IoU 0.50 with the target's truth box, under 0.5) counted a wrong-target frame,
and a controller given that box would take its area for the target's distance (eq. 9).
Replayed from the recorded frames (tools/record_identity_features.py on 6be3401's tree), the
selector of today chose it too. Fixed: where the box's bottom is in the image a person's feet are
on the floor; how far the box's bottom row is from it at the person's depth is a cue (``feet``,
its spread learned like the others'), so a box that ends above the feet is unusual for the target.

Here rendered: the target walks off from INIT to stand 4.5 m ahead (feet in view from 3.4 m), kept in
every frame with the feet cue; a box cut like the episode's is not taken. The recorded episode is
replayed in test_perception_identity_replay.py.
"""
import pytest

from person_follower.evaluation.closed_loop import load_config
from person_follower.perception.detector import Detection
from person_follower.perception.identification_config import identification_from_config

from rendered_frames import render, walking_target

DT_S = 1.0 / 15.0
FRAMES = 110


@pytest.fixture(scope='module')
def frames(tmp_path_factory):
    """(time, image, depth, truth box, camera -> map, intrinsics): the target stands 1.5 m ahead of the
    standing robot for 1.5 s (INIT), walks 3.5 m on at 1 m/s and stands 4.5 m ahead."""
    scenario = walking_target(tmp_path_factory.mktemp('stand'), 'stand', 4.0, 1.5)
    return [(t, image, depth, (truth[0].u_min, truth[0].v_min, truth[0].u_max, truth[0].v_max), camera, intrinsics)
            for t, image, depth, truth, camera, intrinsics in render(scenario, FRAMES, DT_S)]


def test_a_false_detection_on_the_targets_body_without_head_and_feet_is_not_the_target(frames):
    config = load_config('target_identifier')
    config.update(surface_to_axis_m=0.2)
    core = identification_from_config(config)[1]
    assert core.identity_model == 'appearance'
    standing = 0
    for t, image, depth, box, camera, intrinsics in frames:
        observations, target = core.process(image, depth, [Detection(*box, 0.9, 1)], intrinsics, camera, t)
        if t > 5.0:
            assert box[3] < image.shape[0] - 12                 # the feet in view
            assert target == 0, '%.2f s: %s %s' % (t, observations[0].rejected_because, observations[0].cue_z)
            standing += 1
    assert standing >= 20
    # The episode's false box: its top 0.12 m below the head's (inside the 0.15 m height limit), its bottom
    # 0.25 m above the floor (inside the 0.3 m feet check), 9 % of the width off the left, 31 % off the right.
    u0, v0, u1, v1 = box
    px_per_m = intrinsics.fy / observations[0].estimate.surface_depth_m
    width_px = u1 - u0 + 1
    partial = (u0 + round(0.09 * width_px), v0 + round(0.12 * px_per_m), u1 - round(0.31 * width_px),
               v1 - round(0.25 * px_per_m))
    t = frames[-1][0] + DT_S
    observations, target = core.process(image, depth, [Detection(*partial, 0.6, 1)], intrinsics, camera, t)
    partial_obs = observations[0]
    assert partial_obs.has_position and not partial_obs.depth_mismatch     # inside the feet check ...
    assert 0.1 < partial_obs.feet_height_m < core.max_feet_height_m          # ... but above the floor
    # Unusual for the target by its feet (here its legs region, cut by the box, is unusual too; in the
    # episode it held too few of the target's pixels to be described: the replay test is the one that
    # failed before the fix).
    assert partial_obs.cue_z['feet'] > 3.0
    assert target == -1, 'P %.2f %s' % (partial_obs.identity_probability, partial_obs.cue_z)
    # The whole box again in the next frame: the target, as before.
    observations, target = core.process(image, depth, [Detection(*box, 0.9, 1)], intrinsics, camera, t + DT_S)
    assert target == 0
