"""The identifier's parameters and the identification core built from them, without rospy.

``nodes/target_identifier`` reads ``TargetIdentifierParams`` with ``read_dataclass(.., rospy.get_param)``;
the lockstep runner reads the same ``config/target_identifier.yaml`` with ``read_config``;
both build the core with ``identification_from_params``, so they cannot drift apart.
"""
from dataclasses import dataclass

from follower_nav.ros_params import Bounds, Each, NonEmpty, OneOf, parameter, read_config
from person_follower.perception.appearance import (AppearanceModel, AppearanceSelector, CueStats,
                                                   OnlineCombiner, SelectorSettings)
from person_follower.perception.identifier import (ColourIdentifier, HsvRange, HsvRangeLearner, TargetSelector,
                                                   TorsoRoi)
from person_follower.perception.pipeline import IDENTITY_MODELS, InitSettings, TargetIdentification
from person_follower.perception.position import DepthPositionEstimator


UNIT = Bounds(0.0, 1.0)
POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)
HSV_RANGE = 'H [0, 179] S V [0, 255]'   # each value in [0, 255] here; H < 180 is HsvRange's check


def roi_from_params(p, prefix):
    """The TorsoRoi of one part's five parameters ``<prefix>roi_left`` ... ``<prefix>roi_below_top_m``."""
    left, right, top, bottom = (getattr(p, prefix + k) for k in ('roi_left', 'roi_right', 'roi_top', 'roi_bottom'))
    return TorsoRoi(top=top, bottom=bottom, left=left, right=right,
                    below_top_m=tuple(getattr(p, prefix + 'roi_below_top_m')))


def check_roi(p, prefix):
    left, right, top, bottom = (getattr(p, prefix + k) for k in ('roi_left', 'roi_right', 'roi_top', 'roi_bottom'))
    if right <= left or bottom <= top:
        raise ValueError('~{0}roi_right must exceed ~{0}roi_left and ~{0}roi_bottom must exceed ~{0}roi_top'
                         .format(prefix))


@dataclass
class TargetIdentifierParams:
    """The parameters of nodes/target_identifier that its core is built from, as
    config/target_identifier.yaml documents them (~learned_target is the node's own)."""
    detections_topic: str = parameter('/person_detector/detections', '-', NonEmpty())
    image_topic: str = parameter('/camera/rgb/image_raw', '-', NonEmpty())
    depth_topic: str = parameter('/camera/depth_registered/image_raw', '-', NonEmpty())
    camera_info_topic: str = parameter('/camera/rgb/camera_info', '-', NonEmpty())
    follower_state_topic: str = parameter('/follower_controller/state', '-', NonEmpty())
    use_follower_state: bool = parameter(True, '-')
    map_frame: str = parameter('map', '-', NonEmpty())
    tf_timeout_s: float = parameter(0.1, 's', UNIT)
    max_depth_offset_s: float = parameter(0.05, 's', UNIT)
    max_pending_s: float = parameter(0.5, 's', POSITIVE)
    identity_model: str = parameter('appearance', '-', OneOf(IDENTITY_MODELS))
    target_hsv_lower: tuple = parameter([0, 0, 170], '-', Each(Bounds(0, 255), 3), doc_range=HSV_RANGE)
    target_hsv_upper: tuple = parameter([179, 50, 255], '-', Each(Bounds(0, 255), 3), doc_range=HSV_RANGE)
    learn_colour_at_start: bool = parameter(False, '-')
    init_frames: int = parameter(10, '-', Bounds(1, 300))
    init_max_distance_m: float = parameter(2.0, 'm', POSITIVE)
    init_center_tolerance: float = parameter(0.25, '-', Bounds(0.0, 0.5, low_open=True))
    learn_min_saturation: int = parameter(60, '-', Bounds(0, 255))
    learn_hue_margin: int = parameter(6, '-', Bounds(0, 90))
    learn_sv_margin: int = parameter(30, '-', Bounds(0, 255))
    roi_left: float = parameter(0.25, '-', Bounds(0.0, 1.0, high_open=True))
    roi_right: float = parameter(0.75, '-', Bounds(0.0, 1.0, low_open=True))
    roi_top: float = parameter(0.2, '-', Bounds(0.0, 1.0, high_open=True))
    roi_bottom: float = parameter(0.45, '-', Bounds(0.0, 1.0, low_open=True))
    roi_below_top_m: tuple = parameter([0.35, 0.65], 'm', Each(Bounds(0.0, 2.0), 2))
    kernel_size_px: int = parameter(3, 'px', Bounds(1, 31))
    dilate_iterations: int = parameter(1, '-', Bounds(0, 10))
    erode_iterations: int = parameter(1, '-', Bounds(0, 10))
    min_blob_area_fraction: float = parameter(0.05, '-', UNIT)
    score_threshold: float = parameter(0.3, '-', UNIT)
    gate_radius_m: float = parameter(0.7, 'm', POSITIVE)
    max_target_speed_mps: float = parameter(1.5, 'm/s', NON_NEGATIVE)
    max_gate_radius_m: float = parameter(4.0, 'm', POSITIVE)
    state_gate_radius_m: float = parameter(1.5, 'm', POSITIVE)
    follower_state_timeout_s: float = parameter(1.0, 's', POSITIVE)
    gate_timeout_s: float = parameter(20.0, 's', POSITIVE)
    height_tolerance_m: float = parameter(0.15, 'm', POSITIVE)
    height_learning_frames: int = parameter(10, '-', Bounds(1, 1000))
    legs_roi_left: float = parameter(0.3, '-', Bounds(0.0, 1.0, high_open=True))
    legs_roi_right: float = parameter(0.7, '-', Bounds(0.0, 1.0, low_open=True))
    legs_roi_top: float = parameter(0.62, '-', Bounds(0.0, 1.0, high_open=True))
    legs_roi_bottom: float = parameter(0.8, '-', Bounds(0.0, 1.0, low_open=True))
    legs_roi_below_top_m: tuple = parameter([1.05, 1.35], 'm', Each(Bounds(0.0, 3.0), 2))
    part_min_pixels: int = parameter(40, '-', Bounds(1, 100000))
    part_pixel_stride: int = parameter(2, 'px', Bounds(1, 8))
    model_learning_rate: float = parameter(0.05, '-', Bounds(0.0, 1.0, low_open=True))
    model_height_learning_rate: float = parameter(0.02, '-', Bounds(0.0, 1.0, low_open=True))
    part_min_frames: int = parameter(32, '-', Bounds(1, 1000))
    second_look_min_frames: int = parameter(4, '-', Bounds(1, 1000))
    second_look_z: float = parameter(2.0, '-', Bounds(0.0))
    second_look_confirm_s: float = parameter(1.3, 's', POSITIVE)
    cue_floor_colour: float = parameter(0.08, '-', Bounds(0.0, 1.0, low_open=True))
    cue_floor_brightness: float = parameter(0.06, '-', POSITIVE)
    cue_floor_gain: float = parameter(0.15, '-', POSITIVE)
    cue_floor_height_m: float = parameter(0.04, 'm', POSITIVE)
    cue_floor_feet_m: float = parameter(0.05, 'm', POSITIVE)
    cue_stats_rate: float = parameter(0.05, '-', Bounds(0.0, 1.0, low_open=True))
    cue_z_max: float = parameter(8.0, '-', POSITIVE)
    prior_cue_weight: float = parameter(1.0, '-', POSITIVE)
    prior_intercept: float = parameter(4.0, '-')
    cue_weight_bounds: tuple = parameter([0.5, 4.0], '-', Each(Bounds(0.0), 2), doc_range='0 < low <= high')
    classifier_learning_rate: float = parameter(0.02, '-', Bounds(0.0, 1.0, low_open=True))
    classifier_l2: float = parameter(1e-4, '-', NON_NEGATIVE)
    reid_probability: float = parameter(0.8, '-', Bounds(0.0, 1.0, low_open=True, high_open=True))
    keep_probability: float = parameter(0.5, '-', Bounds(0.0, 1.0, low_open=True, high_open=True))
    update_probability: float = parameter(0.9, '-', Bounds(0.0, 1.0, low_open=True, high_open=True))
    ambiguity_margin: float = parameter(2.0, '-', NON_NEGATIVE)
    continuity_bonus: float = parameter(1.5, '-', NON_NEGATIVE)
    unverified_cue_z: float = parameter(2.0, '-', NON_NEGATIVE)
    continuity_box_iou: float = parameter(0.3, '-', UNIT)
    continuity_radius_m: float = parameter(0.3, 'm', POSITIVE)
    track_keep_s: float = parameter(0.5, 's', POSITIVE)
    reacquired_gap_s: float = parameter(0.2, 's', POSITIVE)
    drop_id_out_of_reach: bool = parameter(True, '-')
    prediction_horizon_s: float = parameter(1.0, 's', NON_NEGATIVE)
    others_memory_s: float = parameter(3.0, 's', NON_NEGATIVE)
    follow_others_after_loss: bool = parameter(True, '-')
    keep_explained_tracks: bool = parameter(True, '-')
    follow_others_by_motion: bool = parameter(True, '-')
    motion_window_s: float = parameter(0.3, 's', POSITIVE)
    motion_margin_mps: float = parameter(0.3, 'm/s', NON_NEGATIVE)
    overlap_margin_px: int = parameter(4, 'px', Bounds(0, 100))
    occlusion_iou: float = parameter(0.5, '-', Bounds(0.0, 1.0, low_open=True))
    merge_cover_fraction: float = parameter(0.7, '-', Bounds(0.0, 1.0, low_open=True))
    behind_cover_fraction: float = parameter(0.7, '-', Bounds(0.0, 1.0))
    reid_confirm_frames: int = parameter(3, '-', Bounds(1, 25))
    lookalike_memory_s: float = parameter(60.0, 's', NON_NEGATIVE)
    max_person_width_m: float = parameter(0.8, 'm', POSITIVE)
    unlocated_when_nobody_alike: bool = parameter(True, '-')
    view_change_hold_s: float = parameter(1.0, 's', Bounds(0.0, 5.0))
    view_change_max_z: float = parameter(2.0, '-', NON_NEGATIVE)
    narrow_gate_rivals: bool = parameter(True, '-')
    oncoming_refusal_s: float = parameter(10.0, 's', NON_NEGATIVE)
    oncoming_speed_mps: float = parameter(0.3, 'm/s', POSITIVE)
    position_method: str = parameter('median', '-', OneOf(('median', 'pcl')))
    min_depth_m: float = parameter(0.3, 'm', POSITIVE)
    max_depth_m: float = parameter(8.0, 'm', POSITIVE, doc_range='> min_depth_m')
    min_valid_pixels: int = parameter(20, '-', Bounds(1))
    pixel_stride: int = parameter(2, 'px', Bounds(1, 16))
    depth_band_m: float = parameter(0.4, 'm', POSITIVE)
    claim_behind_m: float = parameter(0.25, 'm', POSITIVE)
    voxel_size_m: float = parameter(0.03, 'm', NON_NEGATIVE)
    outlier_mean_k: int = parameter(10, '-', Bounds(1, 100))
    outlier_std_mul: float = parameter(1.0, '-', POSITIVE)
    surface_to_axis_m: float = parameter(0.15, 'm', Bounds(0.0, 0.5))
    max_feet_height_m: float = parameter(0.3, 'm', POSITIVE)
    feet_margin_px: int = parameter(10, 'px', Bounds(0, 100))
    cut_slack_px: int = parameter(30, 'px', Bounds(0, 200))

    def validate(self):
        check_roi(self, '')
        if self.max_depth_m <= self.min_depth_m:
            raise ValueError('~max_depth_m must exceed ~min_depth_m')
        if not self.learn_colour_at_start:
            try:
                HsvRange(self.target_hsv_lower, self.target_hsv_upper)
            except ValueError as exc:
                raise ValueError('~target_hsv_lower / ~target_hsv_upper: %s' % exc)
        if self.identity_model == 'appearance':
            check_roi(self, 'legs_')
            low, high = self.cue_weight_bounds
            if not 0.0 < low <= self.prior_cue_weight <= high:
                raise ValueError('~cue_weight_bounds must be [low, high] with 0 < low <= ~prior_cue_weight <= high')
            if self.keep_probability > self.reid_probability:
                raise ValueError('~keep_probability must not exceed ~reid_probability')


def identification_from_params(p):
    """The plain-Python identification core from TargetIdentifierParams (read_dataclass checked them)."""
    roi = roi_from_params(p, '')
    hsv = None if p.learn_colour_at_start else HsvRange(p.target_hsv_lower, p.target_hsv_upper)
    identifier = ColourIdentifier(hsv, roi, kernel_size_px=p.kernel_size_px,
                                  dilate_iterations=p.dilate_iterations,
                                  erode_iterations=p.erode_iterations,
                                  min_blob_area_fraction=p.min_blob_area_fraction)
    estimator = DepthPositionEstimator(
        roi, min_depth_m=p.min_depth_m, max_depth_m=p.max_depth_m,
        min_valid_pixels=p.min_valid_pixels,
        method=p.position_method, pixel_stride=p.pixel_stride, depth_band_m=p.depth_band_m,
        voxel_size_m=p.voxel_size_m, outlier_mean_k=p.outlier_mean_k,
        outlier_std_mul=p.outlier_std_mul,
        surface_to_axis_m=p.surface_to_axis_m, feet_margin_px=p.feet_margin_px)
    init = InitSettings(frames=p.init_frames, max_distance_m=p.init_max_distance_m,
                        center_tolerance=p.init_center_tolerance)
    if p.identity_model == 'appearance':
        selector = appearance_selector_from_params(p)
        return TargetIdentification(identifier, estimator, selector, None, init,
                                    max_feet_height_m=p.max_feet_height_m, cut_slack_px=p.cut_slack_px,
                                    identity_model='appearance',
                                    legs_roi=roi_from_params(p, 'legs_'), min_part_pixels=p.part_min_pixels,
                                    pixel_stride=p.part_pixel_stride, claim_behind_m=p.claim_behind_m)
    selector = TargetSelector(score_threshold=p.score_threshold, gate_radius_m=p.gate_radius_m,
                              max_target_speed_mps=p.max_target_speed_mps,
                              max_gate_radius_m=p.max_gate_radius_m, gate_timeout_s=p.gate_timeout_s,
                              height_tolerance_m=p.height_tolerance_m,
                              height_learning_frames=p.height_learning_frames)
    learner = None
    if p.learn_colour_at_start:
        learner = HsvRangeLearner(roi, min_saturation=p.learn_min_saturation,
                                  hue_margin=p.learn_hue_margin,
                                  sv_margin=p.learn_sv_margin)
    return TargetIdentification(identifier, estimator, selector, learner, init,
                                max_feet_height_m=p.max_feet_height_m, cut_slack_px=p.cut_slack_px,
                                identity_model='hsv',
                                claim_behind_m=p.claim_behind_m)


def appearance_selector_from_params(p):
    """The appearance model's selector (model, cue statistics, combiner, decision settings)."""
    low, high = p.cue_weight_bounds
    model = AppearanceModel(p.model_learning_rate, p.model_height_learning_rate, p.part_min_frames,
                            p.second_look_min_frames)
    stats = CueStats({'torso_colour': p.cue_floor_colour, 'legs_colour': p.cue_floor_colour,
                      'brightness': p.cue_floor_brightness, 'gain': p.cue_floor_gain,
                      'height': p.cue_floor_height_m, 'feet': p.cue_floor_feet_m},
                     rate=p.cue_stats_rate, z_max=p.cue_z_max)
    combiner = OnlineCombiner(prior_weight=p.prior_cue_weight, prior_intercept=p.prior_intercept,
                              weight_bounds=(low, high), learning_rate=p.classifier_learning_rate,
                              l2=p.classifier_l2)
    settings = SelectorSettings(
        reid_probability=p.reid_probability, keep_probability=p.keep_probability,
        update_probability=p.update_probability, ambiguity_margin=p.ambiguity_margin,
        continuity_bonus=p.continuity_bonus, unverified_cue_z=p.unverified_cue_z,
        continuity_box_iou=p.continuity_box_iou, continuity_radius_m=p.continuity_radius_m,
        gate_radius_m=p.gate_radius_m,
        max_target_speed_mps=p.max_target_speed_mps, max_gate_radius_m=p.max_gate_radius_m,
        gate_timeout_s=p.gate_timeout_s, height_tolerance_m=p.height_tolerance_m,
        track_keep_s=p.track_keep_s, reacquired_gap_s=p.reacquired_gap_s,
        drop_id_out_of_reach=p.drop_id_out_of_reach, prediction_horizon_s=p.prediction_horizon_s,
        others_memory_s=p.others_memory_s, follow_others_after_loss=p.follow_others_after_loss,
        keep_explained_tracks=p.keep_explained_tracks, follow_others_by_motion=p.follow_others_by_motion,
        motion_window_s=p.motion_window_s, motion_margin_mps=p.motion_margin_mps,
        overlap_margin_px=p.overlap_margin_px,
        occlusion_iou=p.occlusion_iou, merge_cover_fraction=p.merge_cover_fraction,
        behind_cover_fraction=p.behind_cover_fraction,
        reid_confirm_frames=p.reid_confirm_frames, lookalike_memory_s=p.lookalike_memory_s,
        max_person_width_m=p.max_person_width_m,
        unlocated_when_nobody_alike=p.unlocated_when_nobody_alike,
        view_change_hold_s=p.view_change_hold_s, view_change_max_z=p.view_change_max_z,
        narrow_gate_rivals=p.narrow_gate_rivals, oncoming_refusal_s=p.oncoming_refusal_s,
        oncoming_speed_mps=p.oncoming_speed_mps,
        second_look_z=p.second_look_z, second_look_confirm_s=p.second_look_confirm_s)
    return AppearanceSelector(model, stats, combiner, settings)


def identification_from_config(config):
    """TargetIdentifierParams and the core from a loaded target_identifier.yaml mapping (ParamError naming
    a bad parameter)."""
    params = read_config(TargetIdentifierParams, config)
    return params, identification_from_params(params)
