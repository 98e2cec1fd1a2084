"""The lockstep pipeline's detector choice: the SSD built as the node builds it, the newest frame at a rate."""
import math

import pytest

from person_follower.evaluation.closed_loop import FollowerPipeline, PipelineOptions, StackConfig
from person_follower.perception.detector import GroundTruthDetector, SsdDetector
from person_follower.perception.detector_config import params_from_config


def pipeline(**options):
    p = FollowerPipeline(PipelineOptions(**options))
    p.last_detection_s = -math.inf
    return p


def test_the_ssd_is_built_from_the_node_configuration():
    config = StackConfig(PipelineOptions(detector='ssd'))
    assert config.detector == params_from_config()
    from person_follower.evaluation.closed_loop import build_detector
    detector = build_detector(PipelineOptions(detector='ssd'), config.detector)
    assert isinstance(detector, SsdDetector)
    assert detector.score_threshold == params_from_config().score_threshold
    assert isinstance(build_detector(PipelineOptions(), config.detector), GroundTruthDetector)


def test_an_unknown_detector_is_refused():
    with pytest.raises(ValueError) as error:
        StackConfig(PipelineOptions(detector='yolo'))
    assert 'ground_truth, ssd' in str(error.value)


def test_frames_reach_the_detector_at_its_rate_the_newest_each_time():
    every = pipeline()
    assert all(every.detection_due(k * 0.04) for k in range(10))
    paced = pipeline(detector_rate_hz=10.0)
    taken = [k for k in range(26) if paced.detection_due(k * 0.04)]     # 25 Hz camera, 10 Hz detector
    assert taken == [0, 3, 6, 9, 12, 15, 18, 21, 24]                    # every 0.12 s: the first frame due
