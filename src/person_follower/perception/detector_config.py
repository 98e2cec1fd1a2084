"""The detector node's parameters and the detector and tracker built from them, without rospy.

``nodes/person_detector`` reads ``SPECS`` with ``read_params(rospy get, SPECS)``; the
lockstep runner and the benchmarks read the same ``config/person_detector.yaml``
(``detector_from_config``); both build with ``detector_from_params`` and
``tracker_from_params``, so the SSD in the loop is the one the node runs.
"""
import os

import cv2
import yaml

from person_follower.perception.detector import make_detector
from person_follower.perception.params import Spec, non_empty_string, number, one_of, read_params, string
from person_follower.perception.tracker import PersonTracker

PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CONFIG_FILE = os.path.join(PACKAGE_ROOT, 'config', 'person_detector.yaml')

SPECS = [
    Spec('backend', 'ssd', one_of('ssd', 'caffe', 'hog', 'ground_truth'),
         'one of ssd, caffe, hog, ground_truth'),
    Spec('image_topic', '/camera/rgb/image_raw', non_empty_string, 'a topic name'),
    Spec('ground_truth_topic', '/sim/ground_truth/boxes', non_empty_string, 'a topic name'),
    Spec('score_threshold', 0.5, number(0.0, 1.0), 'in [0, 1]'),
    Spec('num_threads', 2, number(0, 64, integer=True), 'an integer in [0, 64]'),
    Spec('ssd_model', 'models/ssdlite_person/frozen_inference_graph.pb', non_empty_string, 'a file path'),
    Spec('ssd_graph', 'models/ssdlite_person/ssdlite_person.pbtxt', non_empty_string, 'a file path'),
    Spec('ssd_input_size_px', 300, number(96, 1024, integer=True), 'an integer in [96, 1024]'),
    Spec('caffe_prototxt', '', string, 'a file path'),
    Spec('caffe_model', '', string, 'a file path'),
    Spec('hog_resize_width_px', 640, number(64, 4096, integer=True), 'an integer in [64, 4096]'),
    Spec('hog_win_stride_px', 8, number(1, 64, integer=True), 'an integer in [1, 64]'),
    Spec('hog_scale_step', 1.05, number(1.0, 2.0, lo_open=True), 'in (1, 2]'),
    Spec('hog_nms_threshold', 0.4, number(0.0, 1.0), 'in [0, 1]'),
    Spec('gt_miss_rate', 0.0, number(0.0, 1.0), 'in [0, 1]'),
    Spec('gt_jitter_px', 0.0, number(0.0), '>= 0'),
    Spec('gt_false_positive_rate', 0.0, number(0.0), '>= 0'),
    Spec('gt_min_visible_fraction', 0.3, number(0.0, 1.0), 'in [0, 1]'),
    Spec('gt_max_age_s', 0.5, number(0.0, lo_open=True), '> 0'),
    Spec('seed', 0, number(0, integer=True), 'an integer >= 0'),
    Spec('tracker/iou_weight', 0.5, number(0.0, 1.0), 'in [0, 1]'),
    Spec('tracker/min_iou', 0.1, number(0.0, 1.0), 'in [0, 1]'),
    Spec('tracker/max_center_distance_heights', 0.6, number(0.0, lo_open=True), '> 0'),
    Spec('tracker/alpha', 0.6, number(0.0, 1.0, lo_open=True), 'in (0, 1]'),
    Spec('tracker/beta', 0.2, number(0.0, 1.0), 'in [0, 1]'),
    Spec('tracker/size_smoothing', 0.5, number(0.0, 1.0, hi_open=True), 'in [0, 1)'),
    Spec('tracker/max_unseen_s', 1.0, number(0.0, lo_open=True), '> 0'),
]


def package_path(path, package_root=PACKAGE_ROOT):
    """A file path from the configuration: absolute, or relative to the package."""
    return path if os.path.isabs(path) else os.path.join(package_root, path)


def detector_from_params(p, package_root=PACKAGE_ROOT):
    """The DetectorBackend named by ~backend (ModelFileMissing, cv2.error or ValueError when it cannot be built)."""
    backend = p['backend']
    if backend == 'ssd':
        return make_detector('ssd', model_path=package_path(p['ssd_model'], package_root),
                             graph_path=package_path(p['ssd_graph'], package_root),
                             score_threshold=p['score_threshold'], input_size_px=p['ssd_input_size_px'],
                             num_threads=p['num_threads'])
    if backend == 'caffe':
        return make_detector('caffe',
                             prototxt_path=p['caffe_prototxt'] and package_path(p['caffe_prototxt'], package_root),
                             caffemodel_path=p['caffe_model'] and package_path(p['caffe_model'], package_root),
                             score_threshold=p['score_threshold'], input_size_px=p['ssd_input_size_px'],
                             num_threads=p['num_threads'])
    if p['num_threads'] > 0:
        cv2.setNumThreads(p['num_threads'])
    if backend == 'hog':
        return make_detector('hog', score_threshold=p['score_threshold'],
                             resize_width_px=p['hog_resize_width_px'],
                             win_stride_px=p['hog_win_stride_px'], scale_step=p['hog_scale_step'],
                             nms_threshold=p['hog_nms_threshold'])
    return make_detector('ground_truth', miss_rate=p['gt_miss_rate'], jitter_px=p['gt_jitter_px'],
                         false_positive_rate=p['gt_false_positive_rate'],
                         min_visible_fraction=p['gt_min_visible_fraction'], seed=p['seed'])


def tracker_from_params(p):
    return PersonTracker(**{key.split('/', 1)[1]: value for key, value in p.items() if key.startswith('tracker/')})


def flatten(config, prefix=''):
    """{'tracker': {'alpha': 1}} -> {'tracker/alpha': 1}, as rosparam names them."""
    flat = {}
    for key, value in (config or {}).items():
        if isinstance(value, dict):
            flat.update(flatten(value, prefix + key + '/'))
        else:
            flat[prefix + key] = value
    return flat


def load_config(path=CONFIG_FILE):
    with open(path) as f:
        return yaml.safe_load(f) or {}


def params_from_config(config=None, **overrides):
    """Checked parameters from a loaded person_detector.yaml mapping (the package's by default) and overrides."""
    values = flatten(load_config() if config is None else config)
    values.update(overrides)
    return read_params(lambda name, default: values.get(name, default), SPECS)


def build_ssd_from_config(config=None, **overrides):
    """The SSD backend exactly as the node builds it from config/person_detector.yaml."""
    return detector_from_params(params_from_config(config, backend='ssd', **overrides))
