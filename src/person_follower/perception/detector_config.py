"""The detector node's parameters and the detector and tracker built from them, without rospy.

``nodes/person_detector`` reads ``PersonDetectorParams`` with ``read_dataclass(.., rospy.get_param)``; the
lockstep runner and the benchmarks read the same ``config/person_detector.yaml``
(``params_from_config``); the node and the runner both build the whole composition with
``detection_steps_from_params`` (detector, tracker, box flow and its schedule: DetectionSteps), so the
detector in the loop is the one the node runs, composed the same way.
"""
import dataclasses
import os
from dataclasses import dataclass

import cv2
import yaml

from follower_nav.ros_params import Bounds, NonEmpty, OneOf, group, parameter, read_config
from person_follower.perception.detector import make_detector
from person_follower.perception.detector_flow import BoxFlow, DetectionSteps
from person_follower.perception.tracker import PersonTracker

PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CONFIG_FILE = os.path.join(PACKAGE_ROOT, 'config', 'person_detector.yaml')

UNIT = Bounds(0.0, 1.0)
POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)


@dataclass
class TrackerParams:
    """~tracker/*: the PersonTracker's arguments (perception/tracker.py)."""
    iou_weight: float = parameter(0.5, '-', UNIT)
    min_iou: float = parameter(0.1, '-', UNIT)
    max_center_distance_heights: float = parameter(0.6, '-', POSITIVE)
    alpha: float = parameter(0.6, '-', Bounds(0.0, 1.0, low_open=True))
    beta: float = parameter(0.2, '-', UNIT)
    size_smoothing: float = parameter(0.5, '-', Bounds(0.0, 1.0, high_open=True))
    max_unseen_s: float = parameter(1.0, 's', POSITIVE)


@dataclass
class FlowParams:
    """~flow/*: the detector's boxes carried to the newer frames by optical flow (perception/detector_flow.py)."""
    enabled: bool = parameter(True, '-')
    rate_hz: float = parameter(25.0, 'Hz', Bounds(0.0))
    max_points: int = parameter(40, '-', Bounds(3, 500))
    min_points: int = parameter(5, '-', Bounds(3, 500))
    forward_backward_px: float = parameter(3.0, 'px', POSITIVE)
    window_px: int = parameter(21, 'px', Bounds(5, 101))
    pyramid_levels: int = parameter(3, '-', Bounds(0, 8))
    inner_fraction: float = parameter(0.7, '-', Bounds(0.0, 1.0, low_open=True))
    max_carry_s: float = parameter(0.5, 's', POSITIVE)
    weak_fraction: float = parameter(0.25, '-', Bounds(0.0, 1.0))
    max_weak_steps: int = parameter(0, '-', Bounds(0, 10))


@dataclass
class PersonDetectorParams:
    """The parameters of nodes/person_detector, as config/person_detector.yaml documents them."""
    backend: str = parameter('ssd', '-', OneOf(('ssd', 'caffe', 'hog', 'ground_truth')))
    image_topic: str = parameter('/camera/rgb/image_raw', '-', NonEmpty())
    ground_truth_topic: str = parameter('/sim/ground_truth/boxes', '-', NonEmpty())
    score_threshold: float = parameter(0.5, '-', UNIT)
    ssd_score_threshold: float = parameter(0.4, '-', UNIT)
    ssd_nms_threshold: float = parameter(0.5, '-', Bounds(0.0, 1.0, low_open=True))
    ssd_track_score_threshold: float = parameter(0.2, '-', UNIT)
    ssd_near_pad_px: int = parameter(80, 'px', Bounds(0, 1024))
    ssd_near_height_fraction: float = parameter(0.7, '-', Bounds(0.0, 1.0, low_open=True))
    ssd_crop_passes_max: int = parameter(0, '-', Bounds(0, 8))
    ssd_crop_window_heights: float = parameter(1.6, '-', Bounds(1.0, 4.0))
    ssd_crop_window_aspect: float = parameter(0.75, '-', Bounds(0.25, 2.0))
    num_threads: int = parameter(2, '-', Bounds(0, 64))
    ssd_model: str = parameter('models/ssdlite_person/frozen_inference_graph.pb', '-', NonEmpty(),
                               doc_range='non-empty path')
    ssd_graph: str = parameter('models/ssdlite_person/ssdlite_person.pbtxt', '-', NonEmpty(),
                               doc_range='non-empty path')
    ssd_input_size_px: int = parameter(300, 'px', Bounds(96, 1024))
    caffe_prototxt: str = parameter('', '-', doc_range='path')
    caffe_model: str = parameter('', '-', doc_range='path')
    hog_resize_width_px: int = parameter(640, 'px', Bounds(64, 4096))
    hog_win_stride_px: int = parameter(8, 'px', Bounds(1, 64))
    hog_scale_step: float = parameter(1.05, '-', Bounds(1.0, 2.0, low_open=True))
    hog_nms_threshold: float = parameter(0.4, '-', UNIT)
    gt_miss_rate: float = parameter(0.0, '-', UNIT)
    gt_jitter_px: float = parameter(0.0, 'px', NON_NEGATIVE)
    gt_false_positive_rate: float = parameter(0.0, '-', NON_NEGATIVE)
    gt_min_visible_fraction: float = parameter(0.3, '-', UNIT)
    gt_max_age_s: float = parameter(0.5, 's', POSITIVE)
    seed: int = parameter(0, '-', Bounds(0))
    tracker: TrackerParams = group(TrackerParams)
    flow: FlowParams = group(FlowParams)


def package_path(path, package_root=PACKAGE_ROOT):
    """A file path from the configuration: absolute, or relative to the package."""
    return path if os.path.isabs(path) else os.path.join(package_root, path)


def detector_from_params(p, package_root=PACKAGE_ROOT):
    """The DetectorBackend named by ``p.backend`` (PersonDetectorParams); ModelFileMissing, cv2.error or
    ValueError when it cannot be built."""
    backend = p.backend
    if backend == 'ssd':
        return make_detector('ssd', model_path=package_path(p.ssd_model, package_root),
                             graph_path=package_path(p.ssd_graph, package_root),
                             score_threshold=p.ssd_score_threshold, input_size_px=p.ssd_input_size_px,
                             num_threads=p.num_threads, nms_threshold=p.ssd_nms_threshold)
    if backend == 'caffe':
        return make_detector('caffe',
                             prototxt_path=p.caffe_prototxt and package_path(p.caffe_prototxt, package_root),
                             caffemodel_path=p.caffe_model and package_path(p.caffe_model, package_root),
                             score_threshold=p.score_threshold, input_size_px=p.ssd_input_size_px,
                             num_threads=p.num_threads)
    if p.num_threads > 0:
        cv2.setNumThreads(p.num_threads)
    if backend == 'hog':
        return make_detector('hog', score_threshold=p.score_threshold,
                             resize_width_px=p.hog_resize_width_px,
                             win_stride_px=p.hog_win_stride_px, scale_step=p.hog_scale_step,
                             nms_threshold=p.hog_nms_threshold)
    return make_detector('ground_truth', miss_rate=p.gt_miss_rate, jitter_px=p.gt_jitter_px,
                         false_positive_rate=p.gt_false_positive_rate,
                         min_visible_fraction=p.gt_min_visible_fraction, seed=p.seed)


def tracker_from_params(p):
    return PersonTracker(**dataclasses.asdict(p.tracker))


def box_flow_from_params(p):
    """The optical-flow carrier of the detector's boxes; None when off or for the ground_truth backend
    (the simulator's boxes are of every frame already)."""
    if not p.flow.enabled or p.backend == 'ground_truth':
        return None
    options = dataclasses.asdict(p.flow)
    for key in ('enabled', 'rate_hz'):
        options.pop(key)
    return BoxFlow(**options)


def detection_steps_from_params(p, package_root=PACKAGE_ROOT, detector=None):
    """nodes/person_detector's steps (DetectionSteps) from its parameters: the detector, the tracker, the
    box flow (none for ground_truth or with ~flow/enabled false) and its schedule at ~flow/rate_hz, and for
    the ssd the tracker-vouched rows down to ~ssd_track_score_threshold and the padded pass for near
    people (~ssd_near_pad_px, ~ssd_near_height_fraction) and the second look round the tracked people the
    whole-frame pass missed (~ssd_crop_passes_max, ~ssd_crop_window_heights, ~ssd_crop_window_aspect). The node
    and the lockstep runner (evaluation/closed_loop.py) both build with this; ``detector``: one already built
    from ``p`` (the benchmark's, so that the net is not loaded again for each fresh tracker)."""
    detector = detector_from_params(p, package_root) if detector is None else detector
    return DetectionSteps(detector, tracker_from_params(p), box_flow_from_params(p),
                          p.flow.rate_hz, lambda: box_flow_from_params(p),
                          track_score_threshold=p.ssd_track_score_threshold if p.backend == 'ssd' else None,
                          near_pad_px=p.ssd_near_pad_px if p.backend == 'ssd' else 0,
                          near_height_fraction=p.ssd_near_height_fraction,
                          crop_passes_max=p.ssd_crop_passes_max if p.backend == 'ssd' else 0,
                          crop_window_heights=p.ssd_crop_window_heights, crop_window_aspect=p.ssd_crop_window_aspect)


def load_config(path=CONFIG_FILE):
    with open(path) as f:
        return yaml.safe_load(f) or {}


def params_from_config(config=None, **overrides):
    """PersonDetectorParams from a loaded person_detector.yaml mapping (the package's by default) and
    top-level overrides (``backend='ssd'``), read as the node reads the parameter server."""
    values = dict(load_config() if config is None else config)
    values.update(overrides)
    return read_config(PersonDetectorParams, values)


def build_ssd_from_config(config=None, **overrides):
    """The SSD backend exactly as the node builds it from config/person_detector.yaml."""
    return detector_from_params(params_from_config(config, backend='ssd', **overrides))
