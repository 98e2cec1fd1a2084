"""The lockstep pipeline's detector choice: the SSD built as the node builds it, composed as the node
composes it (NewestFrameDetection: the newest frame whenever the detector is free, each detection taking
its time, the optical flow carrying its boxes into the newest frames in between)."""
import numpy as np
import pytest

from person_follower.evaluation.closed_loop import FollowerPipeline, PipelineOptions, StackConfig
from person_follower.perception.detector import GroundTruthDetector, SsdDetector
from person_follower.perception.detector import Detection
from person_follower.perception.detector_config import params_from_config
from person_follower.perception.detector_flow import BoxFlow, NewestFrameDetection
from person_follower.perception.tracker import PersonTracker
from person_follower.simulation.lockstep import LockstepRunner

from test_perception_box_flow import crossing
from rendered_frames import render

CAMERA_S = 0.04          # 25 Hz, the lockstep runner's camera


class TruthDetector:
    """Detects the true box of the frame it is given (the frames are told apart by identity)."""

    def __init__(self, frames):
        self.boxes = {id(image): truth[0] for _, image, _, truth, _, _ in frames}
        self.calls = 0

    def detect(self, image):
        self.calls += 1
        b = self.boxes[id(image)]
        return [Detection(b.u_min, b.v_min, b.u_max, b.v_max, 0.9)]


@pytest.fixture(scope='module')
def frames(tmp_path_factory):
    """The target crossing 3 m ahead (test_perception_box_flow), 25 frames a second."""
    return render(crossing(tmp_path_factory.mktemp('lockstep_detector')), 20, CAMERA_S)


def run(frames, **options):
    """[(step, index of the frame the boxes are of, detections)] and the detector's call count."""
    detector = TruthDetector(frames)
    stage = NewestFrameDetection(detector, PersonTracker(), **options)
    out = []
    for k, (t, image, _, _, _, _) in enumerate(frames):
        out += [(k, seen, dets) for seen, dets in stage.step(k, image, t)]
    return out, detector.calls


def truth_box(frame):
    b = frame[3][0]
    return np.array([b.u_min, b.v_min, b.u_max, b.v_max], dtype=float)


def centre_u(box):
    return 0.5 * (box[0] + box[2])


def box_of(detection):
    return np.array([detection.u_min, detection.v_min, detection.u_max, detection.v_max], dtype=float)


def test_the_ssd_is_built_from_the_node_configuration():
    config = StackConfig(PipelineOptions(detector='ssd'))
    # As sim.launch configures the node: its YAML with the simulated world's overlay (config/sim_world.yaml).
    assert config.detector == params_from_config(backend='ground_truth', gt_jitter_px=2.0)
    from person_follower.evaluation.closed_loop import episode_detector_params
    assert episode_detector_params(PipelineOptions(detector='ssd'), config.detector) == params_from_config(
        backend='ssd', gt_jitter_px=2.0)                 # sim.launch detector:=ssd
    from person_follower.evaluation.closed_loop import build_detector
    detector = build_detector(PipelineOptions(detector='ssd'), config.detector)
    assert isinstance(detector, SsdDetector)
    assert detector.score_threshold == params_from_config().ssd_score_threshold
    assert isinstance(build_detector(PipelineOptions(), config.detector), GroundTruthDetector)


def test_an_unknown_detector_is_refused():
    with pytest.raises(ValueError) as error:
        StackConfig(PipelineOptions(detector='yolo'))
    assert 'ground_truth, ssd' in str(error.value)


def test_without_latency_every_frame_is_detected_and_passed_on_with_itself(frames):
    out, calls = run(frames)
    assert calls == len(frames)
    assert [(k, seen) for k, seen, _ in out] == [(k, k) for k in range(len(frames))]
    assert len({d[0].track_id for _, _, d in out}) == 1           # one track throughout


def test_a_busy_detector_takes_the_newest_frame_when_free_and_passes_it_on_late_without_flow(frames):
    out, calls = run(frames, detection_s=0.1)
    # Busy 0.1 s of the clock: frame 0 is ready at frame 3 (0.12 s), which it then takes, and so on.
    assert [(k, seen) for k, seen, _ in out] == [(3, 0), (6, 3), (9, 6), (12, 9), (15, 12), (18, 15)]
    assert calls == 7                                              # frames 0, 3, ..., 18


def test_with_the_flow_the_late_boxes_are_carried_into_the_newest_frames(frames):
    out, calls = run(frames, detection_s=0.1, box_flow=BoxFlow(), flow_rate_hz=15.0)
    assert calls == 7
    # Each detection at once when ready (steps 3, 6, ...), the newest frames in between so that 15 a
    # second are published, detections included (FlowSchedule's grid from step 3, a point every 1/15 s;
    # a detection ahead of its point takes it), always with the newest frame: 10 from step 3 to 18
    # (0.6 s). Before session 10 (the period counted from the last published frame): 11.
    assert [k for k, _, _ in out] == [3, 5, 6, 8, 9, 11, 12, 15, 16, 18]
    assert all(seen == k for k, seen, _ in out)
    # The carried box is where the person is in the frame it is published with, not where the
    # detector saw them (the frame 3 * (k // 3) - 3: 3 to 5 frames before, 25-60 px at 1.2 m/s); the
    # centre column, as the gait changes the outline (test_perception_box_flow).
    for k, _, dets in out:
        carried, now, then = box_of(dets[0]), truth_box(frames[k]), truth_box(frames[3 * (k // 3) - 3])
        assert len(dets) == 1
        assert abs(centre_u(carried) - centre_u(now)) < 0.5 * abs(centre_u(then) - centre_u(now))


def test_the_pipeline_composes_the_detector_as_the_node(tmp_path):
    setup = LockstepRunner(crossing(tmp_path), None).setup()
    ssd = FollowerPipeline(PipelineOptions(detector='ssd', detector_rate_hz=10.0))
    ssd.reset(setup)
    assert isinstance(ssd.detection.box_flow, BoxFlow) and ssd.detection.detection_s == pytest.approx(0.1)
    assert ssd.detection.detector is ssd.detector and ssd.detection.tracker is ssd.tracker
    assert ssd.detection.schedule.period_s == pytest.approx(1.0 / params_from_config().flow.rate_hz)
    truth = FollowerPipeline(PipelineOptions())
    truth.reset(setup)
    assert truth.detection.box_flow is None and truth.detection.detection_s == 0.0   # as the node: no flow
