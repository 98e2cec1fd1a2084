"""A box cut by the image's bottom edge is not a box whose depth is someone else's.

make demo (paper_two_corners as written, the SSD; the quiet run of session 13, its bag
results/demo/run.bag): in the first corridor the target walked 1.4-3.2 m ahead of the robot, its
feet below the image (the floor comes into this camera's view 3.4 m ahead), its truth box ending at
the image's last row (479). The SSD's box of it often ended short of that edge, 11-25 px above it.
The feet check took that bottom row for the feet: at the target's depth it lies 0.3-0.9 m above the
floor, so "the ROI saw someone else through the box": no position, not the target. 32 frames
between 3.36 and 5.56 s (and 6.56 s), runs of up to 0.5 s: two of the run's six losses in that
corridor (4.76 and 5.36 s) and three shorter gaps. And where the bottom row was just inside the 0.3 m
check (5.72 s, 6.08-6.20 s, 2.9-3.0 m ahead, 10-18 px short), its height above the floor went into
the feet cue: P 0.38-0.46, refused.

Fixed at the cause: a box ending within ``cut_slack_px`` of the image bottom is cut there when, at
the person's depth, the image's bottom row is above the floor (the feet cannot be in view): no feet
check, no feet cue. Where the floor is in view at the person's depth the check is as before.

Here rendered: the target of rendered_frames walks away from the standing robot after INIT; each frame
whose target distance is within 0.04 m of one of those recorded frames is given that frame's SSD box,
as its edges' offsets from the truth box (the recorded boxes below, truth and SSD, from the bag).
"""
import pytest

from person_follower.evaluation.closed_loop import load_config
from person_follower.perception.detector import Detection
from person_follower.perception.identification_config import identification_from_config

from rendered_frames import render, walking_target

DT_S = 1.0 / 25.0
FRAMES = 130
# (stamp s, truth box, SSD box, the target's distance m): make demo's bag, the frames the identifier gave the
# target no position (all but 6.08-6.20 s, located but refused by the feet cue).
RECORDED = [
    (3.36, (223, 145, 420, 479), (185, 139, 484, 468), 1.436),
    (3.40, (226, 147, 419, 479), (190, 142, 480, 462), 1.471),
    (3.44, (228, 149, 417, 479), (194, 145, 476, 457), 1.506),
    (3.68, (242, 154, 407, 479), (201, 131, 455, 468), 1.713),
    (3.72, (244, 156, 405, 479), (203, 133, 452, 464), 1.744),
    (3.80, (243, 164, 400, 479), (219, 179, 409, 429), 1.801),
    (4.00, (252, 169, 392, 479), (223, 158, 414, 468), 1.921),
    (4.04, (253, 170, 391, 479), (242, 179, 406, 466), 1.940),
    (4.12, (246, 171, 402, 479), (249, 191, 401, 455), 1.978),
    (4.48, (247, 171, 392, 479), (234, 168, 411, 469), 2.137),
    (4.56, (256, 177, 386, 479), (237, 175, 408, 466), 2.177),
    (4.64, (257, 178, 385, 479), (239, 177, 406, 462), 2.214),
    (4.88, (262, 178, 383, 479), (245, 171, 386, 468), 2.327),
    (4.96, (264, 179, 382, 479), (249, 187, 385, 469), 2.382),
    (5.00, (263, 184, 379, 479), (250, 189, 384, 467), 2.413),
    (5.08, (264, 185, 378, 479), (253, 178, 400, 468), 2.479),
    (5.16, (269, 187, 374, 479), (253, 178, 398, 465), 2.542),
    (5.20, (269, 187, 373, 479), (254, 179, 397, 462), 2.571),
    (5.28, (270, 188, 372, 479), (258, 189, 389, 461), 2.628),
    (5.32, (265, 189, 380, 479), (269, 200, 392, 454), 2.654),
    (5.40, (265, 190, 379, 479), (263, 201, 385, 465), 2.701),
    (5.48, (264, 187, 377, 479), (266, 204, 386, 464), 2.746),
    (5.56, (264, 188, 376, 479), (266, 204, 384, 460), 2.788),
    (6.08, (274, 192, 367, 479), (254, 199, 365, 464), 3.001),
    (6.16, (274, 192, 367, 479), (254, 199, 365, 462), 3.033),
]


@pytest.fixture(scope='module')
def frames(tmp_path_factory):
    """(time, image, depth, truth box, distance, camera -> map, intrinsics): the target stands 1.5 m ahead of
    the standing robot for 1.0 s (INIT), then walks away at 1 m/s."""
    scenario = walking_target(tmp_path_factory.mktemp('cut'), 'cut', 4.5, 1.0)
    out = []
    for t, image, depth, truth, camera, intrinsics in render(scenario, FRAMES, DT_S):
        box = truth[0]
        out.append((t, image, depth, (box.u_min, box.v_min, box.u_max, box.v_max), box.distance_m, camera,
                    intrinsics))
    return out


def ssd_like(box, distance_m):
    """The truth box moved edge by edge like the SSD's box of the recorded frame at this distance, or None."""
    nearest = min(RECORDED, key=lambda r: abs(r[3] - distance_m))
    if abs(nearest[3] - distance_m) > 0.04:
        return None, None
    _, truth, ssd, _ = nearest
    return tuple(b + s - r for b, s, r in zip(box, ssd, truth)), nearest


def run(frames, **overrides):
    config = load_config('target_identifier')
    config.update(surface_to_axis_m=0.2, **overrides)
    core = identification_from_config(config)[1]
    out = []
    for t, image, depth, box, distance_m, camera, intrinsics in frames:
        cut = box[3] == image.shape[0] - 1 and not core.learning      # INIT on the truth boxes
        given, recorded = ssd_like(box, distance_m) if cut else (None, None)
        observations, target = core.process(image, depth, [Detection(*(given or box), 0.8, 1)], intrinsics,
                                            camera, t)
        if given is not None:
            out.append((t, recorded, observations[0], target))
    return core, out


def test_the_ssds_box_of_a_target_cut_by_the_image_bottom_is_located_and_chosen(frames):
    core, given = run(frames)
    assert core.identity_model == 'appearance' and core.cut_slack_px == 30
    assert len({r[0] for _, r, _, _ in given}) >= 20             # most recorded frames are met
    for t, recorded, obs, target in given:
        short_px = 479 - recorded[2][3]
        if short_px > core.cut_slack_px:
            # 3.80 s: the SSD's box 50 px short and 15 px low at the top (a box on part of the body): still refused.
            assert obs.depth_mismatch, (t, recorded)
            continue
        assert obs.has_position and not obs.depth_mismatch, (t, recorded, obs.feet_height_m)
        assert obs.feet_height_m != obs.feet_height_m       # NaN: cut, no feet cue
        assert target == 0, '%.2f s (recorded %.2f s): %s %s P %.2f' % (
            t, recorded[0], obs.rejected_because, obs.cue_z, obs.identity_probability)


def test_before_the_fix_the_cut_boxes_had_no_position(frames):
    """cut_slack_px 0 is the code before: the feet check on every box ending more than feet_margin_px above the edge."""
    _, given = run(frames, cut_slack_px=0)
    refused = [(round(t, 2), recorded[0]) for t, recorded, obs, target in given if target != 0]
    no_position = [(round(t, 2), recorded[0]) for t, recorded, obs, _ in given if obs.depth_mismatch]
    assert len(no_position) >= 15 and set(no_position) <= set(refused)


def test_where_the_floor_is_in_view_a_box_near_the_image_bottom_is_still_checked(frames):
    """The target 3.5-3.9 m ahead, its feet in view 10-30 px above the image's bottom: with its own depth the box
    is located (feet on the floor); given a farther surface's depth (5.5 m, someone behind seen through the box)
    its bottom row is far below the floor there, and at 5.5 m the floor is in view: the feet check applies as
    before. (With a nearer surface's depth, under 3.4 m, the image's bottom row is above the floor there and such a
    box counts as cut: the check is weaker for these boxes, the pixel ownership still gives a nearer person's pixels
    to them.)"""
    config = load_config('target_identifier')
    config.update(surface_to_axis_m=0.2)
    core = identification_from_config(config)[1]
    last = image_bottom = None
    checked = 0
    for t, image, depth, box, distance_m, camera, intrinsics in frames:
        image_bottom = image.shape[0] - 1
        observations, target = core.process(image, depth, [Detection(*box, 0.8, 1)], intrinsics, camera, t)
        if image_bottom - core.cut_slack_px <= box[3] < image_bottom - core.estimator.feet_margin_px:
            assert observations[0].has_position and abs(observations[0].feet_height_m) < 0.1
            last = (t, image, depth, box, camera, intrinsics)
            checked += 1
    assert checked >= 3
    t, image, depth, box, camera, intrinsics = last
    far = depth.copy()
    far[box[1]:box[3] + 1, box[0]:box[2] + 1] = 5.5
    observations, target = core.process(image, far, [Detection(*box, 0.8, 1)], intrinsics, camera, frames[-1][0] + 1.0)
    assert observations[0].depth_mismatch and target == -1
