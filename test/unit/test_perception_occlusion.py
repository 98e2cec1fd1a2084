"""The LPP flicker of paper_distractors, reproduced from rendered frames, and its cause fixed.

Right after a re-identification in LPP the robot stands in the corridor looking north;
the target walks north past the corridor bystander (blue shirt, 6.2, 8.0), 1.1-1.4 m
in front of him. The frames are rendered by the simulator (blocks people, as when the flicker was
seen; the fix is also checked on today's photo-real people), the
detections are the simulator's boxes, the bystander's listed first (the simulator
shuffles them). Cause: the bystander's box, half covered by the target, had its torso
ROI filled by the target's pixels: their depth gave him the target's position and a
height within 0.15 m of the target's (the feet check cannot tell 1.1 m of depth at
5 m), and their white shirt a colour score of 1.0. With no continuing track (a
re-identification) two candidates tied, and the first listed won. The fix: people are
handled nearest first and each claims the pixels its depth explains (PixelOwnership),
so the bystander is scored on his own pixels.
"""
import math

import numpy as np
import pytest

from person_follower.evaluation.closed_loop import load_config
from person_follower.geometry import iou
from person_follower.perception.detector import Detection
from person_follower.perception.identification_config import identification_from_config
from person_follower.perception.identifier import Candidate, ExpectedPosition, TargetSelector
from person_follower.perception.pipeline import front_to_back
from person_follower.perception.position import CameraIntrinsics, optical_frame_in_map, transform_points
from person_follower.simulation.world import SimulationConfig, SimulationWorld

from test_truth_boundary import MAP

ROBOT = (5.7, 2.0, 90.0)                      # in the corridor after the first corner, looking north
BYSTANDER = (6.2, 8.0)
TARGET_Y = [6.8 + 0.05 * k for k in range(6)]  # the target walking north at x = 5.9, 1.2-0.95 m before him
# The controller's gates in LPP: round the LOP at the corner (radius grown with 5 s lost) and the LPP.
LPP_GATES = (ExpectedPosition((5.7, 0.7), 1.5 + 1.5 * 5.0), ExpectedPosition((5.8, 14.9), 1.5))


def scene(tmp_path, target_y, person_model='blocks'):
    path = tmp_path / ('corridor_%.2f.yaml' % target_y)
    path.write_text(
        'name: lpp_flicker\nmap: %s\nduration_s: 1.0\nrobot:\n  start: [%.2f, %.2f, %.1f]\ntarget: target\n'
        'people:\n'
        '  - id: target\n    path: [[5.9, %.3f]]\n    shirt_rgb: [245, 245, 245]\n    trouser_rgb: [30, 35, 60]\n'
        '  - id: corridor_bystander\n    path: [[%.1f, %.1f]]\n    shirt_rgb: [40, 90, 200]\n'
        '    trouser_rgb: [90, 70, 50]\n' % ((MAP,) + ROBOT + (target_y,) + BYSTANDER))
    from person_follower.simulation.scenario import load_scenario
    world = SimulationWorld(load_scenario(str(path)), config=SimulationConfig(person_model=person_model))
    image, depth, truth = world.render_camera()
    (x, y), yaw = world.camera_pose()
    camera = optical_frame_in_map((x, y), world.camera.height_m, yaw)
    cam = world.camera
    intrinsics = CameraIntrinsics(cam.fx, cam.fy, cam.cx, cam.cy, width=cam.width, height=cam.height)
    boxes = {b.person_id: (b.u_min, b.v_min, b.u_max, b.v_max) for b in truth}
    return image, depth, boxes, camera, intrinsics


def hsv_core():
    config = load_config('target_identifier')
    config.update(surface_to_axis_m=0.2, identity_model='hsv')
    return identification_from_config(config)[1]


@pytest.fixture(scope='module')
def frames(tmp_path_factory):
    """The frames as recorded when the flicker was seen (the simulator's people were blocks then)."""
    tmp_path = tmp_path_factory.mktemp('corridor')
    return [scene(tmp_path, y) for y in TARGET_Y]


@pytest.fixture(scope='module')
def sprite_frames(tmp_path_factory):
    """The same scene with today's photo-real people."""
    tmp_path = tmp_path_factory.mktemp('corridor_sprites')
    return [scene(tmp_path, y, 'sprites') for y in TARGET_Y]


def test_the_bystanders_box_took_the_targets_depth_and_shirt_before_the_fix(frames):
    """The old per-box scoring (raw depth, own depth band only) on the recorded frames."""
    core = hsv_core()
    borrowed = 0
    for (image, depth, boxes, camera, intrinsics), target_y in zip(frames, TARGET_Y):
        assert set(boxes) == {'target', 'corridor_bystander'}
        box = boxes['corridor_bystander']
        assert iou(box, boxes['target']) > 0.0                      # the target in front of him
        estimate = core.estimator.estimate(depth, box, intrinsics)
        point, top = transform_points(np.array([estimate.point, estimate.top_point]), *camera)
        colour = core.identifier.match(image, box, estimate.roi, core.estimator.person_mask(depth, estimate))
        if (math.dist(point[:2], (5.9, target_y)) < 0.3 and colour.score == pytest.approx(1.0)
                and abs(top[2] - 1.75) <= 0.15):
            borrowed += 1
    assert borrowed >= 2


def test_old_choice_flagged_the_bystander_on_a_re_identification(frames):
    """Two eligible white candidates at the target's place, no continuing track: the first listed won."""
    core = hsv_core()
    flagged = 0
    for (image, depth, boxes, camera, intrinsics), target_y in zip(frames, TARGET_Y):
        candidates = []
        for name in ('corridor_bystander', 'target'):
            estimate = core.estimator.estimate(depth, boxes[name], intrinsics)
            point, top = transform_points(np.array([estimate.point, estimate.top_point]), *camera)
            colour = core.identifier.match(image, boxes[name], estimate.roi,
                                           core.estimator.person_mask(depth, estimate))
            candidates.append(Candidate(len(candidates) + 20, colour.score, tuple(point[:2]), float(top[2])))
        selector = TargetSelector()
        selector.set_target_height(1.75)
        flagged += selector.select(candidates, 0.0, LPP_GATES) == 0
    assert flagged >= 2


@pytest.mark.parametrize('people', ['frames', 'sprite_frames'])
@pytest.mark.parametrize('identity_model', ['hsv', 'appearance'])
def test_with_pixel_ownership_the_bystander_is_scored_on_his_own_pixels_and_never_flagged(
        request, people, identity_model):
    frames = request.getfixturevalue(people)
    for image, depth, boxes, camera, intrinsics in frames:
        config = load_config('target_identifier')
        config.update(surface_to_axis_m=0.2, identity_model=identity_model)
        core = identification_from_config(config)[1]
        # A re-identification: nothing known but the target's look (INIT elsewhere) and height.
        if identity_model == 'hsv':
            core.selector.set_target_height(1.75)
        else:
            init_image, init_depth, init_boxes, init_camera, init_intrinsics = frames[0]
            from person_follower.perception.appearance import Descriptor
            target = core.process(init_image, init_depth, [Detection(*init_boxes['target'], 0.9, 1)],
                                  init_intrinsics, init_camera, 0.0)[0][0]
            core.selector.model.learn([Descriptor(target.descriptor.torso, target.descriptor.legs, 1.75)])
            core.selector.reset_tracks()
        detections = [Detection(*boxes['corridor_bystander'], 0.9, 21), Detection(*boxes['target'], 0.9, 22)]
        people, index = core.process(image, depth, detections, intrinsics, camera, 10.0, LPP_GATES)
        bystander = people[0]
        assert index != 0
        assert bystander.colour.score < 0.3
        if bystander.position_map is not None:                     # his own depth: where he stands
            assert math.dist(bystander.position_map[:2], BYSTANDER) < 0.35


def test_front_to_back_orders_by_feet_then_cut_boxes_by_depth():
    near_cut = Detection(100, 50, 300, 479, 0.9)
    far_cut = Detection(320, 120, 420, 479, 0.9)
    feet_seen = Detection(400, 200, 440, 380, 0.9)
    behind = Detection(380, 210, 420, 300, 0.9)      # lower body hidden: ends higher
    order = front_to_back([behind, feet_seen, far_cut, near_cut], 480, 10, [4.0, 5.0, 3.0, 1.5])
    assert order == [3, 2, 1, 0]


# identity_fresh_side_by_side ep 1 (seed 1, 7.8-8.4 s), by hand: a look-alike 2.6 m away covers most of
# the target 0.3 m behind it; the wall behind both is at 4.3 m. Boxes cut by the image bottom (no feet check).
K = CameraIntrinsics(554.26, 554.26, 320.0, 240.0, width=640, height=480)
WALL_M, OCCLUDER_M, TARGET_M = 4.3, 2.6, 2.9


def covered_scene(target_cols):
    """Depth: the wall; the target's visible side, ``target_cols`` (rows 190-479); the occluder in front,
    its head and neck (columns 295-325, rows 200-259) then its body (262-345, 0.15 m deeper at its
    outline, like a body's sides). Boxes as the detector gives them: the occluder's (260-380) is wider
    than its torso, over the target's visible side; the target's (280-390)."""
    depth = np.full((480, 640), WALL_M, np.float32)
    depth[190:, target_cols[0]:target_cols[1] + 1] = TARGET_M
    depth[200:260, 295:326] = OCCLUDER_M
    cols = np.arange(262, 346)
    depth[260:, 262:346] = OCCLUDER_M + 0.15 * ((cols - 303.5) / 41.5) ** 2
    return depth, (260, 200, 380, 479), (280, 190, 390, 479)


def occluded_estimate(depth, occluder, target, claim_behind_m):
    from person_follower.perception.pipeline import PixelOwnership
    estimator = hsv_core().estimator
    pixels = PixelOwnership(depth, estimator.depth_band_m, claim_behind_m)
    front = estimator.estimate(depth, occluder, K)
    pixels.claim(occluder, front.surface_depth_m, [target])
    return front, estimator.estimate(pixels.free_depth, target, K), estimator, pixels


def test_a_person_right_behind_an_occluder_keeps_their_own_depth():
    """Claimed over the whole depth band (0.4 m behind the occluder's surface) the target's own pixels,
    0.3 m behind, were the occluder's and the wall past the target's side gave its depth; a body is no
    deeper than claim_behind_m (0.25 m), and the target keeps its pixels."""
    depth, occluder, target = covered_scene((346, 372))
    front, before, _, _ = occluded_estimate(depth, occluder, target, None)
    assert front.surface_depth_m == pytest.approx(OCCLUDER_M, abs=0.05)
    assert before.surface_depth_m == pytest.approx(WALL_M)
    _, after, _, _ = occluded_estimate(depth, occluder, target, 0.25)
    assert after.surface_depth_m == pytest.approx(TARGET_M)


def test_a_covered_box_that_shows_only_the_wall_gets_no_position():
    """The target's visible sliver too narrow for its depth: what is left of its box is the wall, and the
    wall goes on past the box's sides (is_background), so the box gets no position, not the wall's;
    a person behind the occluder, at their own depth, keeps theirs (the wall past their sides is farther)."""
    depth, occluder, target = covered_scene((346, 350))
    _, estimate, estimator, pixels = occluded_estimate(depth, occluder, target, 0.25)
    assert estimate.surface_depth_m == pytest.approx(WALL_M)
    assert pixels.covers(estimate.roi)
    assert estimator.is_background(pixels.free_depth, target, estimate)
    depth, occluder, target = covered_scene((346, 390))
    _, estimate, estimator, pixels = occluded_estimate(depth, occluder, target, 0.25)
    assert estimate.surface_depth_m == pytest.approx(TARGET_M)
    assert not estimator.is_background(pixels.free_depth, target, estimate)

    core = hsv_core()
    camera = optical_frame_in_map((0.0, 0.0), 1.47, 0.0)
    image = np.zeros((480, 640, 3), np.uint8)
    for cols, located in (((346, 350), False), ((346, 390), True)):
        core.newest_time_s = None
        depth, occluder, target = covered_scene(cols)
        detections = [Detection(*target, 0.9, track_id=1), Detection(*occluder, 0.9, track_id=2)]
        observations, _ = core.process(image, depth, detections, K, camera, 1.0)
        assert observations[1].has_position
        assert observations[0].has_position == located
        if located:
            assert observations[0].estimate.surface_depth_m == pytest.approx(TARGET_M)
