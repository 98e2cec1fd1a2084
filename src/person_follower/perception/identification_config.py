"""The identifier's parameters and the identification core built from them, without rospy.

``nodes/target_identifier`` reads ``SPECS`` with ``read_params(rospy get, SPECS)``; the
lockstep runner reads the same ``config/target_identifier.yaml`` with a dict getter;
both build the core with ``identification_from_params``, so they cannot drift apart.
"""
from person_follower.perception.appearance import (AppearanceModel, AppearanceSelector, CueStats,
                                                   OnlineCombiner, SelectorSettings)
from person_follower.perception.identifier import (ColourIdentifier, HsvRange, HsvRangeLearner, TargetSelector,
                                                   TorsoRoi)
from person_follower.perception.params import (Spec, boolean, non_empty_string, number, number_list, one_of,
                                               read_params)
from person_follower.perception.pipeline import IDENTITY_MODELS, InitSettings, TargetIdentification
from person_follower.perception.position import DepthPositionEstimator

HSV_MEANING = '[H, S, V] with H in [0, 179], S and V in [0, 255]'


def roi_specs(prefix, left_right_top_bottom, below_top_m, max_below_top_m):
    """The five specs of one part's ROI in a box (identifier.TorsoRoi): ``<prefix>roi_left`` ...
    ``<prefix>roi_below_top_m``, with their defaults."""
    left, right, top, bottom = left_right_top_bottom
    return [
        Spec(prefix + 'roi_left', left, number(0.0, 1.0, hi_open=True), 'in [0, 1)'),
        Spec(prefix + 'roi_right', right, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
        Spec(prefix + 'roi_top', top, number(0.0, 1.0, hi_open=True), 'in [0, 1)'),
        Spec(prefix + 'roi_bottom', bottom, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
        Spec(prefix + 'roi_below_top_m', below_top_m, number_list(2, 0.0, float(max_below_top_m)),
             '[near, far] metres in [0, %g]' % max_below_top_m),
    ]


def roi_from_params(p, prefix):
    """The TorsoRoi of ``roi_specs(prefix, ...)``'s checked parameters (ValueError when inverted)."""
    left, right, top, bottom = (p[prefix + k] for k in ('roi_left', 'roi_right', 'roi_top', 'roi_bottom'))
    if right <= left or bottom <= top:
        raise ValueError('~{0}roi_right must exceed ~{0}roi_left and ~{0}roi_bottom must exceed ~{0}roi_top'
                         .format(prefix))
    return TorsoRoi(top=top, bottom=bottom, left=left, right=right, below_top_m=tuple(p[prefix + 'roi_below_top_m']))


SPECS = [
    Spec('detections_topic', '/person_detector/detections', non_empty_string, 'a topic name'),
    Spec('image_topic', '/camera/rgb/image_raw', non_empty_string, 'a topic name'),
    Spec('depth_topic', '/camera/depth_registered/image_raw', non_empty_string, 'a topic name'),
    Spec('camera_info_topic', '/camera/rgb/camera_info', non_empty_string, 'a topic name'),
    Spec('follower_state_topic', '/follower_controller/state', non_empty_string, 'a topic name'),
    Spec('use_follower_state', True, boolean, 'true or false'),
    Spec('map_frame', 'map', non_empty_string, 'a frame id'),
    Spec('tf_timeout_s', 0.1, number(0.0, 1.0), 'in [0, 1]'),
    Spec('max_depth_offset_s', 0.05, number(0.0, 1.0), 'in [0, 1]'),
    Spec('max_pending_s', 0.5, number(0.0, lo_open=True), '> 0'),
    Spec('identity_model', 'appearance', one_of(*IDENTITY_MODELS), ' or '.join(IDENTITY_MODELS)),
    Spec('target_hsv_lower', [0, 0, 170], number_list(3, 0, 255), HSV_MEANING),
    Spec('target_hsv_upper', [179, 50, 255], number_list(3, 0, 255), HSV_MEANING),
    Spec('learn_colour_at_start', False, boolean, 'true or false'),
    Spec('init_frames', 10, number(1, 300, integer=True), 'an integer in [1, 300]'),
    Spec('init_max_distance_m', 2.0, number(0.0, lo_open=True), '> 0'),
    Spec('init_center_tolerance', 0.25, number(0.0, 0.5, lo_open=True), 'in (0, 0.5]'),
    Spec('learn_min_saturation', 60, number(0, 255, integer=True), 'an integer in [0, 255]'),
    Spec('learn_hue_margin', 6, number(0, 90, integer=True), 'an integer in [0, 90]'),
    Spec('learn_sv_margin', 30, number(0, 255, integer=True), 'an integer in [0, 255]'),
    *roi_specs('', (0.25, 0.75, 0.2, 0.45), [0.35, 0.65], 2),
    Spec('kernel_size_px', 3, number(1, 31, integer=True), 'an integer in [1, 31]'),
    Spec('dilate_iterations', 1, number(0, 10, integer=True), 'an integer in [0, 10]'),
    Spec('erode_iterations', 1, number(0, 10, integer=True), 'an integer in [0, 10]'),
    Spec('min_blob_area_fraction', 0.05, number(0.0, 1.0), 'in [0, 1]'),
    Spec('score_threshold', 0.3, number(0.0, 1.0), 'in [0, 1]'),
    Spec('gate_radius_m', 0.7, number(0.0, lo_open=True), '> 0'),
    Spec('max_target_speed_mps', 1.5, number(0.0), '>= 0'),
    Spec('max_gate_radius_m', 4.0, number(0.0, lo_open=True), '> 0'),
    Spec('state_gate_radius_m', 1.5, number(0.0, lo_open=True), '> 0'),
    Spec('follower_state_timeout_s', 1.0, number(0.0, lo_open=True), '> 0'),
    Spec('gate_timeout_s', 20.0, number(0.0, lo_open=True), '> 0'),
    Spec('height_tolerance_m', 0.15, number(0.0, lo_open=True), '> 0'),
    Spec('height_learning_frames', 10, number(1, 1000, integer=True), 'an integer in [1, 1000]'),
    *roi_specs('legs_', (0.3, 0.7, 0.62, 0.8), [1.05, 1.35], 3),
    Spec('part_min_pixels', 40, number(1, 100000, integer=True), 'an integer in [1, 100000]'),
    Spec('part_pixel_stride', 2, number(1, 8, integer=True), 'an integer in [1, 8]'),
    Spec('model_learning_rate', 0.05, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
    Spec('model_height_learning_rate', 0.02, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
    Spec('cue_floor_colour', 0.08, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
    Spec('cue_floor_brightness', 0.06, number(0.0, lo_open=True), '> 0'),
    Spec('cue_floor_gain', 0.15, number(0.0, lo_open=True), '> 0'),
    Spec('cue_floor_height_m', 0.04, number(0.0, lo_open=True), '> 0'),
    Spec('cue_floor_feet_m', 0.05, number(0.0, lo_open=True), '> 0'),
    Spec('cue_stats_rate', 0.05, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
    Spec('cue_z_max', 8.0, number(0.0, lo_open=True), '> 0'),
    Spec('prior_cue_weight', 1.0, number(0.0, lo_open=True), '> 0, within cue_weight_bounds'),
    Spec('prior_intercept', 4.0, number(), 'a number'),
    Spec('cue_weight_bounds', [0.5, 4.0], number_list(2, 0.0), '[low, high], 0 < low <= high'),
    Spec('classifier_learning_rate', 0.02, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
    Spec('classifier_l2', 1e-4, number(0.0), '>= 0'),
    Spec('reid_probability', 0.8, number(0.0, 1.0, lo_open=True, hi_open=True), 'in (0, 1)'),
    Spec('keep_probability', 0.5, number(0.0, 1.0, lo_open=True, hi_open=True), 'in (0, 1)'),
    Spec('update_probability', 0.9, number(0.0, 1.0, lo_open=True, hi_open=True), 'in (0, 1)'),
    Spec('ambiguity_margin', 2.0, number(0.0), '>= 0'),
    Spec('continuity_bonus', 1.5, number(0.0), '>= 0'),
    Spec('unverified_cue_z', 2.0, number(0.0), '>= 0'),
    Spec('continuity_box_iou', 0.3, number(0.0, 1.0), '[0, 1]'),
    Spec('track_keep_s', 0.5, number(0.0, lo_open=True), '> 0'),
    Spec('prediction_horizon_s', 1.0, number(0.0), '>= 0'),
    Spec('others_memory_s', 3.0, number(0.0), '>= 0'),
    Spec('overlap_margin_px', 4, number(0, 100, integer=True), 'an integer in [0, 100]'),
    Spec('position_method', 'median', one_of('median', 'pcl'), 'median or pcl'),
    Spec('min_depth_m', 0.3, number(0.0, lo_open=True), '> 0'),
    Spec('max_depth_m', 8.0, number(0.0, lo_open=True), '> min_depth_m'),
    Spec('min_valid_pixels', 20, number(1, integer=True), 'an integer >= 1'),
    Spec('pixel_stride', 2, number(1, 16, integer=True), 'an integer in [1, 16]'),
    Spec('depth_band_m', 0.4, number(0.0, lo_open=True), '> 0'),
    Spec('voxel_size_m', 0.03, number(0.0), '>= 0'),
    Spec('outlier_mean_k', 10, number(1, 100, integer=True), 'an integer in [1, 100]'),
    Spec('outlier_std_mul', 1.0, number(0.0, lo_open=True), '> 0'),
    Spec('surface_to_axis_m', 0.15, number(0.0, 0.5), 'in [0, 0.5]'),
    Spec('max_feet_height_m', 0.3, number(0.0, lo_open=True), '> 0'),
    Spec('feet_margin_px', 10, number(0, 100, integer=True), 'an integer in [0, 100]'),
]


def identification_from_params(p):
    """The plain-Python identification core from the checked parameters (ValueError when inconsistent)."""
    roi = roi_from_params(p, '')
    if p['max_depth_m'] <= p['min_depth_m']:
        raise ValueError('~max_depth_m must exceed ~min_depth_m')
    hsv = None
    if not p['learn_colour_at_start']:
        try:
            hsv = HsvRange(p['target_hsv_lower'], p['target_hsv_upper'])
        except ValueError as exc:
            raise ValueError('~target_hsv_lower / ~target_hsv_upper: %s' % exc)
    identifier = ColourIdentifier(hsv, roi, kernel_size_px=p['kernel_size_px'],
                                  dilate_iterations=p['dilate_iterations'],
                                  erode_iterations=p['erode_iterations'],
                                  min_blob_area_fraction=p['min_blob_area_fraction'])
    estimator = DepthPositionEstimator(
        roi, min_depth_m=p['min_depth_m'], max_depth_m=p['max_depth_m'],
        min_valid_pixels=p['min_valid_pixels'],
        method=p['position_method'], pixel_stride=p['pixel_stride'], depth_band_m=p['depth_band_m'],
        voxel_size_m=p['voxel_size_m'], outlier_mean_k=p['outlier_mean_k'],
        outlier_std_mul=p['outlier_std_mul'],
        surface_to_axis_m=p['surface_to_axis_m'], feet_margin_px=p['feet_margin_px'])
    init = InitSettings(frames=p['init_frames'], max_distance_m=p['init_max_distance_m'],
                        center_tolerance=p['init_center_tolerance'])
    if p['identity_model'] == 'appearance':
        selector = appearance_selector_from_params(p)
        return TargetIdentification(identifier, estimator, selector, None, init,
                                    max_feet_height_m=p['max_feet_height_m'], identity_model='appearance',
                                    legs_roi=roi_from_params(p, 'legs_'), min_part_pixels=p['part_min_pixels'],
                                    pixel_stride=p['part_pixel_stride'])
    selector = TargetSelector(score_threshold=p['score_threshold'], gate_radius_m=p['gate_radius_m'],
                              max_target_speed_mps=p['max_target_speed_mps'],
                              max_gate_radius_m=p['max_gate_radius_m'], gate_timeout_s=p['gate_timeout_s'],
                              height_tolerance_m=p['height_tolerance_m'],
                              height_learning_frames=p['height_learning_frames'])
    learner = None
    if p['learn_colour_at_start']:
        learner = HsvRangeLearner(roi, min_saturation=p['learn_min_saturation'],
                                  hue_margin=p['learn_hue_margin'],
                                  sv_margin=p['learn_sv_margin'])
    return TargetIdentification(identifier, estimator, selector, learner, init,
                                max_feet_height_m=p['max_feet_height_m'], identity_model='hsv')


def appearance_selector_from_params(p):
    """The appearance model's selector (model, cue statistics, combiner, decision settings)."""
    low, high = p['cue_weight_bounds']
    if not 0.0 < low <= p['prior_cue_weight'] <= high:
        raise ValueError('~cue_weight_bounds must be [low, high] with 0 < low <= ~prior_cue_weight <= high')
    if p['keep_probability'] > p['reid_probability']:
        raise ValueError('~keep_probability must not exceed ~reid_probability')
    model = AppearanceModel(p['model_learning_rate'], p['model_height_learning_rate'])
    stats = CueStats({'torso_colour': p['cue_floor_colour'], 'legs_colour': p['cue_floor_colour'],
                      'brightness': p['cue_floor_brightness'], 'gain': p['cue_floor_gain'],
                      'height': p['cue_floor_height_m'], 'feet': p['cue_floor_feet_m']},
                     rate=p['cue_stats_rate'], z_max=p['cue_z_max'])
    combiner = OnlineCombiner(prior_weight=p['prior_cue_weight'], prior_intercept=p['prior_intercept'],
                              weight_bounds=(low, high), learning_rate=p['classifier_learning_rate'],
                              l2=p['classifier_l2'])
    settings = SelectorSettings(
        reid_probability=p['reid_probability'], keep_probability=p['keep_probability'],
        update_probability=p['update_probability'], ambiguity_margin=p['ambiguity_margin'],
        continuity_bonus=p['continuity_bonus'], unverified_cue_z=p['unverified_cue_z'],
        continuity_box_iou=p['continuity_box_iou'],
        gate_radius_m=p['gate_radius_m'],
        max_target_speed_mps=p['max_target_speed_mps'], max_gate_radius_m=p['max_gate_radius_m'],
        gate_timeout_s=p['gate_timeout_s'], height_tolerance_m=p['height_tolerance_m'],
        track_keep_s=p['track_keep_s'], prediction_horizon_s=p['prediction_horizon_s'],
        others_memory_s=p['others_memory_s'], overlap_margin_px=p['overlap_margin_px'])
    return AppearanceSelector(model, stats, combiner, settings)


def identification_from_config(config):
    """Checked parameters and the core from a loaded target_identifier.yaml mapping."""
    params = read_params(lambda name, default: config.get(name, default), SPECS)
    return params, identification_from_params(params)
