"""Back-projection (eq. 1-2), the robust depth of a box, eq. 3 against the full transform, the pipeline."""
import math

import numpy as np
import pytest

from person_follower.perception.detector import Detection
from person_follower.perception.identifier import (ColourIdentifier, HsvRange, HsvRangeLearner,
                                                   TargetSelector, TorsoRoi)
from person_follower.perception.pipeline import InitSettings, TargetIdentification, draw_debug
from person_follower.perception.position import (CameraIntrinsics, DepthPositionEstimator, back_project, median,
                                                 bearing_rad, camera_distance, depth_to_metres,
                                                 matrix_quaternion,
                                                 optical_frame_in_map, paper_bearing_rad, paper_map_position,
                                                 project, quaternion_matrix, transform_points)

# The simulated Astra: 640x480, 60 deg horizontal field of view -> fx = 320 / tan(30 deg).
FX = 320.0 / math.tan(math.radians(30.0))
ASTRA = CameraIntrinsics(FX, FX, 320.0, 240.0, width=640, height=480)


def test_back_projection_by_hand():
    # (X, Y, Z) = (0.5, -0.2, 2.0): u = fx * 0.25 + 320, v = fx * -0.1 + 240.
    u, v = 320.0 + FX * 0.25, 240.0 - FX * 0.1
    assert u == pytest.approx(458.564, abs=1e-3) and v == pytest.approx(184.574, abs=1e-3)
    point = back_project(u, v, 2.0, ASTRA)
    assert point == pytest.approx([0.5, -0.2, 2.0])
    assert project(point, ASTRA) == pytest.approx([u, v])
    assert camera_distance(point) == pytest.approx(math.sqrt(0.25 + 0.04 + 4.0))   # eq. 2
    assert bearing_rad(point) == pytest.approx(-math.atan2(0.5, 2.0))              # right of the axis


def test_back_projection_with_skew_inverts_eq_1():
    camera = CameraIntrinsics(500.0, 480.0, 300.0, 200.0, skew=12.0)
    points = np.array([[0.3, 0.4, 1.5], [-1.0, 0.2, 4.0]])
    uv = project(points, camera)
    assert back_project(uv[:, 0], uv[:, 1], points[:, 2], camera) == pytest.approx(points)
    k = [500, 12, 300, 0, 480, 200, 0, 0, 1]
    assert CameraIntrinsics.from_k(k) == CameraIntrinsics(500, 480, 300, 200, 12)
    with pytest.raises(ValueError):
        CameraIntrinsics.from_k([0] * 9)


def test_depth_encodings():
    mm = np.array([[0, 1500], [65535, 800]], np.uint16)
    metres = depth_to_metres(mm, '16UC1')
    assert np.isnan(metres[0, 0])
    assert metres[0, 1] == pytest.approx(1.5) and metres[1, 1] == pytest.approx(0.8)
    floats = depth_to_metres(np.array([[np.nan, 0.0, -1.0, 2.5]], np.float32), '32FC1')
    assert np.isnan(floats[0, :3]).all() and floats[0, 3] == pytest.approx(2.5)
    with pytest.raises(ValueError):
        depth_to_metres(mm, 'rgb8')


def person_depth(box, surface_m, background_m=6.0, holes=0.0, intruder_fraction=0.0, seed=0):
    """A depth image: a flat person surface inside ``box`` in front of a wall, with NaN/0 holes."""
    depth = np.full((480, 640), background_m, np.float32)
    u0, v0, u1, v1 = box
    depth[v0:v1 + 1, u0:u1 + 1] = surface_m
    rng = np.random.default_rng(seed)
    if holes:
        mask = rng.random(depth.shape) < holes
        depth[mask & (rng.random(depth.shape) < 0.5)] = np.nan
        depth[mask & ~np.isnan(depth)] = 0.0
    if intruder_fraction:   # the wall seen past the arm on the right of the ROI
        width = u1 - u0 + 1
        depth[v0:v1 + 1, u1 + 1 - int(intruder_fraction * width):u1 + 1] = background_m
    return depth


@pytest.mark.parametrize('method', ['median', 'pcl'])
def test_robust_depth_ignores_holes_and_background(method):
    box = (290, 90, 349, 479)   # a person centred, cut by the image bottom
    depth = person_depth(box, 2.0, holes=0.3, intruder_fraction=0.3)
    estimator = DepthPositionEstimator(method=method, surface_to_axis_m=0.0)
    estimate = estimator.estimate(depth, box, ASTRA)
    assert estimate is not None
    assert estimate.point[2] == pytest.approx(2.0, abs=0.01)
    assert estimate.point[0] == pytest.approx(0.0, abs=0.05)   # centre of the torso columns
    # The torso rows, 0.35..0.65 m below the head top at 2 m: v = 90 + fx * [0.175, 0.325].
    assert estimate.roi[1] == pytest.approx(90 + FX * 0.175, abs=1.5)
    assert estimate.roi[3] == pytest.approx(90 + FX * 0.325, abs=1.5)


def test_surface_to_axis_offset_and_height_from_the_box_top():
    # A 1.75 m person whose axis is 3 m ahead, camera 1.47 m high: the head top at v = cy - fx * 0.28 / 3.
    top_v = int(round(240 - FX * 0.28 / 3.0))
    box = (300, top_v, 339, 479)
    depth = person_depth(box, 2.8)
    estimate = DepthPositionEstimator(surface_to_axis_m=0.2).estimate(depth, box, ASTRA)
    assert estimate.point[2] == pytest.approx(3.0, abs=0.01)
    translation, quaternion = optical_frame_in_map((0.0, 0.0), 1.47, 0.0)
    top_in_map = transform_points(estimate.top_point[None, :], translation, quaternion)[0]
    assert top_in_map[2] == pytest.approx(1.75, abs=0.01)


def test_no_position_without_enough_valid_depth():
    box = (290, 90, 349, 479)
    depth = np.full((480, 640), np.nan, np.float32)
    assert DepthPositionEstimator().estimate(depth, box, ASTRA) is None
    too_far = np.full((480, 640), 9.0, np.float32)
    assert DepthPositionEstimator(max_depth_m=8.0).estimate(too_far, box, ASTRA) is None


def test_quaternions_round_trip_and_the_optical_frame_axes():
    yaw = 0.7
    q = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    assert quaternion_matrix(*q) == pytest.approx(np.array([[math.cos(yaw), -math.sin(yaw), 0],
                                                            [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]]))
    assert matrix_quaternion(quaternion_matrix(*q)) == pytest.approx(q)
    translation, quaternion = optical_frame_in_map((1.0, 2.0), 1.47, math.pi / 2)
    # Optical z (forward) is map +y when the camera looks along +y; optical x (right) is map +x.
    assert transform_points([[0, 0, 1.0], [1.0, 0, 0]], translation, quaternion) == pytest.approx(
        np.array([[1.0, 3.0, 1.47], [2.0, 2.0, 1.47]]))


def test_eq_3_matches_the_transform_at_camera_height():
    """The paper's 2D form agrees with the full transform for a point at camera height."""
    assert math.degrees(paper_bearing_rad(0)) == pytest.approx(30.0)
    assert math.degrees(paper_bearing_rad(320)) == pytest.approx(0.0)
    assert math.degrees(paper_bearing_rad(100)) == pytest.approx(-0.09375 * 100 + 30)
    robot = (2.0, -1.0, 0.4)
    point = np.array([-0.6, 0.0, 2.5])   # 0.6 m left of the axis, at camera height
    translation, quaternion = optical_frame_in_map(robot[:2], 1.47, robot[2])
    exact = transform_points(point[None, :], translation, quaternion)[0]
    x, y = paper_map_position(camera_distance(point), bearing_rad(point), robot)
    assert (x, y) == pytest.approx((exact[0], exact[1]))


def test_pipeline_flags_the_white_shirt_and_locates_everyone_in_map():
    image = np.full((480, 640, 3), 90, np.uint8)
    target_box, other_box = (280, 60, 359, 479), (460, 120, 509, 479)
    image[150:330, 280:360] = (240, 240, 240)       # white shirt
    image[170:300, 460:510] = (30, 30, 200)         # red shirt
    depth = np.full((480, 640), 6.0, np.float32)
    depth[60:480, 280:360] = 1.8
    depth[120:480, 460:510] = 3.0
    depth[120:480, 470:475] = np.nan
    roi = TorsoRoi()
    core = TargetIdentification(ColourIdentifier(HsvRange((0, 0, 170), (179, 50, 255)), roi),
                                DepthPositionEstimator(roi, surface_to_axis_m=0.2), TargetSelector(),
                                identity_model='hsv')
    detections = [Detection(*target_box, 0.9, 0), Detection(*other_box, 0.8, 1)]
    camera = optical_frame_in_map((0.0, 0.0), 1.47, 0.0)
    observations, target = core.process(image, depth, detections, ASTRA, camera, 0.0)
    assert target == 0 and observations[0].is_target and not observations[1].is_target
    assert observations[0].colour.score > 0.9 and observations[1].colour.score == 0.0
    assert observations[0].position_map[:2] == pytest.approx([2.0, 0.0], abs=0.02)
    # The red person: depth Z = 3.0 m about 165 px right of the centre (X = 0.9 m, map -y), plus
    # the 0.2 m surface-to-axis offset along that ray (its forward part: 0.2 * Z / |(X, Z)|).
    lateral_m = 165 * 3.0 / FX
    ray_m = math.hypot(3.0, lateral_m)
    assert observations[1].position_map[0] == pytest.approx(3.0 + 0.2 * 3.0 / ray_m, abs=0.02)
    assert observations[1].position_map[1] == pytest.approx(-lateral_m * (1 + 0.2 / ray_m), abs=0.03)
    debug = draw_debug(image, observations)
    assert tuple(debug[60, 300]) == (0, 200, 0)     # green target box edge
    assert tuple(debug[120, 480]) == (0, 0, 230)    # red box edge of the other
    # Without depth the people are kept, without positions.
    no_depth = np.full((480, 640), np.nan, np.float32)
    observations, _ = core.process(image, no_depth, detections, ASTRA, camera, 0.1)
    assert len(observations) == 2 and not any(o.has_position for o in observations)


def test_init_learns_the_range_from_the_centred_near_person():
    image = np.full((480, 640, 3), 90, np.uint8)
    near, far = (280, 40, 359, 479), (500, 150, 539, 479)
    image[160:330, 280:360] = (200, 60, 30)         # blue shirt, the person to follow
    image[190:280, 500:540] = (30, 30, 200)         # red shirt, farther and off-centre
    depth = np.full((480, 640), 6.0, np.float32)
    depth[40:480, 280:360] = 1.5
    depth[150:480, 500:540] = 3.5
    roi = TorsoRoi()
    core = TargetIdentification(ColourIdentifier(None, roi), DepthPositionEstimator(roi), TargetSelector(),
                                learner=HsvRangeLearner(roi), init=InitSettings(frames=3), identity_model='hsv')
    detections = [Detection(*near, 0.9, 0), Detection(*far, 0.9, 1)]
    camera = optical_frame_in_map((0.0, 0.0), 1.47, 0.0)
    for k in range(3):
        assert core.learning
        assert core.process(image, depth, detections, ASTRA, camera, 0.1 * k)[1] == -1
    assert not core.learning
    assert 100 <= core.identifier.hsv_range.lower[0] <= core.identifier.hsv_range.upper[0] <= 130
    assert core.selector.target_height_m is not None
    assert core.process(image, depth, detections, ASTRA, camera, 0.5)[1] == 0


def test_a_box_whose_feet_are_off_the_floor_at_the_measured_depth_is_not_located_nor_taken():
    """A far person's box (feet visible) filled by a nearer white-shirted person in front of it."""
    far_box = (300, 214, 339, 376)   # 1.75 m tall, 6 m away: rows 240 - fx 0.28 / 6 .. 240 + fx 1.47 / 6
    image = np.full((480, 640, 3), 90, np.uint8)
    image[214:377, 300:340] = (240, 240, 240)
    roi = TorsoRoi()
    core = TargetIdentification(ColourIdentifier(HsvRange((0, 0, 170), (179, 50, 255)), roi),
                                DepthPositionEstimator(roi, surface_to_axis_m=0.15), TargetSelector(),
                                identity_model='hsv')
    camera = optical_frame_in_map((0.0, 0.0), 1.47, 0.0)
    depth = np.full((480, 640), 8.0, np.float32)
    depth[214:377, 300:340] = 6.0 - 0.15
    observations, target = core.process(image, depth, [Detection(*far_box, 0.9, 0)], ASTRA, camera, 0.0)
    assert target == 0 and observations[0].has_position          # consistent: feet on the floor
    assert observations[0].position_map[0] == pytest.approx(6.0, abs=0.05)
    assert observations[0].height_m == pytest.approx(1.75, abs=0.05)
    depth[214:377, 300:340] = 3.0                               # the box sees someone 3 m away
    observations, target = core.process(image, depth, [Detection(*far_box, 0.9, 0)], ASTRA, camera, 0.1)
    assert observations[0].depth_mismatch and not observations[0].has_position
    assert target == -1


def test_an_occluders_shirt_in_front_does_not_colour_the_person_behind():
    """A blue-shirted person 6 m away, the left 40 % of the torso ROI hidden by a white shirt at 3 m."""
    box = (300, 214, 339, 376)
    image = np.full((480, 640, 3), 90, np.uint8)
    image[214:377, 300:340] = (200, 60, 30)
    depth = np.full((480, 640), 8.0, np.float32)
    depth[214:377, 300:340] = 5.85
    image[214:377, 300:318] = (240, 240, 240)        # the occluder covers columns 300..317
    depth[214:377, 300:318] = 3.0
    roi = TorsoRoi()
    estimator = DepthPositionEstimator(roi, surface_to_axis_m=0.15)
    white = ColourIdentifier(HsvRange((0, 0, 170), (179, 50, 255)), roi)
    core = TargetIdentification(white, estimator, TargetSelector(score_threshold=0.3), identity_model='hsv')
    camera = optical_frame_in_map((0.0, 0.0), 1.47, 0.0)
    observations, target = core.process(image, depth, [Detection(*box, 0.9, 0)], ASTRA, camera, 0.0)
    assert observations[0].has_position                          # the person's own depth is the majority
    assert observations[0].position_map[0] == pytest.approx(6.0, abs=0.05)
    u0, v0, u1, v1 = observations[0].estimate.roi
    assert (318 - u0) / (u1 - u0 + 1) == pytest.approx(0.4, abs=0.05)   # 40 % of the ROI is the occluder's
    assert white.match(image, box, observations[0].estimate.roi).score == pytest.approx(0.4, abs=0.05)
    assert observations[0].colour.score == 0.0 and target == -1   # with the depth mask: not white at all


def test_the_identity_model_has_one_default_the_identifiers_parameter():
    """The core takes the model explicitly; the default is the parameter's (TargetIdentifierParams), which
    the YAML states."""
    from person_follower.evaluation.closed_loop import load_config
    from person_follower.perception.identification_config import TargetIdentifierParams, identification_from_config
    roi = TorsoRoi()
    with pytest.raises(TypeError, match='identity_model'):
        TargetIdentification(ColourIdentifier(None, roi), DepthPositionEstimator(roi), TargetSelector())
    default = TargetIdentifierParams().identity_model
    assert default == 'appearance'
    assert load_config('target_identifier')['identity_model'] == default
    assert identification_from_config({})[1].identity_model == default
    assert identification_from_config({'identity_model': 'hsv'})[1].identity_model == 'hsv'


def test_median_is_numpys_to_the_bit():
    """The partition median the hot path uses is np.median's value, bit for bit (decisions unchanged)."""
    assert median(np.array([3.0, 1.0, 2.0])) == 2.0
    assert median(np.array([4.0, 1.0, 3.0, 2.0])) == 2.5
    rng = np.random.default_rng(3)
    for n in (1, 2, 3, 10, 11, 257, 400):
        for dtype in (np.float64, np.float32):
            values = (rng.random(n) * 7.3).astype(dtype)
            assert median(values) == np.median(values)
            assert median(values).dtype == np.median(values).dtype
            points = rng.normal(size=(n, 3)).astype(dtype)
            assert np.array_equal(median(points, axis=0), np.median(points, axis=0))
    with_nan = np.array([1.0, np.nan, 2.0])
    assert math.isnan(median(with_nan)) and math.isnan(np.median(with_nan))
    assert np.isnan(median(np.array([[1.0, 2.0], [np.nan, 3.0], [0.0, 1.0]]), axis=0)[0])
    assert median(np.array([5, 1, 2])) == np.median(np.array([5, 1, 2]))      # integers: np.median itself
